#include "skeleton/skeleton.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>

#include "skeleton/curvilinear.h"
#include "skeleton/dates.h"
#include "skeleton/distance.h"
#include "skeleton/node_grid.h"
#include "skeleton/parallel.h"
#include "skeleton/voxelize.h"

namespace vkskel::skeleton {

namespace {

// Wall-clock and process CPU seconds of one stage, added to the matching StageSeconds fields.
class StageTimer {
public:
    StageTimer(Stats& stats, double StageSeconds::*field)
        : m_stats(stats),
          m_field(field),
          m_start(std::chrono::steady_clock::now()),
          m_cpu_start(std::clock()) {}
    ~StageTimer() {
        m_stats.seconds.*m_field +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
        m_stats.cpu_seconds.*m_field +=
            static_cast<double>(std::clock() - m_cpu_start) / CLOCKS_PER_SEC;
    }
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;

private:
    Stats& m_stats;
    double StageSeconds::*m_field;
    std::chrono::steady_clock::time_point m_start;
    std::clock_t m_cpu_start;
};

// MemAvailable from /proc/meminfo, or 0 when it cannot be read.
uint64_t available_memory() {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    uint64_t kib = 0;
    std::string unit;
    while (meminfo >> key >> kib >> unit) {
        if (key == "MemAvailable:") return kib * 1024;
    }
    return 0;
}

std::string gib(uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f GiB",
                  static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0));
    return text;
}

std::string dims_text(glm::ivec3 d) {
    return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

// D, and Ω with it when asked (LOC₁ of the two runs probes Ω where it needs it), timed.
DistanceMaps distance_stage(Result& r, WorkerPool& pool, bool with_opening) {
    StageTimer timer(r.stats, &StageSeconds::distance);
    return compute_distance_maps(r.grid.dims, r.void_mask, pool, with_opening);
}

// The dates run, then LOC₁ and Alg. 2.
void thin_two_runs(Result& r, DistanceMaps& maps, Loc1Rule rule, WorkerPool& pool) {
    DeathMap dates;
    {
        StageTimer timer(r.stats, &StageSeconds::dates);
        dates = compute_dates(r.complex, pool);
        r.stats.date_iterations = dates.iterations;
    }
    maps = distance_stage(r, pool, false);
    std::vector<uint32_t> edges;
    {
        StageTimer timer(r.stats, &StageSeconds::loc1);
        edges = loc1_edges(r.complex, dates, maps, rule, pool);
        r.stats.loc1_edges = edges.size();
    }
    StageTimer timer(r.stats, &StageSeconds::collapse);
    r.stats.thin_iterations = thin_to_curves(r.complex, dates, edges, pool).iterations;
}

// The stages after the void is known, in place on result.
void skeletonize(Result& r, const Options& options, WorkerPool& pool) {
    const Loc1Rule rule = options.max_over_squares ? Loc1Rule::max_over_squares : Loc1Rule::birth;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    // Φ(void)⁻ and its Betti numbers.
    {
        StageTimer timer(r.stats, &StageSeconds::complex);
        r.complex = CellGrid::from_void(r.grid.dims, r.void_mask, pool);
    }
    if (options.compute_betti) {
        StageTimer timer(r.stats, &StageSeconds::betti);
        r.stats.betti_void = betti_numbers(r.complex, pool);
    }
    // The thin complex: online (one run), or dates then the constrained run.
    DistanceMaps maps;
    if (options.online) {
        maps = distance_stage(r, pool, true);
        StageTimer timer(r.stats, &StageSeconds::collapse);
        r.stats.thin_iterations =
            thin_online(r.complex, maps, rule, pool, &r.stats.loc1_edges).iterations;
    } else {
        thin_two_runs(r, maps, rule, pool);
    }
    {
        StageTimer timer(r.stats, &StageSeconds::graph);
        r.graph = build_graph(r.complex, r.grid, maps.d, pool);
    }
    {
        StageTimer timer(r.stats, &StageSeconds::node_grid);
        r.node_grid = build_node_grid(r.grid, r.void_mask, r.graph, pool);
    }
    r.stats.seconds.skeleton =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
        r.stats.seconds.betti;
    r.stats.cpu_seconds.skeleton =
        static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC - r.stats.cpu_seconds.betti;
    if (options.compute_betti) {
        StageTimer timer(r.stats, &StageSeconds::betti);
        r.stats.betti_skeleton = betti_numbers(r.complex, pool);
        r.stats.betti_computed = true;
    }
    r.distance = std::move(maps.d);
}

}  // namespace

uint64_t estimate_memory(glm::ivec3 dims) {
    // Per voxel: solid + void masks, D, Ω and reach (when they are needed whole), node labels
    // (padded) and the result's node grid, BFS queue. Per cell: state byte, death date,
    // flood-fill marks, work lists.
    const glm::u64vec3 d(dims);
    const uint64_t voxels = d.x * d.y * d.z;
    const uint64_t cells = CellGrid::cell_count(dims);
    return voxels * 24 + cells * 9 / 2;
}

void check_memory(glm::ivec3 dims, uint64_t limit) {
    const uint64_t cells = CellGrid::cell_count(dims);
    if (cells >= (uint64_t{1} << 32)) {
        throw SkeletonError(SkeletonError::Kind::too_large,
                            "a " + dims_text(dims) + " voxel grid has " + std::to_string(cells) +
                                " Khalimsky cells, more than the 4294967295 this build can index; "
                                "use fewer voxels");
    }
    const uint64_t need = estimate_memory(dims);
    const uint64_t have = limit ? limit : available_memory();
    if (have && need > have) {
        throw SkeletonError(SkeletonError::Kind::too_large,
                            "a " + dims_text(dims) + " voxel grid needs about " + gib(need) +
                                " for the skeleton, more than the " + gib(have) +
                                " available; use fewer voxels");
    }
}

Result build_skeleton(std::span<const glm::vec3> triangle_positions,
                      std::span<const glm::vec3> seeds, const Options& options) {
    Result r;
    r.grid = make_grid(triangle_positions, options.voxels);
    check_memory(r.grid.dims, options.memory_limit);
    r.stats.memory_estimate = estimate_memory(r.grid.dims);
    WorkerPool pool(options.threads);
    // Solid voxels, then the empty components that hold a seed.
    {
        StageTimer timer(r.stats, &StageSeconds::voxelize);
        const std::vector<uint8_t> solid = voxelize_solid(r.grid, triangle_positions, pool);
        VoidSelection selection = select_void(r.grid, solid, seeds);
        r.void_mask = std::move(selection.void_mask);
        r.stats.void_voxels = selection.void_voxels;
        r.stats.kept_components = selection.kept_components;
        r.stats.dropped_components = selection.dropped_components;
        r.stats.dropped_voxels = selection.dropped_voxels;
        r.stats.seed_voxels = std::move(selection.seed_voxels);
    }
    // Seeds that must be in the void (the camera), then a void that is not empty.
    for (int s = 0; s < options.required_seeds && s < static_cast<int>(seeds.size()); ++s) {
        if (r.stats.seed_voxels[s] >= 0) continue;
        std::ostringstream where;
        where << "(" << seeds[s].x << ", " << seeds[s].y << ", " << seeds[s].z << ")";
        throw SkeletonError(SkeletonError::Kind::seed_outside,
                            "seed " + std::to_string(s) + " at " + where.str() +
                                " lies in no empty component of the voxelized scene",
                            s);
    }
    if (r.stats.void_voxels == 0) {
        throw SkeletonError(SkeletonError::Kind::seed_outside,
                            "no seed lies in an empty voxel: the skeleton has no void to thin");
    }
    skeletonize(r, options, pool);
    return r;
}

Result build_skeleton_from_void(const VoxelGrid& grid, std::vector<uint8_t> void_mask,
                                const Options& options) {
    if (void_mask.size() != grid.voxel_count()) {
        throw SkeletonError(SkeletonError::Kind::bad_input,
                            "the void mask does not match the grid");
    }
    check_memory(grid.dims, options.memory_limit);
    Result r;
    r.grid = grid;
    r.stats.memory_estimate = estimate_memory(grid.dims);
    r.void_mask = std::move(void_mask);
    for (uint8_t& v : r.void_mask) v = v ? 1 : 0, r.stats.void_voxels += v;
    WorkerPool pool(options.threads);
    skeletonize(r, options, pool);
    return r;
}

int32_t node_at(const Result& result, glm::vec3 world_position) {
    const glm::ivec3 v = result.grid.voxel_of(world_position);
    if (!result.grid.contains(v) || result.node_grid.empty()) return -1;
    return result.node_grid[result.grid.index(v)];
}

}  // namespace vkskel::skeleton
