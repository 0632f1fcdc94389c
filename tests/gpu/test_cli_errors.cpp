// Bad input at the command line, as a user meets it: one line on stderr, a non-zero exit, and
// no output file. And the accepted-with-a-warning cases.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "host/cli.h"
#include "host/device.h"
#include "shared/wavefront.h"
#include "support/gltf_writer.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

std::string cornell() { return std::string(VKSKEL_SCENES_DIR) + "/cornell-box.gltf"; }

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// Runs vkskel with `args` writing to out.exr in `dir`, expects the refusal.
void expect_refused(const TempDir& dir, const std::string& args, const std::string& mention) {
    std::string out = dir.file("out.exr");
    RunResult run = run_vkskel(args + " --out " + out + " --spp 1 --width 8 --quiet");
    EXPECT_NE(run.exit_code, 0) << args;
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(mention), std::string::npos) << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out)) << "partial output left by: " << args;
}

TEST(CliErrors, MissingScene) {
    TempDir dir;
    expect_refused(dir, "--scene " + dir.file("nope.gltf"), "nope.gltf");
}

TEST(CliErrors, EmptyFile) {
    TempDir dir;
    write_text(dir.file("empty.gltf"), "");
    expect_refused(dir, "--scene " + dir.file("empty.gltf"), "empty.gltf");
}

TEST(CliErrors, MalformedJson) {
    TempDir dir;
    write_text(dir.file("bad.gltf"), "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
    expect_refused(dir, "--scene " + dir.file("bad.gltf"), "bad.gltf");
}

TEST(CliErrors, TruncatedGlb) {
    TempDir dir;
    write_text(dir.file("bad.glb"), std::string("glTF\x02\0\0\0\xff\xff\0\0", 12));
    expect_refused(dir, "--scene " + dir.file("bad.glb"), "bad.glb");
}

TEST(CliErrors, AbsurdSizes) {
    TempDir dir;
    expect_refused(dir, "--scene " + cornell() + " --height 100000", "height");
    expect_refused(dir, "--scene " + cornell() + " --spp 0", "spp");
}

// A film larger than the device allocates at once (lavapipe: 2 GiB, 2^25 pixels) is refused in
// one line before any rendering. Skipped where the largest image the command line takes fits.
TEST(CliErrors, FilmLargerThanOneAllocation) {
    Device device(DeviceOptions{});
    uint64_t pixels = device.max_allocation() / sizeof(shared::FilmPixel) + 1;
    auto side = uint64_t(std::ceil(std::sqrt(double(pixels))));
    if (side * side > kMaxImagePixels)
        GTEST_SKIP() << device.info().name << " allocates a film of every size the CLI takes";
    TempDir dir;
    std::string out = dir.file("out.exr"), size = std::to_string(side);
    RunResult run = run_vkskel("--scene " + cornell() + " --width " + size + " --height " + size +
                               " --spp 1 --sampling brdf --quiet --out " + out);
    EXPECT_NE(run.exit_code, 0);
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(size + "x" + size + " film"), std::string::npos)
        << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliErrors, UnknownOptionAndBadDevice) {
    TempDir dir;
    expect_refused(dir, "--scene " + cornell() + " --frobnicate", "frobnicate");
    expect_refused(dir, "--scene " + cornell() + " --device 99", "device");
}

TEST(CliErrors, UnsupportedOutputExtension) {
    TempDir dir;
    RunResult run = run_vkskel("--scene " + cornell() + " --out " + dir.file("x.bmp") + " --spp 1 --width 8");
    EXPECT_NE(run.exit_code, 0);
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_FALSE(std::filesystem::exists(dir.file("x.bmp")));
}

// A copy of the sample TextureTransformTest (a .gltf with external PNGs) in `dir`, its JSON text
// passed through `edit` first.
std::string texture_sample_copy(const TempDir& dir, std::string (*edit)(std::string)) {
    namespace fs = std::filesystem;
    fs::path from = fs::path(VKSKEL_SAMPLES_DIR) / "TextureTransformTest";
    for (const auto& entry : fs::directory_iterator(from))
        fs::copy_file(entry.path(), fs::path(dir.file(entry.path().filename().string())));
    std::string path = dir.file("TextureTransformTest.gltf");
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_text(path, edit(text));
    return path;
}

std::string replace_first(std::string text, const std::string& from, const std::string& to) {
    size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(CliErrors, TextureIndexOutOfRange) {
    TempDir dir;
    std::string scene = texture_sample_copy(dir, [](std::string t) {
        return replace_first(t, "\"baseColorTexture\": {\n          \"index\": 0",
                             "\"baseColorTexture\": {\n          \"index\": 99");
    });
    expect_refused(dir, "--scene " + scene + " --background 1", "texture");
}

TEST(CliErrors, ImageThatFailsToDecode) {
    TempDir dir;
    std::string scene = texture_sample_copy(dir, [](std::string t) { return t; });
    write_text(dir.file("UV.png"), "\x89PNG\r\n\x1a\n but not an image");
    expect_refused(dir, "--scene " + scene + " --background 1", "UV.png");
}

TEST(CliErrors, BadByteStride) {
    TempDir dir;
    std::string scene = texture_sample_copy(dir, [](std::string t) {
        return replace_first(t, "\"byteLength\": 48,\n      \"name\": \"Positions\"",
                             "\"byteLength\": 48, \"byteStride\": 3,\n      \"name\": \"Positions\"");
    });
    expect_refused(dir, "--scene " + scene + " --background 1", "byteStride");
}

TEST(CliWarnings, NoLightRendersBlackWithOneWarning) {
    TempDir dir;
    TestScene scene;
    int grey = scene.material({});
    scene.quad(grey, {-1, -1, -2}, {1, -1, -2}, {1, 1, -2}, {-1, 1, -2});
    scene.write(dir.file("dark.gltf"));
    RunResult run = run_vkskel("--scene " + dir.file("dark.gltf") + " --out " + dir.file("dark.exr") +
                               " --spp 1 --width 8 --quiet --sampling brdf");
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_TRUE(std::filesystem::exists(dir.file("dark.exr")));
}

TEST(Cli, ListDevicesNamesOne) {
    RunResult run = run_vkskel("--list-devices", false);
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_NE(run.stdout_text.find("0: "), std::string::npos) << run.stdout_text;
}

}  // namespace
}  // namespace vkskel::test
