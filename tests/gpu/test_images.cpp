// Image tests: every scene in scenes/ rendered small against its committed reference (rendered
// with many more samples by scripts/make_references.sh), by a block-wise test whose tolerance
// comes from the variance of both images; a render with emission scaled by 1.05 must fail it;
// NEE on and off must agree; the same seed must give the same image.
#include <cctype>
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
const std::string RENDER = " --width 64 --quiet";
const int BLOCK = 8;
const int NEE_OFF_BLOCK = 16;
// Per comparison; with a handful of comparisons the suite's false-alarm rate stays below 1e-4.
const double ALPHA = 1e-5;

std::string scene_path(const std::string& name) {
    return std::string(VKSKEL_SCENES_DIR) + "/" + name + ".gltf";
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
                   TestVariance variance = TestVariance::from_reference, int block = BLOCK) {
    return compare_images(test.image, test.spp, ref.image, ref.spp, block, variance);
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
    std::string options = "--sampling brdf --seed 7 --spp " + test_spp(GetParam());
    Comparison c = compare(render(dir, scene_path(GetParam()), options), reference(GetParam()));
    EXPECT_GT(c.p_value, ALPHA) << c.describe();
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneImage, ::testing::ValuesIn(SCENES), [](const auto& info) {
    std::string name = info.param;
    for (char& c : name)
        if (c == '-') c = '_';
    return name;
});

TEST(ImageTest, EmissionScaledBy105Fails) {
    TempDir dir;
    std::string scaled = scaled_emission_copy(dir, "cornell-box", 1.05);
    Comparison c =
        compare(render(dir, scaled, "--sampling brdf --seed 7 --spp 64"), reference("cornell-box"));
    EXPECT_LT(c.p_value, ALPHA) << c.describe();
}

TEST(ImageTest, NeeOffAgreesWithReference) {
    TempDir dir;
    Comparison c = compare(
        render(dir, scene_path("cornell-box"), "--sampling brdf --seed 11 --no-nee --spp 256"),
        reference("cornell-box"), TestVariance::own);
    EXPECT_GT(c.p_value, ALPHA) << c.describe();
}

TEST(ImageTest, SameSeedSameImage) {
    TempDir dir;
    Image a = render(dir, scene_path("glossy"), "--sampling mis --seed 3 --spp 4").image;
    Image b = render(dir, scene_path("glossy"), "--sampling mis --seed 3 --spp 4").image;
    Image c = render(dir, scene_path("glossy"), "--sampling mis --seed 4 --spp 4").image;
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_NE(a.rgb, c.rgb);
}

// Skeleton guidance changes the noise, never the expectation: --sampling mis and --sampling
// skeleton on every scene, and NEE off where the noise is tame enough for a short render,
// converge to the BRDF-sampled reference. (NEE off on the door and corridor: NeeOffImage.)
struct Strategy {
    std::string scene, options;
};

class GuidedImage : public ::testing::TestWithParam<Strategy> {};

TEST_P(GuidedImage, AgreesWithBrdfReference) {
    TempDir dir;
    const Strategy& s = GetParam();
    std::string options = s.options + " --seed 13 --spp " + test_spp(s.scene);
    Comparison c =
        compare(render(dir, scene_path(s.scene), options), reference(s.scene), TestVariance::own);
    EXPECT_GT(c.p_value, ALPHA) << s.scene << " " << s.options << ": " << c.describe();
}

std::vector<Strategy> strategies() {
    std::vector<Strategy> all;
    for (const auto& scene : SCENES) all.push_back({scene, "--sampling mis"});
    for (const auto& scene : SCENES) all.push_back({scene, "--sampling skeleton"});
    // The lobe's visibility fallback (off by default) changes where the lobe is used.
    all.push_back({"door", "--sampling mis --skeleton-visibility"});
    all.push_back({"corridor", "--sampling mis --skeleton-visibility"});
    for (const std::string scene : {"cornell-box", "glossy"}) {
        all.push_back({scene, "--sampling mis --no-nee"});
        all.push_back({scene, "--sampling skeleton --no-nee"});
    }
    all.push_back({"glossy", "--sampling brdf --no-nee"});
    return all;
}

// Without next-event estimation the door's and corridor's small lights are found by BRDF
// sampling alone: each strategy with NEE off, on more samples and in larger blocks, with the
// per-sample variance of a NEE-off reference (tests/references/<scene>-no-nee.exr), must agree
// with the NEE-on reference. So NEE on and off, and every sampler, converge to one image there.
class NeeOffImage : public ::testing::TestWithParam<Strategy> {};

TEST_P(NeeOffImage, AgreesWithNeeOnReference) {
    TempDir dir;
    const Strategy& s = GetParam();
    Render test = render(dir, scene_path(s.scene), s.options + " --no-nee --seed 17 --spp 1024");
    Render like = reference(s.scene + "-no-nee");
    test.image = with_variance_at_least(test.image, test.spp, like.image, like.spp);
    Comparison c = compare(test, reference(s.scene), TestVariance::own, NEE_OFF_BLOCK);
    EXPECT_GT(c.p_value, ALPHA) << s.scene << " " << s.options << ": " << c.describe();
}

std::vector<Strategy> nee_off_strategies() {
    std::vector<Strategy> all;
    for (const std::string scene : {"door", "corridor"})
        for (const std::string sampling : {"brdf", "mis", "skeleton"})
            all.push_back({scene, "--sampling " + sampling});
    return all;
}

// Test names such as corridor_sampling_mis_no_nee.
std::string strategy_name(const ::testing::TestParamInfo<Strategy>& info) {
    std::string name = info.param.scene + info.param.options;
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(Strategies, GuidedImage, ::testing::ValuesIn(strategies()), strategy_name);
INSTANTIATE_TEST_SUITE_P(Strategies, NeeOffImage, ::testing::ValuesIn(nee_off_strategies()),
                         strategy_name);

}  // namespace
}  // namespace vkskel::test
