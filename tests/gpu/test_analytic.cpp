// Scenes with a known answer, rendered by the vkskel program on the Vulkan device: the white
// furnace and a diffuse plane under a parallel rectangular light, with NEE on and off. Each
// compares the image mean with the exact value within a bound from the measured variance.
#include <cmath>

#include <gtest/gtest.h>

#include "host/output_exr.h"
#include "support/gltf_writer.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

// The image mean over pixels and channels and the variance of that mean.
struct MeanEstimate {
    double mean = 0, variance = 0;
};

MeanEstimate mean_of(const Image& image) {
    MeanEstimate e;
    double n = double(image.rgb.size());
    for (size_t i = 0; i < image.rgb.size(); ++i) e.mean += image.rgb[i], e.variance += image.variance[i];
    e.mean /= n;
    // Channels of one pixel are correlated: bound their covariance by treating them as one.
    e.variance = 3.0 * e.variance / (n * n);
    return e;
}

// Renders `scene` and returns its mean estimate; fails the test if vkskel fails.
MeanEstimate render_mean(const TempDir& dir, const TestScene& scene, const std::string& options) {
    scene.write(dir.file("scene.gltf"));
    RunResult run = run_vkskel("--scene " + dir.file("scene.gltf") + " --out " + dir.file("out.exr") +
                               " --quiet " + options);
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    return mean_of(read_exr(dir.file("out.exr")));
}

// |estimate - expected| within 4.5 standard errors (two-sided p ~ 7e-6 per check).
void expect_agrees(const MeanEstimate& e, double expected) {
    double sigma = std::sqrt(e.variance);
    EXPECT_LT(std::abs(e.mean - expected), 4.5 * sigma + 1e-6 * expected)
        << "mean " << e.mean << " expected " << expected << " sigma " << sigma;
    EXPECT_LT(sigma, 0.02 * expected) << "too noisy to test anything";
}

// Inside a closed diffuse sphere of albedo rho emitting Le everywhere, L = Le / (1 - rho).
TestScene furnace(float rho, float le) {
    TestScene scene;
    TestMaterial m;
    m.base_color = glm::vec3(rho);
    m.emission = glm::vec3(le);
    m.double_sided = true;
    int wall = scene.material(m);
    scene.sphere(wall, glm::vec3(0.0f), 1.0f, 12, true);
    TestCamera camera;
    camera.position = glm::vec3(0.1f, 0.2f, 0.0f);
    camera.target = glm::vec3(0.5f, 0.1f, -1.0f);
    camera.yfov = 1.2f;
    scene.camera(camera);
    return scene;
}

// Every sampling strategy must give the exact answer.
class Analytic : public ::testing::TestWithParam<std::string> {
protected:
    std::string sampling() const { return " --sampling " + GetParam(); }
};

INSTANTIATE_TEST_SUITE_P(Sampling, Analytic, ::testing::Values("brdf", "mis", "skeleton"));

TEST_P(Analytic, WhiteFurnaceWithNee) {
    TempDir dir;
    expect_agrees(render_mean(dir, furnace(0.6f, 1.0f), "--width 16 --height 16 --spp 64" + sampling()),
                  1.0 / 0.4);
}

TEST_P(Analytic, WhiteFurnaceWithoutNee) {
    TempDir dir;
    expect_agrees(
        render_mean(dir, furnace(0.6f, 1.0f), "--width 16 --height 16 --spp 64 --no-nee" + sampling()),
        1.0 / 0.4);
}

// The furnace with a smooth, lossless, white dielectric sphere inside: a thin wall (R + T = 1)
// or a solid ball (refracting in and out) leaves the radiance field, so the answer, unchanged.
TestScene furnace_with_glass(float thickness) {
    TestScene scene = furnace(0.6f, 1.0f);
    TestMaterial glass;
    glass.base_color = glm::vec3(1.0f);
    glass.roughness = 0.0f;
    glass.lambert = false;
    glass.transmission = 1.0f;
    glass.thickness = thickness;
    glass.double_sided = true;
    scene.sphere(scene.material(glass), glm::vec3(0.35f, 0.1f, -0.5f), 0.3f, 24, false);
    return scene;
}

TEST_P(Analytic, WhiteFurnaceWithThinWalledGlass) {
    TempDir dir;
    expect_agrees(render_mean(dir, furnace_with_glass(0.0f), "--width 16 --height 16 --spp 64" + sampling()),
                  1.0 / 0.4);
}

TEST_P(Analytic, WhiteFurnaceWithSolidGlass) {
    TempDir dir;
    expect_agrees(render_mean(dir, furnace_with_glass(0.6f), "--width 16 --height 16 --spp 64" + sampling()),
                  1.0 / 0.4);
}

// View factor from a point to a parallel a x b rectangle at height c with one corner above it.
double corner_view_factor(double a, double b, double c) {
    double x = a / c, y = b / c;
    double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * M_PI);
}

// A Lambertian floor of albedo rho under a black, one-sided, downward-facing square light of
// radiance Le at height h: at the point below the light's centre L = rho Le F.
TestScene plane_under_light(float rho, float le, float half, float h) {
    TestScene scene;
    TestMaterial floor_material;
    floor_material.base_color = glm::vec3(rho);
    int floor = scene.material(floor_material);
    TestMaterial light_material;
    light_material.base_color = glm::vec3(0.0f);
    light_material.emission = glm::vec3(le);
    int light = scene.material(light_material);
    float s = 5.0f;
    scene.quad(floor, {-s, 0, -s}, {-s, 0, s}, {s, 0, s}, {s, 0, -s});
    scene.quad(light, {-half, h, -half}, {half, h, -half}, {half, h, half}, {-half, h, half});
    TestCamera camera;
    camera.position = glm::vec3(0.0f, 0.5f * h, 0.0f);
    camera.target = glm::vec3(0.0f);
    camera.up = glm::vec3(0.0f, 0.0f, -1.0f);
    camera.yfov = 0.002f;
    scene.camera(camera);
    return scene;
}

// The plane's exact radiance, rendered with `options`.
void expect_plane_agrees(const std::string& options) {
    const float rho = 0.5f, le = 4.0f, half = 0.5f, h = 1.0f;
    double expected = rho * le * 4.0 * corner_view_factor(half, half, h);
    TempDir dir;
    expect_agrees(render_mean(dir, plane_under_light(rho, le, half, h), options), expected);
}

TEST_P(Analytic, PlaneUnderParallelLight) {
    expect_plane_agrees("--width 16 --height 16 --spp 64" + sampling());
}

TEST_P(Analytic, PlaneUnderParallelLightWithoutNee) {
    expect_plane_agrees("--width 16 --height 16 --spp 256 --no-nee" + sampling());
}

// A slab of absorbing, index-matched (ior 1) material filling the view: each pixel sees what lies
// behind the slab's front face x attenuationColor^(thickness / attenuationDistance) in
// expectation (Beer's law; Fresnel reflection is below 1e-8 at these angles, though the sampler
// still picks the reflection lobe now and then, so pixels are noisy). Behind it, either a
// constant background of 1 (the absorption of the segment before a surface is shaded) or, with
// `emitting_back`, its own back face emitting 1 on both sides (the absorption of the segment
// before an emitter hit seen from inside), with a black background.
void expect_slab_follows_beers_law(bool emitting_back) {
    const float depth = 0.5f, distance = 0.25f;
    TestScene scene;
    TestMaterial tinted;
    tinted.lambert = false;
    tinted.roughness = 0.0f;
    tinted.transmission = 1.0f;
    tinted.ior = 1.0f;
    tinted.thickness = depth;
    tinted.base_color = glm::vec3(1.0f);
    tinted.attenuation_color = glm::vec3(0.8f, 0.5f, 0.2f);
    tinted.attenuation_distance = distance;
    TestMaterial back = tinted;
    if (emitting_back) back.emission = glm::vec3(1.0f), back.double_sided = true;
    int front_material = scene.material(tinted), back_material = scene.material(back);
    float s = 2.0f, z0 = -1.0f, z1 = z0 - depth;
    // The front faces the camera, the back faces away.
    scene.quad(front_material, {-s, -s, z0}, {s, -s, z0}, {s, s, z0}, {-s, s, z0});
    scene.quad(back_material, {-s, -s, z1}, {-s, s, z1}, {s, s, z1}, {s, -s, z1});
    TestCamera camera;
    camera.yfov = 0.1f;
    scene.camera(camera);
    TempDir dir;
    scene.write(dir.file("slab.gltf"));
    std::string background = emitting_back ? " --background 0" : " --background 1";
    RunResult run =
        run_vkskel("--scene " + dir.file("slab.gltf") + " --out " + dir.file("out.exr") +
                   " --quiet --sampling brdf --width 8 --height 8 --spp 64" + background);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    Image image = read_exr(dir.file("out.exr"));
    for (int c = 0; c < 3; ++c) {
        MeanEstimate e;
        double n = double(image.rgb.size() / 3);
        for (size_t i = c; i < image.rgb.size(); i += 3) e.mean += image.rgb[i], e.variance += image.variance[i];
        e.mean /= n;
        e.variance /= n * n;
        double expected = std::pow(double(tinted.attenuation_color[c]), depth / distance);
        EXPECT_LT(std::abs(e.mean - expected), 4.5 * std::sqrt(e.variance) + 1e-6)
            << "channel " << c << " mean " << e.mean << " expected " << expected;
        EXPECT_LT(std::sqrt(e.variance), 0.03 * expected) << "too noisy to test anything";
    }
}

TEST(Volume, AbsorptionFollowsBeersLaw) {
    expect_slab_follows_beers_law(false);
}

TEST(Volume, EmissionSeenFromInsideIsAbsorbedToo) {
    expect_slab_follows_beers_law(true);
}

}  // namespace
}  // namespace vkskel::test
