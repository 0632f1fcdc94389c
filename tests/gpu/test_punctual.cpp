// KHR_lights_punctual on the device, in scenes built by hand: a point light over a diffuse
// plane gives rho / pi I cos / r^2 per pixel; a spot light's cone is full inside the inner cone,
// black outside the outer one and follows the extension's smooth attenuation between; a
// directional light gives rho / pi E cos everywhere. And a glTF file lit by a point light alone
// (Cubes.glb) renders lit, without a warning.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "host/light_power.h"
#include "host/output_exr.h"
#include "in_process.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

const uint32_t SIZE = 64;
const glm::vec3 ALBEDO(0.5f, 0.4f, 0.3f);

// A Lambertian floor y = 0, facing up.
SceneBuilder floor_scene() {
    SceneBuilder b;
    float s = 20.0f;
    b.quad(b.material(lambert(ALBEDO)), {-s, 0, -s}, {-s, 0, s}, {s, 0, s}, {s, 0, -s});
    return b;
}

// Where a ray from `origin` meets the floor, or nothing.
bool floor_point(glm::vec3 origin, glm::vec3 d, glm::vec3& p) {
    float t = hit_plane_y(origin, d, 0.0f);
    if (t < 0.0f) return false;
    p = origin + t * d;
    return true;
}

// rho / pi I cos / r^2 (times the spot attenuation) at floor point p.
glm::vec3 lit_by(const PunctualLight& l, glm::vec3 p) {
    glm::vec3 to = l.position - p;
    float r2 = glm::dot(to, to);
    glm::vec3 wi = to / std::sqrt(r2);
    float attenuation = 1.0f;
    if (l.type == PunctualType::Spot) {
        glm::vec2 cone = spot_cone(l.inner_cone, l.outer_cone);
        attenuation = std::pow(
            std::clamp(glm::dot(glm::normalize(l.direction), -wi) * cone.x + cone.y, 0.0f, 1.0f),
            2.0f);
    }
    return ALBEDO * float(M_1_PI) * l.color * l.intensity * attenuation * std::max(wi.y, 0.0f) / r2;
}

// With `with_emitter`, an emitter facing away from the floor takes most of the light choice:
// the point light's share is divided out again.
class PointLight : public ::testing::TestWithParam<bool> {};

TEST_P(PointLight, OverDiffusePlane) {
    SceneBuilder b = floor_scene();
    PunctualLight light;
    light.position = {0.3f, 1.0f, -0.2f};
    light.color = {1.0f, 0.5f, 0.25f};
    light.intensity = 2.0f;
    b.scene.lights = {light};
    if (GetParam())
        b.quad(b.material(emitter(glm::vec3(5.0f))), {-1, 3, -1}, {-1, 3, 1}, {1, 3, 1},
               {1, 3, -1});
    Camera camera = look_at({0, 2, 2}, {0, 0, 0}, {0, 1, 0}, 0.6f);
    RenderOptions options;
    options.spp = GetParam() ? 64 : 16;
    Image image = render_in_process(b.scene, camera, options);
    Image expected = expected_image(camera, SIZE, SIZE, 16, [&](glm::vec3 d) {
        glm::vec3 p;
        return floor_point(camera.position, d, p) ? lit_by(light, p) : glm::vec3(0.0f);
    });
    expect_matches(image, options.spp, expected);
}

INSTANTIATE_TEST_SUITE_P(Punctual, PointLight, ::testing::Values(false, true),
                         [](const auto& info) {
                             return std::string(info.param ? "WithEmitter" : "Alone");
                         });

// Looking straight down on a spot 1 above the floor (inner 0.3, outer 0.5 rad): the cone's
// rim spans radii tan 0.3 to tan 0.5 on the floor.
TEST(Punctual, SpotLightConeEdge) {
    SceneBuilder b = floor_scene();
    PunctualLight spot;
    spot.type = PunctualType::Spot;
    spot.position = {0, 1, 0};
    spot.direction = {0, -1, 0};
    spot.intensity = 3.0f;
    spot.inner_cone = 0.3f;
    spot.outer_cone = 0.5f;
    b.scene.lights = {spot};
    Camera camera = look_at({0, 2, 0}, {0, 0, 0}, {0, 0, -1}, 2.0f * std::atan(0.4f));
    RenderOptions options;
    options.spp = 16;
    Image image = render_in_process(b.scene, camera, options);
    Image expected = expected_image(camera, SIZE, SIZE, 16, [&](glm::vec3 d) {
        glm::vec3 p;
        return floor_point(camera.position, d, p) ? lit_by(spot, p) : glm::vec3(0.0f);
    });
    expect_matches(image, options.spp, expected);
    // The floor spans radius 0.8 at the view's edges: inside tan 0.3 the full I cos / r^2 of
    // a point light, beyond tan 0.5 black, and the rim in between neither.
    PunctualLight point = spot;
    point.type = PunctualType::Point;
    Image unattenuated = expected_image(camera, SIZE, SIZE, 16, [&](glm::vec3 d) {
        glm::vec3 p;
        return floor_point(camera.position, d, p) ? lit_by(point, p) : glm::vec3(0.0f);
    });
    int inner = 0, outer = 0, rim = 0;
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x) {
            glm::vec3 p(0.0f);
            floor_point(camera.position, camera_direction(camera, SIZE, SIZE, {x + 0.5f, y + 0.5f}),
                        p);
            float r = std::hypot(p.x, p.z);
            size_t i = 3 * (y * SIZE + x);
            float value = image.rgb[i], full = unattenuated.rgb[i];
            if (r < std::tan(0.3f) - 0.02f) {
                EXPECT_NEAR(value, full, 5.0f * std::sqrt(image.variance[i]) + 1e-4f * full)
                    << x << "," << y;
                ++inner;
            } else if (r > std::tan(0.5f) + 0.02f) {
                EXPECT_EQ(value, 0.0f) << x << "," << y;
                ++outer;
            } else if (r > std::tan(0.3f) + 0.02f && r < std::tan(0.5f) - 0.02f) {
                EXPECT_GT(value, 0.0f) << x << "," << y;
                EXPECT_LT(value, full) << x << "," << y;
                ++rim;
            }
        }
    EXPECT_GT(inner, 100);
    EXPECT_GT(outer, 100);
    EXPECT_GT(rim, 100);
}

TEST(Punctual, DirectionalLightOnPlane) {
    SceneBuilder b = floor_scene();
    PunctualLight sun;
    sun.type = PunctualType::Directional;
    sun.direction = {0.6f, -0.8f, 0.0f};
    sun.color = {1.0f, 1.0f, 0.5f};
    sun.intensity = 3.0f;
    b.scene.lights = {sun};
    Camera camera = look_at({0, 2, 2}, {0, 0, 0}, {0, 1, 0}, 0.6f);
    RenderOptions options;
    options.spp = 4;
    Image image = render_in_process(b.scene, camera, options);
    glm::vec3 expected = ALBEDO * float(M_1_PI) * sun.color * sun.intensity * 0.8f;
    for (size_t i = 0; i < image.rgb.size(); ++i)
        ASSERT_NEAR(image.rgb[i], expected[i % 3], 1e-4f * expected[i % 3]) << "pixel " << i / 3;
}

// Light from below the floor does not reach its top.
TEST(Punctual, DirectionalLightFromBelowIsBlack) {
    SceneBuilder b = floor_scene();
    PunctualLight sun;
    sun.type = PunctualType::Directional;
    sun.direction = {0.0f, 1.0f, 0.0f};
    b.scene.lights = {sun};
    RenderOptions options;
    options.spp = 2;
    Image image =
        render_in_process(b.scene, look_at({0, 2, 2}, {0, 0, 0}, {0, 1, 0}, 0.6f), options);
    for (float v : image.rgb) ASSERT_EQ(v, 0.0f);
}

// Cubes.glb has no emitter, only a KHR_lights_punctual point light.
TEST(Punctual, PointLitSampleRendersLit) {
    std::string path = std::string(VKSKEL_SAMPLES_DIR) + "/Cubes.glb";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "sample models not found at " << path;
    TempDir dir;
    RunResult run = run_vkskel("--scene " + path + " --out " + dir.file("c.exr") +
                               " --width 32 --spp 4 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_EQ(run.stderr_text, "");
    Image image = read_exr(dir.file("c.exr"));
    float brightest = 0;
    for (float v : image.rgb) brightest = std::max(brightest, v);
    EXPECT_GT(brightest, 0.1f);
}

}  // namespace
}  // namespace vkskel::test
