#pragma once
// The NodeGrid: for every void voxel the nearest skeleton node, by a multi-source BFS over
// void voxels (6-neighbours, so it never crosses a wall) from the voxels around each node.
// Void voxels the 6-BFS cannot reach (joined to the rest only by an edge or a corner) are
// filled by a second, 26-neighbour pass; -1 off the void. Seeded in node order, the BFS gives a
// voxel at the same distance from several nodes the one of smallest index.
#include <cstdint>
#include <vector>

#include "skeleton/graph.h"
#include "skeleton/grid.h"

namespace vkskel::skeleton {

std::vector<int32_t> build_node_grid(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask,
                                     const SkeletonGraph& graph);

}  // namespace vkskel::skeleton
