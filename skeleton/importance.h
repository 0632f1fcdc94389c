#pragma once
// Importance points (skeleton-algorithm.md, "Importance points"): for each light, the node
// n_L nearest to it that it can see; a Dijkstra tree toward n_L over the skeleton graph where
// stepping onto a node costs 1 if n_L sees it and 10 otherwise; and for every node the
// barycentre of the visible prefix of its shortest path toward n_L. Visibility is a callback
// (the host answers it with its BVH), so this stays free of any scene format.
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/graph.h"

namespace vkskel::skeleton {

// True when the open segment between two points is unoccluded.
using Visibility = std::function<bool(glm::vec3 from, glm::vec3 to)>;

// Stepping costs of the Dijkstra tree.
constexpr float VISIBLE_STEP_COST = 1.0f;
constexpr float HIDDEN_STEP_COST = 10.0f;

// The node nearest to `light` (Euclidean) that sees it; -1 when none does.
int32_t light_node(const SkeletonGraph& graph, glm::vec3 light, const Visibility& visible);

// Shortest-path predecessors toward `root` (-1 for the root and unreachable nodes) and the
// path costs (infinity when unreachable).
struct ShortestPaths {
    std::vector<int32_t> predecessor;
    std::vector<float> cost;
};
ShortestPaths importance_tree(const SkeletonGraph& graph, int32_t root, const Visibility& visible);

// The barycentre of `node` and the nodes after it on its path toward the root, up to (not
// including) the first one it cannot see. The root's point is the root.
glm::vec3 importance_point(const SkeletonGraph& graph, const ShortestPaths& paths, int32_t node,
                           const Visibility& visible);

// Points for every (node, light): points[node * light_count + light]; valid is 0 where the light
// has no visible node or the node cannot reach it. sees_light is 1 where the node sees the light
// itself: there next-event estimation already samples the light, and the renderer does not guide.
struct ImportancePoints {
    uint32_t light_count = 0;
    std::vector<int32_t> light_nodes;  // n_L per light, -1 when none
    std::vector<glm::vec3> points;
    std::vector<uint8_t> valid;
    std::vector<uint8_t> sees_light;
};

ImportancePoints compute_importance(const SkeletonGraph& graph, const std::vector<glm::vec3>& lights,
                                    const Visibility& visible, int threads = 0);

}  // namespace vkskel::skeleton
