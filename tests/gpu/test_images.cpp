// Image tests: every scene in scenes/ rendered small against its committed reference (rendered
// with many more samples by scripts/make_references.sh), by a block-wise test whose tolerance
// comes from the variance of both images; a render with emission scaled by 1.05 must fail it;
// NEE on and off must agree; the same seed must give the same image.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/output_exr.h"
#include "support/image_compare.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

const std::vector<std::string> SCENES = {"cornell-box", "door", "corridor", "glossy"};
const std::string RENDER = " --width 64 --sampling brdf --quiet";
const int BLOCK = 8;
// Per comparison; with a handful of comparisons the suite's false-alarm rate stays below 1e-4.
const double ALPHA = 1e-5;

std::string scene_path(const std::string& name) {
    return std::string(VKSKEL_SCENES_DIR) + "/" + name + ".gltf";
}

// An image and the samples per pixel it has.
struct Render {
    Image image;
    uint32_t spp = 0;
};

Render read_render(const std::string& path) {
    Render r;
    ImageMetadata meta;
    r.image = read_exr(path, &meta);
    r.spp = meta.spp;
    return r;
}

Render reference(const std::string& name) {
    return read_render(std::string(VKSKEL_TEST_DATA) + "/references/" + name + ".exr");
}

Render render(const TempDir& dir, const std::string& scene, const std::string& options) {
    std::string out = dir.file("render.exr");
    RunResult run = run_vkskel("--scene " + scene + " --out " + out + RENDER + " " + options);
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    return read_render(out);
}

Comparison compare(const Render& test, const Render& ref,
                   TestVariance variance = TestVariance::from_reference) {
    return compare_images(test.image, test.spp, ref.image, ref.spp, BLOCK, variance);
}

// A copy of the scene whose every emission is scaled by `factor` (through the strength).
std::string scaled_emission_copy(const TempDir& dir, const std::string& name, double factor) {
    std::ifstream in(scene_path(name));
    nlohmann::json gltf = nlohmann::json::parse(in);
    for (auto& material : gltf["materials"]) {
        if (!material.contains("emissiveFactor")) continue;
        auto& ext = material["extensions"]["KHR_materials_emissive_strength"];
        double strength = ext.is_object() ? ext.value("emissiveStrength", 1.0) : 1.0;
        ext["emissiveStrength"] = strength * factor;
    }
    std::string path = dir.file(name + "-scaled.gltf");
    std::ofstream(path) << gltf.dump();
    return path;
}

class SceneImage : public ::testing::TestWithParam<std::string> {};

// The indirectly lit scenes are the noisiest (heavy-tailed): they get more samples.
std::string test_spp(const std::string& scene) {
    return scene == "door" || scene == "corridor" ? "256" : "64";
}

TEST_P(SceneImage, MatchesReference) {
    TempDir dir;
    std::string options = "--seed 7 --spp " + test_spp(GetParam());
    Comparison c = compare(render(dir, scene_path(GetParam()), options), reference(GetParam()));
    EXPECT_GT(c.p_value, ALPHA) << c.describe();
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneImage, ::testing::ValuesIn(SCENES));

TEST(ImageTest, EmissionScaledBy105Fails) {
    TempDir dir;
    std::string scaled = scaled_emission_copy(dir, "cornell-box", 1.05);
    Comparison c = compare(render(dir, scaled, "--seed 7 --spp 64"), reference("cornell-box"));
    EXPECT_LT(c.p_value, ALPHA) << c.describe();
}

TEST(ImageTest, NeeOffAgreesWithReference) {
    TempDir dir;
    Comparison c = compare(render(dir, scene_path("cornell-box"), "--seed 11 --no-nee --spp 256"),
                           reference("cornell-box"), TestVariance::own);
    EXPECT_GT(c.p_value, ALPHA) << c.describe();
}

TEST(ImageTest, SameSeedSameImage) {
    TempDir dir;
    Image a = render(dir, scene_path("glossy"), "--seed 3 --spp 4").image;
    Image b = render(dir, scene_path("glossy"), "--seed 3 --spp 4").image;
    Image c = render(dir, scene_path("glossy"), "--seed 4 --spp 4").image;
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_NE(a.rgb, c.rgb);
}

}  // namespace
}  // namespace vkskel::test
