#include "host/skeleton_command.h"

#include <chrono>
#include <climits>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "host/atomic_file.h"
#include "host/error.h"
#include "host/guide.h"
#include "host/scene_gltf.h"
#include "host/stats.h"
#include "skeleton/export.h"
#include "skeleton/skeleton.h"
#include "skeleton/voxelize.h"

namespace vkskel {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string position_text(glm::vec3 p) {
    std::ostringstream out;
    out << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    return out.str();
}

// Binary bytes to a file, atomically.
void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
    write_file_atomically(path, [&](const std::string& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) throw Error("cannot write " + path);
    });
}

// The stats file: scene, stage seconds and the skeleton object of DESIGN.md §3.
RunStats run_stats(const std::string& scene_path, const skeleton::Result& r, double load,
                   double total) {
    RunStats stats;
    stats.scene = scene_path;
    stats.seconds.load = load;
    stats.seconds.voxelize = r.stats.seconds.voxelize;
    stats.seconds.skeleton = r.stats.seconds.skeleton;
    stats.seconds.total = total;
    stats.skeleton = skeleton_stats(r);
    return stats;
}

// Turns the library's errors into vkskel::Error, naming the camera when it is the culprit.
[[noreturn]] void rethrow(const skeleton::SkeletonError& e, const Scene& scene) {
    if (e.kind() == skeleton::SkeletonError::Kind::seed_outside && e.seed() == 0 &&
        !scene.cameras.empty()) {
        const Camera& camera = scene.cameras[0];
        throw Error(scene.path + ": the camera" +
                    (camera.name.empty() ? "" : " '" + camera.name + "'") + " at " +
                    position_text(camera.position) +
                    " lies in no empty component of the voxelized scene");
    }
    throw Error(scene.path + ": " + e.what());
}

}  // namespace

std::vector<glm::vec3> skeleton_seeds(const Scene& scene, float voxel_size) {
    // The camera first (the command requires it to be in the void), then the lights as the
    // renderer's guidance places them.
    std::vector<glm::vec3> seeds;
    seeds.push_back(scene.cameras.empty() ? scene.bounds.center() : scene.cameras[0].position);
    for (const GuideLight& light : guide_lights(scene, voxel_size)) seeds.push_back(light.position);
    return seeds;
}

int run_skeleton_command(const SkeletonCommandOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    if (options.voxels < 2 || options.voxels > 16384) {
        throw Error("--voxels must be between 2 and 16384, got " + std::to_string(options.voxels));
    }
    const Scene scene = load_scene(options.scene);
    const double load = seconds_since(start);
    skeleton::Options skeleton_options;
    skeleton_options.voxels = static_cast<int>(options.voxels);
    skeleton_options.required_seeds = scene.cameras.empty() ? 0 : 1;
    skeleton::Result result;
    try {
        const float voxel_size =
            skeleton::make_grid(scene.positions, skeleton_options.voxels).voxel_size;
        result = skeleton::build_skeleton(scene.positions, skeleton_seeds(scene, voxel_size),
                                          skeleton_options);
    } catch (const skeleton::SkeletonError& e) {
        rethrow(e, scene);
    }
    // The exports asked for.
    // The PLY carries each light's importance point per node, so one can see what guides where.
    if (!options.out_ply.empty()) {
        const Bvh bvh = build_bvh(scene.positions);
        const skeleton::ImportancePoints importance =
            guide_importance(result.graph, guide_lights(scene, result.grid.voxel_size), bvh);
        write_text_atomically(options.out_ply, skeleton::ply_text(result.graph, &importance));
    }
    if (!options.void_raw.empty()) write_bytes(options.void_raw, result.void_mask);
    if (!options.complex_raw.empty())
        write_bytes(options.complex_raw, result.complex.presence_raw());
    if (!options.stats_json.empty())
        write_stats(options.stats_json,
                    run_stats(options.scene, result, load, seconds_since(start)));
    // One line of summary.
    const skeleton::Stats& s = result.stats;
    std::printf(
        "skeleton: grid %dx%dx%d, %llu void voxels (%llu dropped in %llu components), %zu nodes, "
        "%zu edges, "
        "betti void (%lld,%lld,%lld) skeleton (%lld,%lld,%lld), %.2f s\n",
        result.grid.dims.x, result.grid.dims.y, result.grid.dims.z,
        static_cast<unsigned long long>(s.void_voxels),
        static_cast<unsigned long long>(s.dropped_voxels),
        static_cast<unsigned long long>(s.dropped_components), result.graph.nodes.size(),
        result.graph.edges.size(), static_cast<long long>(s.betti_void.b[0]),
        static_cast<long long>(s.betti_void.b[1]), static_cast<long long>(s.betti_void.b[2]),
        static_cast<long long>(s.betti_skeleton.b[0]),
        static_cast<long long>(s.betti_skeleton.b[1]),
        static_cast<long long>(s.betti_skeleton.b[2]), s.seconds.voxelize + s.seconds.skeleton);
    return 0;
}

}  // namespace vkskel
