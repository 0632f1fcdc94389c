// The --stats JSON object of DESIGN.md §3: keys present when set, omitted otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "host/stats.h"

using namespace vkskel;
using json = nlohmann::ordered_json;

namespace {

// A render with the skeleton: every key of the contract set.
RunStats full_stats() {
    RunStats s;
    s.version = "0.1.0";
    s.device = DeviceStats{"llvmpipe (LLVM 15.0.6, 256 bits)", "cpu"};
    s.scene = "scenes/cornell-box.gltf";
    s.width = 512;
    s.height = 384;
    s.spp = 64;
    s.seed = 18446744073709551615ull;
    s.sampling = "mis";
    s.seconds = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 10.0, 12.5, {}};
    s.rays = RayCounts{123456789012ull, 98765};
    s.mrays_per_second = 42.5;
    SkeletonStats k;
    k.grid = {128, 64, 32};
    k.origin = {-1.5, 0.0, 2.25};
    k.voxel_size = 0.03125;
    k.void_voxels = 200000;
    k.nodes = 57;
    k.edges = 60;
    k.betti_void = {1, 2, 0};
    k.betti_skeleton = {1, 2, 0};
    s.skeleton = k;
    return s;
}

std::vector<std::string> keys(const json& object) {
    std::vector<std::string> names;
    for (auto it = object.begin(); it != object.end(); ++it) names.push_back(it.key());
    return names;
}

}  // namespace

// Every key and value of a full run, with the contract's names and nesting.
TEST(Stats, FullObject) {
    json j = json::parse(to_json(full_stats()));
    EXPECT_EQ(j["version"], "0.1.0");
    EXPECT_EQ(j["device"]["name"], "llvmpipe (LLVM 15.0.6, 256 bits)");
    EXPECT_EQ(j["device"]["type"], "cpu");
    EXPECT_EQ(j["scene"], "scenes/cornell-box.gltf");
    EXPECT_EQ(j["width"], 512);
    EXPECT_EQ(j["height"], 384);
    EXPECT_EQ(j["spp"], 64);
    EXPECT_EQ(j["seed"].get<uint64_t>(), 18446744073709551615ull);
    EXPECT_EQ(j["sampling"], "mis");
    EXPECT_EQ(keys(j["seconds"]),
              (std::vector<std::string>{"load", "bvh", "voxelize", "skeleton", "importance",
                                        "pipelines", "render", "total"}));
    EXPECT_DOUBLE_EQ(j["seconds"]["render"].get<double>(), 10.0);
    EXPECT_DOUBLE_EQ(j["seconds"]["total"].get<double>(), 12.5);
    EXPECT_EQ(j["rays"]["extension"].get<uint64_t>(), 123456789012ull);
    EXPECT_EQ(j["rays"]["shadow"], 98765);
    EXPECT_DOUBLE_EQ(j["mrays_per_second"].get<double>(), 42.5);
    const json& k = j["skeleton"];
    EXPECT_EQ(k["grid"], json({128, 64, 32}));
    EXPECT_EQ(k["origin"], json({-1.5, 0.0, 2.25}));
    EXPECT_DOUBLE_EQ(k["voxel_size"].get<double>(), 0.03125);
    EXPECT_EQ(k["void_voxels"], 200000);
    EXPECT_EQ(k["nodes"], 57);
    EXPECT_EQ(k["edges"], 60);
    EXPECT_EQ(k["betti_void"], json({1, 2, 0}));
    EXPECT_EQ(k["betti_skeleton"], json({1, 2, 0}));
}

// Top-level keys in the order DESIGN.md lists them.
TEST(Stats, KeyOrder) {
    json j = json::parse(to_json(full_stats()));
    EXPECT_EQ(keys(j), (std::vector<std::string>{"version", "device", "scene", "width", "height",
                                                 "spp", "seed", "sampling", "seconds", "rays",
                                                 "mrays_per_second", "skeleton"}));
}

// A render without the skeleton: no "skeleton" block, only the stages that ran.
TEST(Stats, RenderWithoutSkeletonOmitsKeys) {
    RunStats s = full_stats();
    s.skeleton.reset();
    s.seconds = {};
    s.seconds.load = 0.5;
    s.seconds.render = 2.0;
    json j = json::parse(to_json(s));
    EXPECT_FALSE(j.contains("skeleton"));
    EXPECT_EQ(keys(j["seconds"]), (std::vector<std::string>{"load", "render"}));
}

// The skeleton command: no device, image, rays or sampling keys at all.
TEST(Stats, SkeletonCommandOmitsRenderKeys) {
    RunStats s;
    s.version = "0.1.0";
    s.scene = "a.gltf";
    s.seconds.voxelize = 1.0;
    s.skeleton = SkeletonStats{};
    json j = json::parse(to_json(s));
    EXPECT_EQ(keys(j), (std::vector<std::string>{"version", "scene", "seconds", "skeleton"}));
}

// Nothing set: an empty but valid object, ending in a newline.
TEST(Stats, EmptyIsValidJson) {
    std::string text = to_json(RunStats{});
    EXPECT_EQ(json::parse(text), json::object());
    EXPECT_EQ(text.back(), '\n');
}

// Odd bytes in names do not make invalid JSON or an exception.
TEST(Stats, InvalidUtf8IsReplaced) {
    RunStats s;
    s.scene = "bad\xff\xfe.gltf \"quoted\"\n";
    std::string text;
    ASSERT_NO_THROW(text = to_json(s));
    EXPECT_NO_THROW(json::parse(text));
}

// write_stats writes exactly to_json's text.
TEST(Stats, WriteStatsWritesTheObject) {
    std::string path = (std::filesystem::temp_directory_path() /
                        ("vkskel-stats-" + std::to_string(getpid()) + ".json"))
                           .string();
    write_stats(path, full_stats());
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    std::filesystem::remove(path);
    EXPECT_EQ(ss.str(), to_json(full_stats()));
}
