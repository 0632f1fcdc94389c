#pragma once
// The skeleton graph: nodes are the vertices of the thin complex that lie in no square (at
// the vertex's world position, with D there as the maximal-ball radius), edges the 1-faces
// whose two vertices are nodes. Squares left around cavities are not part of the graph.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/complex.h"
#include "skeleton/grid.h"

namespace vkskel::skeleton {

struct SkeletonNode {
    glm::vec3 position{0.0f};  // world space
    float radius = 0.0f;       // maximal-ball radius D̃ at the vertex, world units
    uint16_t distance = 0;     // the same in voxels
    glm::ivec3 vertex{0};      // Khalimsky coordinates (all even)
};

struct SkeletonGraph {
    std::vector<SkeletonNode> nodes;
    std::vector<std::array<int32_t, 2>> edges;
    std::vector<uint32_t> adjacency_start;  // CSR: nodes + 1 offsets into adjacency
    std::vector<int32_t> adjacency;

    std::span<const int32_t> neighbours(int32_t node) const {
        return {adjacency.data() + adjacency_start[node],
                adjacency.data() + adjacency_start[node + 1]};
    }
};

SkeletonGraph build_graph(const CellGrid& thin, const VoxelGrid& grid,
                          const std::vector<uint16_t>& distance, WorkerPool& pool);

}  // namespace vkskel::skeleton
