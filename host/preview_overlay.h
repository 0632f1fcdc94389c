#pragma once
// The preview's skeleton overlay (K): the skeleton graph (edges as lines, nodes as dots), for
// each guided light a line from every node to its importance point and a dot where the skeleton
// sees the light, in that light's colour, projected with the preview's camera into one
// OverlayPixel per film pixel (the nearest drawn point wins). Drawn on the CPU, a few thousand
// short segments; the tone-map kernel depth-tests it against the film's depth and puts it over
// the image, and a PNG screenshot gets the same pixels. The film is never touched.
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "host/guide.h"
#include "host/image.h"
#include "host/scene.h"
#include "shared/preview.h"

namespace vkskel {

// A world point as the pinhole camera of shaders/wf_camera.comp sees it on a width x height
// film: film coordinates (pixel (x, y) covers [x, x + 1) x [y, y + 1), rows top down) and the
// distance from the camera (the measure of the film's depth layer).
struct FilmPoint {
    glm::vec2 film{0.0f};
    float depth = 0;
};

class FilmProjection {
public:
    FilmProjection(const Camera& camera, uint32_t width, uint32_t height);

    // Camera space: x right, y up, z along the view direction.
    glm::vec3 to_camera(glm::vec3 world) const;
    // The film coordinates of a camera-space point in front of the camera (z > 0).
    glm::vec2 to_film(glm::vec3 camera_space) const;
    // A world point's film point; nullopt when it is not in front of the camera.
    std::optional<FilmPoint> project(glm::vec3 world) const;

    uint32_t width() const { return m_width; }
    uint32_t height() const { return m_height; }

private:
    glm::vec3 m_position, m_right, m_up, m_forward;
    float m_tan_half, m_aspect;
    uint32_t m_width, m_height;
};

// Row-major, one per film pixel.
using OverlayImage = std::vector<shared::OverlayPixel>;

// The colours (OverlayPixel::color): the skeleton's, and guided light i's.
inline constexpr uint32_t kOverlaySkeletonColor = 0xffff00ffu;  // magenta
uint32_t overlay_light_color(size_t light);

// The overlay of `guide` seen by `camera` on a width x height film.
OverlayImage draw_overlay(const Guide& guide, const Camera& camera, uint32_t width,
                          uint32_t height);

// Puts the overlay's pixels that the film's surface does not hide (image.depth) into image.rgb,
// as radiances that write_png at `exposure_ev` turns into the overlay's colours, as on screen.
void apply_overlay(Image& image, const OverlayImage& overlay, float exposure_ev);

}  // namespace vkskel
