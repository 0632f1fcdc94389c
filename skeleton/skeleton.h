#pragma once
// The skeleton pipeline (DESIGN.md §1): triangles → void grid → Φ(void)⁻ → dates → D, Ω →
// LOC₁ → ParDirCollapse(X, W, ∞) → thin complex → graph → node grid, with Betti numbers of
// the void and of the skeleton. Pure C++ and GLM; errors are SkeletonError.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/betti.h"
#include "skeleton/complex.h"
#include "skeleton/error.h"
#include "skeleton/graph.h"
#include "skeleton/grid.h"

namespace vkskel::skeleton {

struct Options {
    int voxels = 128;               // cells along the scene's longest axis
    bool max_over_squares = false;  // LOC₁: max over squares' lifespans instead of Birth(e)
    bool online = false;            // decide protection during a single collapse run
    int threads = 0;                // 0: one per hardware thread
    bool compute_betti = true;      // Betti numbers of the void and the skeleton in the stats
    int required_seeds = 0;         // seeds [0, required_seeds) must lie in an empty component
    uint64_t memory_limit = 0;      // bytes; 0: the memory available on this machine
};

struct StageSeconds {
    double voxelize = 0, complex = 0, dates = 0, distance = 0, loc1 = 0, collapse = 0, graph = 0,
           node_grid = 0, betti = 0;
    // Everything after voxelization but the (optional) Betti numbers, end to end.
    double skeleton = 0;
};

struct Stats {
    uint64_t void_voxels = 0;
    uint64_t kept_components = 0;
    uint64_t dropped_components = 0;
    uint64_t dropped_voxels = 0;
    std::vector<int64_t> seed_voxels;  // per seed: its void voxel, or -1
    bool betti_computed = false;
    Betti betti_void;
    Betti betti_skeleton;
    uint32_t date_iterations = 0;  // iterations of the unconstrained run (0 when online)
    uint32_t thin_iterations = 0;  // iterations of the whole constrained run, or the online run
    uint64_t loc1_edges = 0;       // edges protected by LOC₁
    uint64_t memory_estimate = 0;  // bytes, the figure checked before allocating
    StageSeconds seconds;          // wall clock
    StageSeconds cpu_seconds;      // process CPU time (all threads)
};

struct Result {
    VoxelGrid grid;                  // dims, origin (voxel (0,0,0)'s min corner), voxel size
    std::vector<uint8_t> void_mask;  // per voxel, 1 = void (kept components)
    std::vector<uint16_t> distance;  // D per voxel (0 off the void)
    CellGrid complex;                // the thin complex (present bits), no cube
    SkeletonGraph graph;             // nodes (world position, radius), edges, adjacency
    std::vector<int32_t> node_grid;  // per voxel the nearest node, -1 off the void
    Stats stats;
};

// The whole pipeline from a triangle soup (3 positions per triangle) and seed positions
// (camera, lights) whose empty components are kept.
Result build_skeleton(std::span<const glm::vec3> triangle_positions,
                      std::span<const glm::vec3> seeds, const Options& options);

// The pipeline from a given void (1 = void voxel), for synthetic volumes and benchmarks.
Result build_skeleton_from_void(const VoxelGrid& grid, std::vector<uint8_t> void_mask,
                                const Options& options);

// The node nearest (geodesically) to a world position's voxel; -1 outside the grid or void.
int32_t node_at(const Result& result, glm::vec3 world_position);

// Peak bytes the pipeline needs for a grid of these voxel dimensions (estimate).
uint64_t estimate_memory(glm::ivec3 dims);
// Throws SkeletonError::too_large, with the figures, when the estimate exceeds the limit (0:
// the memory available now) or the cell count exceeds 32-bit indices.
void check_memory(glm::ivec3 dims, uint64_t limit);

}  // namespace vkskel::skeleton
