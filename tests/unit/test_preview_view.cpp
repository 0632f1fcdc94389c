// The preview's pure parts: the progressive schedule covers every pixel once per pass, in the
// headless render's sample order, within the frame budget; the camera controller starts at
// the scene's camera and orbits, dollies and flies as it should.
#include <gtest/gtest.h>

#include <vector>

#include "host/preview_camera.h"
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
