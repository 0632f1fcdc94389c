// Alpha MASK and BLEND on the device, in scenes built by hand: a black occluder between a
// directional light and a floor casts the shadow its alpha says (a cut-out texture, per-material
// factors below and above the cutoff, BLEND 0.5 half as dark); a BLEND emitter seen by the
// camera blends with the background; a BLEND emitter lights a floor with alpha times its light,
// with NEE on (light samples weighted by coverage) and off (rays passing through it).
#include <cmath>

#include <gtest/gtest.h>

#include "in_process.h"

namespace vkskel::test {
namespace {

const uint32_t SIZE = 64;
const glm::vec3 ALBEDO(0.5f);
const float IRRADIANCE = 2.0f;

// A floor y = 0 of albedo 0.5 under a directional light straight down; the camera at height 1
// looks down on it with a 90 degree field, seeing x, z in [-1, 1]; image x is world x, image
// rows grow with z.
SceneBuilder lit_floor() {
    SceneBuilder b;
    float s = 20.0f;
    b.quad(b.material(lambert(ALBEDO)), {-s, 0, -s}, {-s, 0, s}, {s, 0, s}, {s, 0, -s});
    PunctualLight sun;
    sun.type = PunctualType::Directional;
    sun.direction = {0, -1, 0};
    sun.intensity = IRRADIANCE;
    b.scene.lights = {sun};
    return b;
}

Camera down_camera() {
    return look_at({0, 1, 0}, {0, 0, 0}, {0, 0, -1}, float(M_PI / 2));
}

// The unshadowed floor's radiance: rho / pi E.
float lit_value() {
    return ALBEDO.x * float(M_1_PI) * IRRADIANCE;
}

// A black occluder at height 2 over x, z in [x0, x1] x [-1, 1], facing down, uv (x, z) mapped
// to [0, 1] over the view.
void add_occluder(SceneBuilder& b, const Material& m, float x0, float x1) {
    auto uv = [](float x, float z) { return glm::vec2(0.5f * (x + 1.0f), 0.5f * (z + 1.0f)); };
    b.quad(b.material(m), {x0, 2, -1}, {x1, 2, -1}, {x1, 2, 1}, {x0, 2, 1}, uv(x0, -1), uv(x1, -1),
           uv(x1, 1), uv(x0, 1));
}

Material black(AlphaMode mode, float alpha) {
    Material m = lambert(glm::vec3(0.0f));
    m.alpha_mode = mode;
    m.alpha = alpha;
    return m;
}

// The fraction of pixels of `image` (red channel) within 1e-4 of `value`.
double fraction_at(const Image& image, float value) {
    int n = 0;
    for (size_t i = 0; i < image.rgb.size(); i += 3)
        n += std::abs(image.rgb[i] - value) <= 1e-4f * (value + 1e-3f);
    return double(n) / double(image.rgb.size() / 3);
}

// A 2 x 2 checker of alpha (opaque, cut; cut, opaque) under the occluder: the floor is lit
// exactly below the cut-out texels, half the view, the shadow exactly where the texture says.
TEST(Alpha, MaskCutoutTextureShadow) {
    SceneBuilder b = lit_floor();
    Material m = black(AlphaMode::Mask, 1.0f);
    m.base_color_texture.image =
        b.image(2, 2, {0, 0, 0, 255, 0, 0, 0, 20, 0, 0, 0, 20, 0, 0, 0, 255});
    m.base_color_texture.sampler.nearest = true;
    add_occluder(b, m, -1, 1);
    RenderOptions options;
    options.spp = 4;
    Image image = render_in_process(b.scene, down_camera(), options);
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x) {
            bool cut = (x < SIZE / 2) != (y < SIZE / 2);
            float expected = cut ? lit_value() : 0.0f;
            ASSERT_NEAR(image.rgb[3 * (y * SIZE + x)], expected, 1e-4f * lit_value())
                << x << "," << y;
        }
    EXPECT_DOUBLE_EQ(fraction_at(image, lit_value()), 0.5);
}

// Per-material alpha factors, cutoff 0.5: 0.3 lets the light through (left half), 0.7 stops
// it (right half).
TEST(Alpha, MaskFactorShadow) {
    SceneBuilder b = lit_floor();
    add_occluder(b, black(AlphaMode::Mask, 0.3f), -1, 0);
    add_occluder(b, black(AlphaMode::Mask, 0.7f), 0, 1);
    RenderOptions options;
    options.spp = 4;
    Image image = render_in_process(b.scene, down_camera(), options);
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x)
            ASSERT_NEAR(image.rgb[3 * (y * SIZE + x)], x < SIZE / 2 ? lit_value() : 0.0f,
                        1e-4f * lit_value())
                << x << "," << y;
}

// BLEND with alpha 0.5 over the whole view: each shadow ray passes with probability 0.5, so the
// floor is half as bright in expectation.
TEST(Alpha, BlendHalfShadow) {
    SceneBuilder b = lit_floor();
    add_occluder(b, black(AlphaMode::Blend, 0.5f), -1, 1);
    RenderOptions options;
    options.spp = 16;
    Image image = render_in_process(b.scene, down_camera(), options);
    Image expected = expected_image(down_camera(), SIZE, SIZE, 1,
                                    [](glm::vec3) { return glm::vec3(0.5f * lit_value()); });
    expect_matches(image, options.spp, expected);
    // Not a uniform half: each sample is lit or not.
    EXPECT_GT(image.variance[0], 0.0f);
}

// A BLEND emitter of radiance 1 and alpha 0.5 in front of a background of 2: half the camera
// rays stop at it, half see the background: 1.5 in expectation.
TEST(Alpha, BlendSurfaceSeenByCamera) {
    SceneBuilder b;
    Material m = emitter(glm::vec3(1.0f));
    m.alpha_mode = AlphaMode::Blend;
    m.alpha = 0.5f;
    b.quad(b.material(m), {-2, -2, -1}, {2, -2, -1}, {2, 2, -1}, {-2, 2, -1});
    Camera camera = look_at(glm::vec3(0.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), 1.0f);
    RenderOptions options;
    options.spp = 16;
    options.background = glm::vec3(2.0f);
    Image image = render_in_process(b.scene, camera, options);
    Image expected =
        expected_image(camera, SIZE, SIZE, 1, [](glm::vec3) { return glm::vec3(1.5f); });
    expect_matches(image, options.spp, expected);
}

// A MASK emitter with a cut-out checker seen by the camera: its texels or the background.
TEST(Alpha, MaskSurfaceSeenByCamera) {
    SceneBuilder b;
    Material m = emitter(glm::vec3(1.0f));
    m.alpha_mode = AlphaMode::Mask;
    m.base_color_texture.image =
        b.image(2, 2, {0, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 255});
    m.base_color_texture.sampler.nearest = true;
    b.quad(b.material(m), {-2, -2, -1}, {2, -2, -1}, {2, 2, -1}, {-2, 2, -1}, {-0.5f, 1.5f},
           {1.5f, 1.5f}, {1.5f, -0.5f}, {-0.5f, -0.5f});
    Camera camera =
        look_at(glm::vec3(0.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), float(M_PI / 2));
    RenderOptions options;
    options.spp = 4;
    options.background = glm::vec3(3.0f);
    Image image = render_in_process(b.scene, camera, options);
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x) {
            bool cut = (x < SIZE / 2) != (y < SIZE / 2);
            ASSERT_NEAR(image.rgb[3 * (y * SIZE + x)], cut ? 3.0f : 1.0f, 1e-4f) << x << "," << y;
        }
}

// View factor from a point to a parallel a x b rectangle at height c with one corner above it.
double corner_view_factor(double a, double b, double c) {
    double x = a / c, y = b / c;
    double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * M_PI);
}

// A floor of albedo 0.5 under a downward square BLEND emitter (alpha 0.5, radiance 4) at height
// 1, seen at the point below its centre: L = alpha rho Le 4 F.
class BlendEmitter : public ::testing::TestWithParam<bool> {};

TEST_P(BlendEmitter, LightsWithAlphaTimesItsRadiance) {
    bool nee = GetParam();
    SceneBuilder b;
    b.quad(b.material(lambert(ALBEDO)), {-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5});
    Material light = emitter(glm::vec3(4.0f));
    light.alpha_mode = AlphaMode::Blend;
    light.alpha = 0.5f;
    b.quad(b.material(light), {-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f},
           {-0.5f, 1, 0.5f});
    Camera camera = look_at({0, 0.5f, 0}, {0, 0, 0}, {0, 0, -1}, 0.002f);
    RenderOptions options;
    options.width = options.height = 16;
    options.spp = nee ? 64 : 512;
    options.nee = nee;
    Image image = render_in_process(b.scene, camera, options);
    double expected = 0.5 * 0.5 * 4.0 * 4.0 * corner_view_factor(0.5, 0.5, 1.0);
    double mean = 0, variance = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i)
        mean += image.rgb[i], variance += image.variance[i];
    double n = double(image.rgb.size());
    mean /= n;
    double sigma = std::sqrt(3.0 * variance) / n;  // the channels are one estimate
    EXPECT_NEAR(mean, expected, 4.5 * sigma + 1e-6) << "sigma " << sigma;
    EXPECT_LT(sigma, 0.02 * expected) << "too noisy to test anything";
}

INSTANTIATE_TEST_SUITE_P(Nee, BlendEmitter, ::testing::Values(true, false), [](const auto& info) {
    return std::string(info.param ? "NeeOn" : "NeeOff");
});

}  // namespace
}  // namespace vkskel::test
