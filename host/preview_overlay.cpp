#include "host/preview_overlay.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vkskel {
namespace {

// Points nearer the camera plane than this (world units) are clipped away.
constexpr float kNear = 1e-4f;
constexpr int kNodeRadius = 1;   // 3 x 3 pixels
constexpr int kLightRadius = 2;  // 5 x 5 pixels

// Yellow, cyan, green, red (r lowest): full or no intensity per channel, as the skeleton's
// magenta, so that the screen and a PNG screenshot show exactly the same 8-bit values whatever
// the exposure, and colours that a clamped render rarely has.
constexpr std::array<uint32_t, 4> kLightColors = {0xff00ffffu, 0xffffff00u, 0xff00ff00u,
                                                  0xff0000ffu};

// The part [s0, s1] of the segment a + s (b - a), s in [0, 1], inside [0, w] x [0, h]
// (Liang-Barsky); false when none of it is.
bool clip_to_film(glm::vec2 a, glm::vec2 b, float w, float h, float& s0, float& s1) {
    glm::vec2 d = b - a;
    const float p[4] = {-d.x, d.x, -d.y, d.y};
    const float q[4] = {a.x, w - a.x, a.y, h - a.y};
    s0 = 0.0f, s1 = 1.0f;
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0.0f) {
            if (q[i] < 0.0f) return false;
            continue;
        }
        float s = q[i] / p[i];
        if (p[i] < 0.0f)
            s0 = std::max(s0, s);
        else
            s1 = std::min(s1, s);
    }
    return s0 <= s1;
}

// The part of the camera-space segment a b in front of the near plane; false when none is.
bool clip_to_near(glm::vec3& a, glm::vec3& b) {
    if (a.z < kNear && b.z < kNear) return false;
    if (a.z < kNear) a += (b - a) * ((kNear - a.z) / (b.z - a.z));
    if (b.z < kNear) b += (a - b) * ((kNear - b.z) / (a.z - b.z));
    return true;
}

// Draws into an OverlayImage with a depth test: the nearest point drawn into a pixel stays
// (a later one wins a tie).
class Rasterizer {
public:
    explicit Rasterizer(const FilmProjection& projection)
        : m_projection(projection),
          m_pixels(size_t(projection.width()) * projection.height(), shared::OverlayPixel{0, 0}) {}

    OverlayImage take() { return std::move(m_pixels); }

    void plot(int x, int y, uint32_t color, float depth) {
        if (x < 0 || y < 0 || x >= int(m_projection.width()) || y >= int(m_projection.height()))
            return;
        shared::OverlayPixel& p = m_pixels[size_t(y) * m_projection.width() + size_t(x)];
        if ((p.color & shared::OVERLAY_DRAWN) != 0u && p.depth < depth) return;
        p = {color, depth};
    }

    // A square of side 2 radius + 1 pixels about a world point, at the point's depth.
    void dot(glm::vec3 world, uint32_t color, int radius) {
        std::optional<FilmPoint> p = m_projection.project(world);
        if (!p) return;
        int cx = int(std::floor(p->film.x)), cy = int(std::floor(p->film.y));
        for (int y = cy - radius; y <= cy + radius; ++y)
            for (int x = cx - radius; x <= cx + radius; ++x) plot(x, y, color, p->depth);
    }

    // A one-pixel line between two world points (DDA over the part on the film), each pixel at
    // the depth of the point of the segment it shows (perspective-correct).
    void line(glm::vec3 world_a, glm::vec3 world_b, uint32_t color) {
        glm::vec3 a = m_projection.to_camera(world_a), b = m_projection.to_camera(world_b);
        if (!clip_to_near(a, b)) return;
        glm::vec2 fa = m_projection.to_film(a), fb = m_projection.to_film(b);
        float s0, s1;
        if (!clip_to_film(fa, fb, float(m_projection.width()), float(m_projection.height()), s0,
                          s1))
            return;
        glm::vec2 d = fb - fa;
        float length = std::max(std::abs(d.x), std::abs(d.y)) * (s1 - s0);
        int steps = std::max(1, int(std::ceil(length)));
        for (int k = 0; k <= steps; ++k) {
            float s = s0 + (s1 - s0) * float(k) / float(steps);
            glm::vec2 f = fa + s * d;
            // The film is linear in 1/z: the segment's parameter of film parameter s.
            float t = s * a.z / ((1.0f - s) * b.z + s * a.z);
            plot(int(std::floor(f.x)), int(std::floor(f.y)), color, glm::length(a + t * (b - a)));
        }
    }

private:
    const FilmProjection& m_projection;
    OverlayImage m_pixels;
};

// Per guided light, a line from each node to its importance point (where it has one).
void draw_importance(Rasterizer& r, const Guide& guide) {
    size_t nodes = guide.node_positions.size(), lights = guide.lights.size();
    if (lights == 0 || guide.importance.size() != nodes * lights) return;
    for (size_t n = 0; n < nodes; ++n)
        for (size_t l = 0; l < lights; ++l) {
            glm::vec4 point = guide.importance[n * lights + l];
            if (point.w > 0.0f)
                r.line(guide.node_positions[n], glm::vec3(point), overlay_light_color(l));
        }
}

void draw_graph(Rasterizer& r, const Guide& guide) {
    const auto& nodes = guide.node_positions;
    for (const auto& [a, b] : guide.edges)
        if (a >= 0 && b >= 0 && size_t(a) < nodes.size() && size_t(b) < nodes.size())
            r.line(nodes[size_t(a)], nodes[size_t(b)], kOverlaySkeletonColor);
    for (glm::vec3 node : nodes) r.dot(node, kOverlaySkeletonColor, kNodeRadius);
}

}  // namespace

FilmProjection::FilmProjection(const Camera& camera, uint32_t width, uint32_t height)
    : m_position(camera.position),
      m_tan_half(std::tan(0.5f * camera.yfov)),
      m_aspect(float(width) / float(height)),
      m_width(width),
      m_height(height) {
    // The basis of make_render_params (host/wavefront.cpp).
    m_forward = glm::normalize(camera.forward);
    m_right = glm::normalize(glm::cross(m_forward, camera.up));
    m_up = glm::cross(m_right, m_forward);
}

glm::vec3 FilmProjection::to_camera(glm::vec3 world) const {
    glm::vec3 v = world - m_position;
    return {glm::dot(v, m_right), glm::dot(v, m_up), glm::dot(v, m_forward)};
}

// wf_camera's direction forward + ndc.x tan_half aspect right - ndc.y tan_half up, inverted.
glm::vec2 FilmProjection::to_film(glm::vec3 c) const {
    glm::vec2 ndc(c.x / (c.z * m_tan_half * m_aspect), -c.y / (c.z * m_tan_half));
    return (ndc + 1.0f) * 0.5f * glm::vec2(float(m_width), float(m_height));
}

std::optional<FilmPoint> FilmProjection::project(glm::vec3 world) const {
    glm::vec3 c = to_camera(world);
    if (!(c.z >= kNear)) return std::nullopt;
    return FilmPoint{to_film(c), glm::length(c)};
}

uint32_t overlay_light_color(size_t light) {
    return kLightColors[light % kLightColors.size()];
}

OverlayImage draw_overlay(const Guide& guide, const Camera& camera, uint32_t width,
                          uint32_t height) {
    FilmProjection projection(camera, width, height);
    Rasterizer r(projection);
    // Importance lines under the graph, the lights on top (ties go to the later).
    draw_importance(r, guide);
    draw_graph(r, guide);
    for (size_t l = 0; l < guide.lights.size(); ++l)
        r.dot(guide.lights[l].position, overlay_light_color(l), kLightRadius);
    return r.take();
}

void apply_overlay(Image& image, const OverlayImage& overlay, float exposure_ev) {
    size_t count = size_t(image.width) * image.height;
    if (overlay.size() != count || image.rgb.size() != 3 * count) return;
    float inverse_exposure = std::exp2(-exposure_ev);
    for (size_t i = 0; i < count; ++i) {
        float depth = image.depth.size() == count ? image.depth[i] : 0.0f;
        if (!shared::overlay_visible(overlay[i], depth)) continue;
        glm::vec3 color = shared::overlay_color(overlay[i]) * inverse_exposure;
        for (int c = 0; c < 3; ++c) image.rgb[3 * i + c] = color[c];
    }
}

}  // namespace vkskel
