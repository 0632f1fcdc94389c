// Every model of the glTF sample folder (../shared/gltf-samples) rendered small against its
// committed reference (tests/references/sample-<name>.exr, rendered with many more samples by
// scripts/make_references.sh), by the variance-derived block test of the scene image tests;
// the models without any light under --background 1. And --background keeps the loader's
// "no light" warning away.
#include <filesystem>

#include <gtest/gtest.h>

#include "host/output_exr.h"
#include "support/image_compare.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

// A sample model and the options it renders with (shared with scripts/make_references.sh).
struct Sample {
    std::string name;  // reference: tests/references/sample-<name>.exr
    std::string path;  // under the samples folder
    std::string options;
};

// Test names and failure messages name the model.
void PrintTo(const Sample& s, std::ostream* out) {
    *out << s.name;
}

const std::string LIGHTLESS = "--background 1";

const std::vector<Sample> SAMPLES = {
    {"Triangle", "Triangle.gltf", LIGHTLESS},
    {"TriangleWithoutIndices", "TriangleWithoutIndices.gltf", LIGHTLESS},
    {"SimpleMeshes", "SimpleMeshes.gltf", LIGHTLESS},
    {"Box", "Box.gltf", LIGHTLESS},
    {"BoxInterleaved", "BoxInterleaved.glb", LIGHTLESS},
    {"BoxTextured", "BoxTextured.glb", LIGHTLESS},
    {"TextureCoordinateTest", "TextureCoordinateTest.glb", LIGHTLESS},
    {"TextureTransformTest", "TextureTransformTest/TextureTransformTest.gltf", LIGHTLESS},
    {"CornellBox", "CornellBox.glb", ""},
    {"Cubes", "Cubes.glb", ""},
};

const int BLOCK = 8;
const double ALPHA = 1e-5;

std::string sample_path(const Sample& s) {
    return std::string(VKSKEL_SAMPLES_DIR) + "/" + s.path;
}


class SampleImage : public ::testing::TestWithParam<Sample> {};

TEST_P(SampleImage, MatchesReference) {
    const Sample& s = GetParam();
    if (!std::filesystem::exists(sample_path(s)))
        GTEST_SKIP() << "sample models not found at " << sample_path(s);
    std::string reference = std::string(VKSKEL_TEST_DATA) + "/references/sample-" + s.name + ".exr";
    ASSERT_TRUE(std::filesystem::exists(reference))
        << reference << ": run scripts/make_references.sh";
    TempDir dir;
    RunResult run =
        run_vkskel("--scene " + sample_path(s) + " --out " + dir.file("r.exr") +
                   " --width 64 --quiet --sampling brdf --seed 7 --spp 64 " + s.options);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_EQ(run.stderr_text, "");
    Render test = read_render(dir.file("r.exr"));
    Render ref = read_render(reference);
    Comparison c = compare_images(test.image, test.spp, ref.image, ref.spp, BLOCK,
                                  TestVariance::from_reference);
    EXPECT_GT(c.p_value, ALPHA) << c.describe();
    EXPECT_GT(image_mean(test.image), 1e-3) << "a black image proves nothing";
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleImage, ::testing::ValuesIn(SAMPLES),
                         [](const auto& info) { return info.param.name; });

// Without --background, a lightless model warns that the image will be black; with it, not.
TEST(Background, LightsALightlessModelWithoutWarning) {
    std::string path = std::string(VKSKEL_SAMPLES_DIR) + "/Box.gltf";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "sample models not found at " << path;
    TempDir dir;
    RunResult dark = run_vkskel("--scene " + path + " --out " + dir.file("d.exr") +
                                " --width 16 --spp 1 --quiet");
    ASSERT_EQ(dark.exit_code, 0) << dark.stderr_text;
    EXPECT_NE(dark.stderr_text.find("no light"), std::string::npos) << dark.stderr_text;
    EXPECT_EQ(image_mean(read_exr(dir.file("d.exr"))), 0.0);
    RunResult lit = run_vkskel("--scene " + path + " --out " + dir.file("l.exr") +
                               " --width 16 --spp 1 --quiet --background 0,0.5,2");
    ASSERT_EQ(lit.exit_code, 0) << lit.stderr_text;
    EXPECT_EQ(lit.stderr_text, "");
    Image image = read_exr(dir.file("l.exr"));
    // The corner pixel misses the box: the background itself.
    EXPECT_EQ(image.rgb[0], 0.0f);
    EXPECT_EQ(image.rgb[1], 0.5f);
    EXPECT_EQ(image.rgb[2], 2.0f);
}

}  // namespace
}  // namespace vkskel::test
