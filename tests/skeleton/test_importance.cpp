// Importance points on small hand-made graphs, against values worked out by hand: the light's
// node, the Dijkstra tree with the 1/10 visibility weights, the visible prefix, the barycentre.
#include <gtest/gtest.h>

#include "skeleton/importance.h"

namespace vkskel::skeleton {
namespace {

// A graph with nodes at the given positions and the given undirected edges.
SkeletonGraph make_graph(const std::vector<glm::vec3>& positions,
                         const std::vector<std::array<int32_t, 2>>& edges) {
    SkeletonGraph g;
    for (auto p : positions) g.nodes.push_back({p, 1.0f, 1, glm::ivec3(0)});
    g.edges = edges;
    std::vector<std::vector<int32_t>> adjacent(positions.size());
    for (auto [a, b] : edges) adjacent[a].push_back(b), adjacent[b].push_back(a);
    g.adjacency_start.push_back(0);
    for (auto& list : adjacent) {
        g.adjacency.insert(g.adjacency.end(), list.begin(), list.end());
        g.adjacency_start.push_back(uint32_t(g.adjacency.size()));
    }
    return g;
}

// A wall in the plane x = 1.5 blocks every segment that crosses it.
bool wall_at_one_and_a_half(glm::vec3 a, glm::vec3 b) { return (a.x - 1.5f) * (b.x - 1.5f) > 0; }

// Nodes 0..4 on the x axis, a chain; the light beyond node 4.
SkeletonGraph chain() {
    return make_graph({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}},
                      {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 4}}});
}

TEST(Importance, LightNodeIsTheNearestVisible) {
    SkeletonGraph g = chain();
    EXPECT_EQ(light_node(g, {4.6f, 0, 0}, wall_at_one_and_a_half), 4);
    // From x = 1.4 the nearest nodes are 1 (visible) and 2 (behind the wall).
    EXPECT_EQ(light_node(g, {1.6f, 0, 0}, wall_at_one_and_a_half), 2);
    EXPECT_EQ(light_node(g, {1.4f, 0, 0}, wall_at_one_and_a_half), 1);
    // The nearest node hidden from the light: the next nearest one that it sees.
    auto node_4_hidden = [](glm::vec3 a, glm::vec3 b) { return a.x != 4.0f && b.x != 4.0f; };
    EXPECT_EQ(light_node(g, {4.6f, 0, 0}, node_4_hidden), 3);
    auto nothing_visible = [](glm::vec3, glm::vec3) { return false; };
    EXPECT_EQ(light_node(g, {4.6f, 0, 0}, nothing_visible), -1);
}

TEST(Importance, TreeCostsUseTheVisibilityWeights) {
    SkeletonGraph g = chain();
    ShortestPaths paths = importance_tree(g, 4, wall_at_one_and_a_half);
    // Steps onto 3 and 2 are visible from node 4 (cost 1); onto 1 and 0 hidden (cost 10).
    std::vector<float> expected = {22, 12, 2, 1, 0};
    for (int n = 0; n < 5; ++n) EXPECT_FLOAT_EQ(paths.cost[n], expected[n]) << n;
    std::vector<int32_t> predecessor = {1, 2, 3, 4, -1};
    EXPECT_EQ(paths.predecessor, predecessor);
}

TEST(Importance, TreePrefersALongerVisibleRoute) {
    // Root 0 sees 1, 2, 3 (a detour) and not 4 (the short cut); both routes reach target 5.
    SkeletonGraph g = make_graph({{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {1, -1, 0}, {2, 0, 0}},
                                 {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 5}}, {{0, 4}}, {{4, 5}}});
    auto root_sees_up = [](glm::vec3 a, glm::vec3 b) { return a.y >= 0 && b.y >= 0; };
    ShortestPaths paths = importance_tree(g, 0, root_sees_up);
    EXPECT_EQ(paths.predecessor[5], 3);  // 1 + 1 + 1 + 1 via the top beats 10 + 1 via node 4
    EXPECT_FLOAT_EQ(paths.cost[5], 4.0f);
    EXPECT_FLOAT_EQ(paths.cost[4], 10.0f);
}

TEST(Importance, PointsAreBarycentresOfTheVisiblePrefix) {
    SkeletonGraph g = chain();
    ShortestPaths paths = importance_tree(g, 4, wall_at_one_and_a_half);
    auto point = [&](int n) { return importance_point(g, paths, n, wall_at_one_and_a_half).x; };
    EXPECT_FLOAT_EQ(point(4), 4.0f);                // the root itself
    EXPECT_FLOAT_EQ(point(3), 3.5f);                // 3, 4
    EXPECT_FLOAT_EQ(point(2), 3.0f);                // 2, 3, 4
    EXPECT_FLOAT_EQ(point(1), 1.0f);                // 1 alone: 2 is behind the wall
    EXPECT_FLOAT_EQ(point(0), 0.5f);                // 0, 1
}

TEST(Importance, EveryNodeAndLightGetsAPointOrIsMarkedInvalid) {
    // The chain plus an island node 5 that no edge reaches; two lights, one that sees nothing.
    SkeletonGraph g = make_graph({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {9, 9, 9}},
                                 {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 4}}});
    auto visible = [](glm::vec3 a, glm::vec3 b) {
        bool dark = a.z < -5 || b.z < -5;  // the second light sits at z = -10
        return !dark && wall_at_one_and_a_half(a, b);
    };
    ImportancePoints points = compute_importance(g, {{4.6f, 0, 0}, {0, 0, -10}}, visible, 2);
    ASSERT_EQ(points.light_count, 2u);
    EXPECT_EQ(points.light_nodes, (std::vector<int32_t>{4, -1}));
    for (int n = 0; n < 6; ++n) {
        EXPECT_EQ(points.valid[2 * n], n < 5 ? 1 : 0) << n;
        EXPECT_EQ(points.valid[2 * n + 1], 0) << n;
    }
    EXPECT_FLOAT_EQ(points.points[2 * 0].x, 0.5f);
    EXPECT_FLOAT_EQ(points.points[2 * 2].x, 3.0f);
}

TEST(Importance, MarksTheNodesThatSeeTheLightItself) {
    // The chain with its wall at x = 1.5: nodes 2, 3, 4 see the light at x = 4.6; 0 and 1 do not.
    SkeletonGraph g = make_graph({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}},
                                 {{{0, 1}}, {{1, 2}}, {{2, 3}}, {{3, 4}}});
    ImportancePoints points = compute_importance(g, {{4.6f, 0, 0}}, wall_at_one_and_a_half, 2);
    EXPECT_EQ(points.sees_light, (std::vector<uint8_t>{0, 0, 1, 1, 1}));
    EXPECT_EQ(points.valid, (std::vector<uint8_t>{1, 1, 1, 1, 1}));
}

}  // namespace
}  // namespace vkskel::skeleton
