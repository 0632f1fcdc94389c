// The renderer end to end: the sample models load and render cleanly (validation layers on),
// the files record what the run did, --time stops a render, SIGINT writes the image so far.
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "host/guide.h"
#include "host/output_exr.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

std::string scene_file(const char* name) {
    return std::string(VKSKEL_SCENES_DIR) + "/" + name + ".gltf";
}

std::string cornell() {
    return scene_file("cornell-box");
}

class SampleModel : public ::testing::TestWithParam<std::string> {};

TEST_P(SampleModel, RendersCleanly) {
    std::string path = std::string(VKSKEL_SAMPLES_DIR) + "/" + GetParam();
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "sample models not found at " << path;
    TempDir dir;
    RunResult run = run_vkskel("--scene " + path + " --out " + dir.file("out.exr") +
                               " --width 32 --spp 2 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ImageMetadata meta;
    Image image = read_exr(dir.file("out.exr"), &meta);
    EXPECT_EQ(meta.spp, 2u);
    EXPECT_EQ(image.width, 32u);
    // Only the "no emitter and no light" warning may appear, for the models without lights.
    EXPECT_LE(line_count(run.stderr_text), 1) << run.stderr_text;
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleModel,
                         ::testing::Values("Triangle.gltf", "TriangleWithoutIndices.gltf",
                                           "SimpleMeshes.gltf", "Box.gltf", "BoxInterleaved.glb",
                                           "CornellBox.glb"));

// A run of vkskel on `scene` writing dir's out.exr and its --stats object (parsed when the run
// succeeded).
struct StatsRun {
    RunResult run;
    nlohmann::json stats;
};

StatsRun run_with_stats(const TempDir& dir, const std::string& scene, const std::string& options) {
    StatsRun r;
    r.run = run_vkskel("--scene " + scene + " --out " + dir.file("out.exr") + " --stats " +
                       dir.file("stats.json") + " " + options);
    if (r.run.exit_code == 0)
        r.stats = nlohmann::json::parse(std::ifstream(dir.file("stats.json")));
    return r;
}

TEST(Render, ExrAndStatsRecordTheRun) {
    TempDir dir;
    auto [run, stats] =
        run_with_stats(dir, cornell(), "--width 16 --spp 3 --seed 5 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ImageMetadata meta;
    Image image = read_exr(dir.file("out.exr"), &meta);
    EXPECT_EQ(meta.spp, 3u);
    EXPECT_EQ(meta.seed, 5u);
    EXPECT_EQ(meta.sampling, "brdf");
    EXPECT_FALSE(image.albedo.empty() || image.normal.empty() || image.depth.empty());
    EXPECT_EQ(stats["spp"], 3);
    EXPECT_GT(stats["rays"]["extension"].get<double>(), 16 * 16 * 3 - 1);
    EXPECT_GT(stats["rays"]["shadow"].get<double>(), 0);
    for (const char* key : {"load", "bvh", "pipelines", "render", "total"})
        EXPECT_TRUE(stats["seconds"].contains(key)) << key;
    EXPECT_TRUE(stats["device"].contains("name"));
}

// --stats times every kernel on the device: each of the wavefront's kernels ran, and together
// they take most of the render's wall time and no more than all of it.
TEST(Render, StatsTimeEveryKernel) {
    TempDir dir;
    auto [run, stats] =
        run_with_stats(dir, cornell(), "--width 64 --spp 4 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ASSERT_TRUE(stats.contains("kernels"));
    double sum = 0;
    for (const char* kernel : {"wf_camera", "wf_queue_args", "wf_intersect", "wf_first_hits",
                               "wf_hits", "wf_emitters", "wf_shade", "wf_shadow", "wf_film"}) {
        ASSERT_TRUE(stats["kernels"].contains(kernel)) << kernel;
        EXPECT_GT(stats["kernels"][kernel].get<double>(), 0.0) << kernel;
        sum += stats["kernels"][kernel].get<double>();
    }
    const double render = stats["seconds"]["render"].get<double>();
    EXPECT_LE(sum, render * 1.01);
    EXPECT_GE(sum, render * 0.3);
}

// The skeleton layer shows, per pixel, the node its first hit maps to: several nodes over the
// door scene with guidance, no layer without it.
TEST(Render, SkeletonLayerShowsTheNodes) {
    TempDir dir;
    std::string door = scene_file("door");
    RunResult run = run_vkskel("--scene " + door + " --out " + dir.file("g.exr") +
                               " --width 32 --spp 1 --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    Image guided = read_exr(dir.file("g.exr"));
    ASSERT_EQ(guided.skeleton.size(), guided.rgb.size());
    std::set<std::vector<float>> colours;
    for (size_t i = 0; i < guided.skeleton.size(); i += 3)
        colours.insert({guided.skeleton[i], guided.skeleton[i + 1], guided.skeleton[i + 2]});
    EXPECT_GT(colours.size(), 3u);
    run = run_vkskel("--scene " + door + " --out " + dir.file("b.exr") +
                     " --width 32 --spp 1 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(read_exr(dir.file("b.exr")).skeleton.empty());
}

// Every surface the camera sees maps to a node: the lookup steps out of the solid band of voxels
// the surface touches. (Half a voxel off the surface, 96% of the door's pixels found none.) On
// the scenes that guidance works on: the Cornell box renders with the coarse probe's skeleton,
// which guides nothing (see below).
TEST(Render, EverySurfaceMapsToANode) {
    TempDir dir;
    for (const char* scene : {"door", "corridor"}) {
        RunResult run = run_vkskel("--scene " + scene_file(scene) + " --out " + dir.file("n.exr") +
                                   " --width 64 --spp 1 --quiet");
        ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
        Image image = read_exr(dir.file("n.exr"));
        // Pixels whose first ray hit something (depth 0: the ray escaped).
        size_t none = 0, hits = 0;
        for (size_t p = 0; p < image.depth.size(); ++p) {
            if (image.depth[p] <= 0.0f) continue;
            ++hits, none += image.skeleton[3 * p] == 0.0f && image.skeleton[3 * p + 1] == 0.0f;
        }
        EXPECT_GT(hits, image.depth.size() / 2) << scene;
        EXPECT_LT(double(none), 0.05 * double(hits)) << scene;
    }
}

// The coarse probe decides whether the full skeleton is built: in the Cornell box every node sees
// the light, and the run says so and keeps the probe's 32-voxel grid; in the door scene the
// probe's door gap closes, so it decides nothing and the full 128-voxel skeleton is built.
TEST(Render, ProbeSkipsTheSkeletonOnlyWhereNothingIsGuided) {
    TempDir dir;
    auto longest_axis = [&](const char* scene, std::string& stderr_text) {
        auto [run, stats] = run_with_stats(dir, scene_file(scene), "--width 16 --spp 1");
        EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
        stderr_text = run.stderr_text;
        auto grid = stats["skeleton"]["grid"];
        return std::max({grid[0].get<int>(), grid[1].get<int>(), grid[2].get<int>()});
    };
    std::string cornell_text, door_text;
    EXPECT_EQ(longest_axis("cornell-box", cornell_text), kGuideProbeVoxels + 2);
    EXPECT_NE(cornell_text.find("the full skeleton is skipped"), std::string::npos) << cornell_text;
    EXPECT_EQ(longest_axis("door", door_text), 128 + 2);
    EXPECT_EQ(door_text.find("skipped"), std::string::npos) << door_text;
}

// Where nothing is guided (the Cornell box) mis renders exactly what brdf renders, the lobes
// being off; where something is (the door scene), the same seed gives another image.
TEST(Render, MisIsBrdfExactlyWhereNothingIsGuided) {
    TempDir dir;
    auto image = [&](const char* scene, const char* sampling) {
        RunResult run = run_vkskel("--scene " + scene_file(scene) + " --out " + dir.file("m.exr") +
                                   " --width 32 --spp 2 --seed 3 --quiet --sampling " + sampling);
        EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
        return read_exr(dir.file("m.exr")).rgb;
    };
    EXPECT_EQ(image("cornell-box", "mis"), image("cornell-box", "brdf"));
    EXPECT_NE(image("door", "mis"), image("door", "brdf"));
}

// `vkskel skeleton` writes the graph with each node's importance points, the void grid and the
// stats object of DESIGN.md §3.
TEST(SkeletonCommand, WritesPlyVoidAndStats) {
    TempDir dir;
    std::string door = scene_file("door");
    RunResult run =
        run_vkskel("skeleton --scene " + door + " --voxels 48 --out " + dir.file("s.ply") +
                       " --void " + dir.file("v.raw") + " --stats " + dir.file("s.json"),
                   false);
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    std::ifstream ply(dir.file("s.ply"));
    std::string text((std::istreambuf_iterator<char>(ply)), {});
    EXPECT_NE(text.find("property float ix"), std::string::npos);
    EXPECT_NE(text.find("element edge"), std::string::npos);
    auto stats = nlohmann::json::parse(std::ifstream(dir.file("s.json")));
    auto grid = stats["skeleton"]["grid"];
    uint64_t voxels = grid[0].get<uint64_t>() * grid[1].get<uint64_t>() * grid[2].get<uint64_t>();
    EXPECT_EQ(std::filesystem::file_size(dir.file("v.raw")), voxels);
    EXPECT_GT(stats["skeleton"]["nodes"].get<int>(), 1);
    EXPECT_EQ(stats["skeleton"]["betti_void"], stats["skeleton"]["betti_skeleton"]);
}

TEST(Render, TimeLimitStopsEarly) {
    TempDir dir;
    RunResult run = run_vkskel("--scene " + cornell() + " --out " + dir.file("t.exr") +
                               " --width 64 --time 1 --quiet --sampling brdf");
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ImageMetadata meta;
    read_exr(dir.file("t.exr"), &meta);
    EXPECT_GE(meta.spp, 1u);
    EXPECT_LT(meta.spp, 100000u);
}

TEST(Render, InterruptWritesImageSoFar) {
    TempDir dir;
    std::string out = dir.file("i.exr");
    pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        execl(VKSKEL_BINARY, VKSKEL_BINARY, "--scene", cornell().c_str(), "--out", out.c_str(),
              "--width", "64", "--spp", "100000", "--quiet", "--sampling", "brdf", (char*)nullptr);
        _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::seconds(3));
    kill(child, SIGINT);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    ImageMetadata meta;
    read_exr(out, &meta);
    EXPECT_GE(meta.spp, 1u);
    EXPECT_LT(meta.spp, 100000u);
}

}  // namespace
}  // namespace vkskel::test
