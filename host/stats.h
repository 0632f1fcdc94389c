#pragma once
// The --stats JSON object of DESIGN.md §3: what a run did and how long each stage took.
// Every field that does not apply to a run is left empty and its key is omitted.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vkskel {

struct DeviceStats {
    std::string name;
    std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
};

// Wall seconds per stage.
struct StageSeconds {
    std::optional<double> load, bvh, voxelize, skeleton, importance, pipelines, render, total;
    std::optional<double> first_sample;  // from start to the end of the first sample
};

// Rays traced, by kind.
struct RayCounts {
    uint64_t extension = 0;
    uint64_t shadow = 0;
};

struct SkeletonStats {
    std::array<uint32_t, 3> grid{};  // voxels along x, y, z
    std::array<double, 3> origin{};  // world position of voxel (0, 0, 0)'s corner
    double voxel_size = 0;
    uint64_t void_voxels = 0;
    uint64_t nodes = 0;
    uint64_t edges = 0;
    std::array<uint64_t, 3> betti_void{};      // b0, b1, b2 of the void
    std::array<uint64_t, 3> betti_skeleton{};  // b0, b1, b2 of the thin complex
};

struct RunStats {
    std::string version;  // omitted when empty
    std::optional<DeviceStats> device;
    std::string scene;  // omitted when empty
    std::optional<uint32_t> width, height, spp;
    std::optional<uint64_t> seed;
    std::optional<std::string> sampling;
    StageSeconds seconds;  // "seconds" omitted when no stage is set
    std::optional<RayCounts> rays;
    std::optional<double> mrays_per_second;
    std::optional<SkeletonStats> skeleton;
    // Device seconds per wavefront kernel ("kernels"; omitted when empty).
    std::vector<std::pair<std::string, double>> kernel_seconds;
};

// The stats as one JSON object (pretty-printed, keys in DESIGN.md order, ending in a newline).
std::string to_json(const RunStats& stats);

// Writes to_json(stats) to path atomically. Throws vkskel::Error on failure.
void write_stats(const std::string& path, const RunStats& stats);

}  // namespace vkskel
