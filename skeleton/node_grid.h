#pragma once
// The NodeGrid: for every void voxel the nearest skeleton node, by a multi-source BFS over
// void voxels (6-neighbours, so it never crosses a wall) from the voxels around each node.
// Void voxels the 6-BFS cannot reach (joined to the rest only by an edge or a corner) are
// filled by a second, 26-neighbour BFS from the voxels the first reached; -1 off the void. A
// voxel at the same distance from several nodes (or reached voxels) takes the smallest node.
// The BFS goes level by level, each level split among the pool's threads; the result does not
// depend on their number.
#include <cstdint>
#include <vector>

#include "skeleton/graph.h"
#include "skeleton/grid.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

std::vector<int32_t> build_node_grid(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask,
                                     const SkeletonGraph& graph, WorkerPool& pool);

}  // namespace vkskel::skeleton
