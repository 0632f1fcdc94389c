#pragma once
// Voxelization of a scene's empty space: a grid over the triangles' bounds with one voxel of
// margin, solid voxels where a triangle touches the closed voxel box (exact separating-axis
// test), and the 26-connected empty components that hold a seed (camera, lights).
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/grid.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

// Whether the closed box (center, half size) and the closed triangle (a, b, c) intersect, by
// the separating axis theorem (3 box normals, the triangle normal, 9 edge cross products).
bool triangle_box_overlap(glm::dvec3 center, glm::dvec3 half, glm::dvec3 a, glm::dvec3 b,
                          glm::dvec3 c);

// The grid: `voxels` cells along the longest axis of the triangles' bounds, one cell of margin
// on every side, the bounds centred. Throws SkeletonError on no triangles or point-like bounds.
VoxelGrid make_grid(std::span<const glm::vec3> triangle_positions, int voxels);

// 1 for every voxel whose closed box touches a triangle, 0 elsewhere.
std::vector<uint8_t> voxelize_solid(const VoxelGrid& grid,
                                    std::span<const glm::vec3> triangle_positions,
                                    WorkerPool& pool);

struct VoidSelection {
    std::vector<uint8_t> void_mask;  // 1 = empty voxel in a kept component
    uint64_t void_voxels = 0;
    uint64_t kept_components = 0;
    uint64_t dropped_components = 0;
    uint64_t dropped_voxels = 0;
    std::vector<int64_t> seed_voxels;  // per seed: the voxel it was placed in, or -1
};

// The empty (non-solid) voxel a seed falls in: its own voxel (clamped into the grid) or, when
// that is solid, the empty voxel nearest to it within two voxels; -1 when there is none.
int64_t place_seed(const VoxelGrid& grid, const std::vector<uint8_t>& solid, glm::vec3 seed);

// Keeps the 26-connected components of empty voxels that hold a seed (all of them when there
// are no seeds); the others (insides of closed objects, ...) are dropped and counted.
VoidSelection select_void(const VoxelGrid& grid, const std::vector<uint8_t>& solid,
                          std::span<const glm::vec3> seeds);

}  // namespace vkskel::skeleton
