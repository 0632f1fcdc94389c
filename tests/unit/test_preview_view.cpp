// The preview's pure parts: the progressive schedule covers every pixel once per pass, in the
// headless render's sample order, within the frame budget; the camera controller starts at
// the scene's camera and orbits, dollies and flies as it should; the skeleton overlay lands
// where the camera's rays are, with the depth they have.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "host/output_png.h"
#include "host/preview_camera.h"
#include "host/preview_overlay.h"
#include "host/preview_refine.h"

using namespace vkskel;

namespace {

// A clock that the fake renderer advances by `seconds_per_pixel` per pixel rendered.
struct FakeDevice {
    double now = 0, seconds_per_pixel = 1e-6;
    std::vector<std::vector<int>> hits;  // [sample][pixel]
    Refiner::RenderPixels render() {
        return [this](uint32_t sample, uint32_t first, uint32_t count) {
            if (hits.size() <= sample)
                hits.resize(sample + 1, std::vector<int>(hits.empty() ? 0 : hits[0].size()));
            for (uint32_t p = first; p < first + count; ++p) ++hits[sample].at(p);
            now += seconds_per_pixel * count;
        };
    }
};

}  // namespace

TEST(PreviewRefine, EveryPixelOncePerPassInSampleOrder) {
    FakeDevice device;
    device.hits.assign(1, std::vector<int>(10000, 0));
    RefineSettings s;
    s.pixels = 10000, s.max_piece = 3000, s.target_spp = 3, s.frame_budget = 0.002;
    Refiner refiner(s, [&] { return device.now; });
    int frames = 0;
    while (!refiner.done() && frames < 1000) refiner.refine(device.render()), ++frames;
    ASSERT_TRUE(refiner.done());
    EXPECT_EQ(refiner.complete_passes(), 3u);
    ASSERT_EQ(device.hits.size(), 3u);
    for (const auto& pass : device.hits)
        for (int hit : pass) ASSERT_EQ(hit, 1);
    EXPECT_GT(frames, 10) << "a 2 ms budget at 1 us per pixel is about 2000 pixels a frame";
}

TEST(PreviewRefine, PiecesFitTheBudget) {
    FakeDevice device;
    device.hits.assign(1, std::vector<int>(1 << 20, 0));
    RefineSettings s;
    s.pixels = 1 << 20, s.max_piece = 1 << 18, s.target_spp = 1000, s.frame_budget = 0.05;
    device.seconds_per_pixel = 1e-6;
    Refiner refiner(s, [&] { return device.now; });
    refiner.refine(device.render());  // learns the speed
    for (int i = 0; i < 5; ++i) {
        double start = device.now;
        refiner.refine(device.render());
        EXPECT_LE(device.now - start, 0.05 * 1.05);
        EXPECT_GE(device.now - start, 0.05 * 0.5);
    }
    // A restart begins a new accumulation at sample 0.
    refiner.restart(1 << 20, 1 << 18);
    EXPECT_EQ(refiner.complete_passes(), 0u);
}

TEST(PreviewRefine, TimeLimitStopsAfterAPass) {
    FakeDevice device;
    device.hits.assign(1, std::vector<int>(100, 0));
    RefineSettings s;
    s.pixels = 100, s.max_piece = 100, s.target_spp = 1000, s.time_limit = 1.0,
    s.frame_budget = 0.1;
    device.seconds_per_pixel = 0.01;  // one pass a second
    Refiner refiner(s, [&] { return device.now; });
    while (!refiner.done()) refiner.refine(device.render());
    EXPECT_GE(refiner.complete_passes(), 1u);
    EXPECT_LE(refiner.complete_passes(), 2u);
}

namespace {

Camera scene_camera() {
    Camera c;
    c.position = {0, 1, 5};
    c.forward = glm::normalize(glm::vec3(0, 0, -1));
    c.up = {0, 1, 0};
    return c;
}

Bounds unit_box() {
    Bounds b;
    b.extend({-1, 0, -1});
    b.extend({1, 2, 1});
    return b;
}

void expect_near(glm::vec3 a, glm::vec3 b) {
    EXPECT_NEAR(a.x, b.x, 1e-4f);
    EXPECT_NEAR(a.y, b.y, 1e-4f);
    EXPECT_NEAR(a.z, b.z, 1e-4f);
}

}  // namespace

TEST(PreviewCamera, StartsAtTheSceneCameraAndResets) {
    CameraController controller(scene_camera(), unit_box());
    expect_near(controller.camera().position, {0, 1, 5});
    expect_near(controller.camera().forward, {0, 0, -1});
    controller.orbit({100, 20});
    controller.reset();
    expect_near(controller.camera().position, {0, 1, 5});
}

TEST(PreviewCamera, OrbitKeepsTheTargetAndDistance) {
    CameraController controller(scene_camera(), unit_box());
    glm::vec3 target{0, 1, 0};  // the point of the axis nearest the box's centre
    controller.orbit({200, -50});
    const Camera& c = controller.camera();
    EXPECT_NEAR(glm::length(target - c.position), 5.0f, 1e-3f);
    expect_near(glm::normalize(target - c.position), c.forward);
    EXPECT_NEAR(glm::dot(c.forward, c.up), 0.0f, 1e-5f);
    EXPECT_GT(c.up.y, 0.0f);
}

TEST(PreviewCamera, DollyAndFly) {
    CameraController controller(scene_camera(), unit_box());
    controller.dolly(2);
    EXPECT_LT(glm::length(controller.camera().position - glm::vec3(0, 1, 0)), 5.0f);
    glm::vec3 before = controller.camera().position;
    controller.fly({0, 0, 1}, 0.1f);  // forward: -Z
    EXPECT_LT(controller.camera().position.z, before.z);
    controller.fly({0, 1, 0}, 0.1f);  // up
    EXPECT_GT(controller.camera().position.y, before.y);
}

// The skeleton overlay: points land on the pixel that wf_camera.comp's ray through them starts
// from, at the ray's distance; lines, dots and colours as drawn; the film's depth hides them.
namespace {

// wf_camera.comp's camera direction through film point `film` (pixel plus jitter), from the
// basis of make_render_params: forward + ndc.x tan(yfov/2) aspect right - ndc.y tan(yfov/2) up.
glm::vec3 camera_ray(const Camera& c, uint32_t width, uint32_t height, glm::vec2 film) {
    glm::vec3 right = glm::normalize(glm::cross(c.forward, c.up));
    glm::vec3 up = glm::cross(right, c.forward);
    glm::vec2 ndc = 2.0f * film / glm::vec2(float(width), float(height)) - 1.0f;
    float tan_half = std::tan(0.5f * c.yfov), aspect = float(width) / float(height);
    return glm::normalize(c.forward + ndc.x * tan_half * aspect * right - ndc.y * tan_half * up);
}

// A camera at the origin looking down -Z (a rolled up vector, to catch a mixed-up basis).
Camera overlay_camera() {
    Camera c;
    c.position = {0, 0, 0};
    c.forward = {0, 0, -1};
    c.up = glm::normalize(glm::vec3(0.3f, 1.0f, 0.0f));
    c.yfov = 0.9f;
    return c;
}

// Two nodes and an edge across the view, one guided light with an importance point per node.
Guide overlay_guide() {
    Guide g;
    g.node_positions = {{-1.0f, 0.0f, -4.0f}, {1.0f, 0.0f, -4.0f}};
    g.edges = {{0, 1}};
    g.lights = {{{0.0f, 1.0f, -4.0f}, 1.0}};
    g.importance = {{-1.0f, 1.0f, -4.0f, 1.0f}, {1.0f, 1.0f, -4.0f, 0.0f}};  // node 1: none
    return g;
}

const shared::OverlayPixel& pixel_at(const OverlayImage& overlay, uint32_t width, glm::vec2 film) {
    return overlay.at(size_t(std::floor(film.y)) * width + size_t(std::floor(film.x)));
}

}  // namespace

TEST(PreviewOverlay, ProjectionInvertsTheCameraRay) {
    Camera c = overlay_camera();
    const uint32_t width = 96, height = 64;
    FilmProjection projection(c, width, height);
    for (glm::vec2 film : {glm::vec2(0.5f, 0.5f), glm::vec2(10.25f, 50.75f), glm::vec2(95.9f, 3.1f),
                           glm::vec2(48.0f, 32.0f)}) {
        glm::vec3 d = camera_ray(c, width, height, film);
        std::optional<FilmPoint> p = projection.project(c.position + 3.5f * d);
        ASSERT_TRUE(p.has_value());
        EXPECT_NEAR(p->film.x, film.x, 1e-3f);
        EXPECT_NEAR(p->film.y, film.y, 1e-3f);
        EXPECT_NEAR(p->depth, 3.5f, 1e-4f);
    }
    EXPECT_FALSE(projection.project(c.position - c.forward).has_value()) << "behind the camera";
}

TEST(PreviewOverlay, DrawsGraphImportanceAndLights) {
    Camera c = overlay_camera();
    const uint32_t width = 96, height = 64;
    Guide g = overlay_guide();
    OverlayImage overlay = draw_overlay(g, c, width, height);
    ASSERT_EQ(overlay.size(), size_t(width) * height);
    FilmProjection projection(c, width, height);
    auto film = [&](glm::vec3 p) { return projection.project(p)->film; };
    // The nodes, the middle of their edge, the light: drawn in their colours, at their depth.
    const shared::OverlayPixel& node = pixel_at(overlay, width, film(g.node_positions[0]));
    EXPECT_EQ(node.color, kOverlaySkeletonColor);
    EXPECT_NEAR(node.depth, glm::length(g.node_positions[0]), 1e-3f);
    EXPECT_EQ(pixel_at(overlay, width, film({0.0f, 0.0f, -4.0f})).color, kOverlaySkeletonColor);
    EXPECT_EQ(pixel_at(overlay, width, film(g.lights[0].position)).color, overlay_light_color(0));
    // Node 0's importance line, halfway up; node 1 has no valid point, so no line above it.
    EXPECT_EQ(pixel_at(overlay, width, film({-1.0f, 0.5f, -4.0f})).color, overlay_light_color(0));
    EXPECT_EQ(pixel_at(overlay, width, film({1.0f, 0.5f, -4.0f})).color, 0u);
    // Nothing elsewhere: every drawn pixel is one of these few features.
    size_t drawn = 0;
    for (const auto& p : overlay) drawn += p.color != 0u;
    EXPECT_GT(drawn, 30u);
    EXPECT_LT(drawn, 150u);
    EXPECT_NE(overlay_light_color(0), overlay_light_color(1));
}

// A line that recedes from the camera along the film's middle row: each pixel holds the depth
// of a point of the segment that projects into it (1/z is linear on the film, depth is not).
TEST(PreviewOverlay, LineDepthIsPerspectiveCorrect) {
    Camera c;  // at the origin looking down -Z, +Y up: camera space x is world x, z is -world z
    c.yfov = 0.9f;
    const uint32_t width = 96, height = 63;  // the middle row's centre is film y 31.5
    glm::vec3 a{-1.0f, 0.0f, -1.0f}, b{2.0f, 0.0f, -10.0f};
    Guide g;
    g.node_positions = {a, b};
    g.edges = {{0, 1}};
    OverlayImage overlay = draw_overlay(g, c, width, height);
    float k_per_ndc = std::tan(0.5f * c.yfov) * float(width) / float(height);
    // The depth of the segment's point that projects to film column x (an end beyond it).
    auto depth_at_film_x = [&](float x) {
        float k = (2.0f * x / float(width) - 1.0f) * k_per_ndc;  // x_cam = k z_cam there
        float fa = a.x - k * -a.z, fb = b.x - k * -b.z;
        return glm::length(glm::mix(a, b, std::clamp(fa / (fa - fb), 0.0f, 1.0f)));
    };
    int checked = 0;
    for (uint32_t x = 0; x < width; ++x) {
        const shared::OverlayPixel& p = overlay[31 * width + x];
        if (p.color != kOverlaySkeletonColor) continue;
        float d0 = depth_at_film_x(float(x)), d1 = depth_at_film_x(float(x + 1));
        EXPECT_GE(p.depth, std::min(d0, d1) - 1e-3f) << x;
        EXPECT_LE(p.depth, std::max(d0, d1) + 1e-3f) << x;
        ++checked;
    }
    EXPECT_GT(checked, 20);
}

// A segment from behind the camera to far away and one wholly behind: only the visible part,
// within the film.
TEST(PreviewOverlay, ClipsAtTheCameraAndTheFilm) {
    Camera c = overlay_camera();
    const uint32_t width = 64, height = 64;
    Guide g;
    g.node_positions = {
        {0.2f, 0.1f, 5.0f}, {0.2f, 0.1f, -1e6f}, {1.0f, 0.0f, 1.0f}, {-1.0f, 0.0f, 2.0f}};
    g.edges = {{0, 1}, {2, 3}};
    OverlayImage overlay = draw_overlay(g, c, width, height);
    FilmProjection projection(c, width, height);
    // The far end projects into the film (near the centre); the line runs from it to an edge.
    std::optional<FilmPoint> far = projection.project(g.node_positions[1]);
    ASSERT_TRUE(far.has_value());
    EXPECT_EQ(pixel_at(overlay, width, far->film).color, kOverlaySkeletonColor);
    // A point of the visible part (in front of the camera) is on the line.
    std::optional<FilmPoint> near = projection.project({0.2f, 0.1f, -2.0f});
    ASSERT_TRUE(near.has_value());
    bool on_line = false;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            on_line |= pixel_at(overlay, width, near->film + glm::vec2(dx, dy)).color != 0u;
    EXPECT_TRUE(on_line);
    size_t drawn = 0;
    for (const auto& p : overlay) drawn += p.color != 0u;
    EXPECT_GT(drawn, 10u);
    EXPECT_LT(drawn, 200u);
}

// The PNG of a screenshot: overlay pixels that the film's surface does not hide become their
// colour after exposure and the sRGB curve; hidden ones and the rest keep the film's value.
TEST(PreviewOverlay, ApplyOverlayDepthTestsAgainstTheFilm) {
    Image image;
    image.width = 3, image.height = 1;
    image.rgb = {0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f};
    image.depth = {5.0f, 1.0f, 0.0f};  // behind the drawn point, in front of it, no hit
    uint32_t color = overlay_light_color(0);
    OverlayImage overlay = {{color, 2.0f}, {color, 2.0f}, {color, 2.0f}};
    float ev = 1.5f;
    apply_overlay(image, overlay, ev);
    glm::vec3 rgb = shared::overlay_color({color, 0.0f});
    for (int ch = 0; ch < 3; ++ch) {
        uint8_t expected = rgb[ch] > 0.5f ? 255 : 0;
        EXPECT_EQ(encode_srgb8(image.rgb[0 + ch], ev), expected);
        EXPECT_EQ(image.rgb[3 + ch], 0.2f) << "hidden by the nearer surface";
        EXPECT_EQ(encode_srgb8(image.rgb[6 + ch], ev), expected);
    }
}
