// The expected shapes: a straight tube thins to one curve along its axis, a flat slab to a
// curve (no square), and on every synthetic volume each void voxel maps to a node (the nearest,
// ties to the smallest index, whatever the threads) and every node lies in the void.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "skeleton/node_grid.h"
#include "skeleton/skeleton.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

uint64_t squares_of(const Result& r) {
    WorkerPool pool(1);
    return r.complex.count_by_dimension(pool)[2];
}

// Whether the graph is one path: connected, no cycle, no node of degree > 2.
bool is_one_path(const SkeletonGraph& g) {
    if (g.nodes.empty() || g.edges.size() + 1 != g.nodes.size()) return false;
    std::vector<int32_t> seen(g.nodes.size(), 0), stack = {0};
    seen[0] = 1;
    size_t reached = 1;
    while (!stack.empty()) {
        const int32_t n = stack.back();
        stack.pop_back();
        if (g.neighbours(n).size() > 2) return false;
        for (int32_t m : g.neighbours(n)) {
            if (!seen[m]) seen[m] = 1, ++reached, stack.push_back(m);
        }
    }
    return reached == g.nodes.size();
}

TEST(Shapes, TubeThinsToOneCurveAlongItsAxis) {
    const Volume v = testing::tube(64, 4.5f);
    const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
    ASSERT_FALSE(r.graph.nodes.empty());
    EXPECT_EQ(squares_of(r), 0u);
    EXPECT_TRUE(is_one_path(r.graph))
        << r.graph.nodes.size() << " nodes, " << r.graph.edges.size() << " edges";
    // Every node within one voxel of the axis (vertices sit on voxel corners), and the
    // curve runs along most of the tube.
    const float centre = 0.5f * static_cast<float>(v.grid.dims.y);
    int lo = 1 << 30, hi = -1;
    for (const SkeletonNode& n : r.graph.nodes) {
        const glm::vec2 off(n.vertex.y / 2 - centre, n.vertex.z / 2 - centre);
        EXPECT_LE(glm::length(off), 1.0f) << n.vertex.x << " " << n.vertex.y << " " << n.vertex.z;
        lo = std::min(lo, n.vertex.x / 2), hi = std::max(hi, n.vertex.x / 2);
    }
    EXPECT_GE(hi - lo, v.grid.dims.x / 2);
}

TEST(Shapes, SlabGivesACurveNotASurface) {
    for (int thickness : {3, 5}) {
        const Volume v = testing::slab(30, thickness);
        const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
        EXPECT_EQ(squares_of(r), 0u) << "thickness " << thickness;
        EXPECT_FALSE(r.graph.nodes.empty());
        EXPECT_EQ(r.graph.edges.size() + 1, r.graph.nodes.size()) << "a tree";
    }
}

TEST(Shapes, EveryVoidVoxelMapsToANodeAndEveryNodeIsInTheVoid) {
    const std::vector<Volume> volumes = {
        testing::room_with_boxes(28), testing::two_rooms(28),     testing::room_with_torus(28),
        testing::four_pillars(28),    testing::corridor_maze(28), testing::random_blobs(22, 2, 16)};
    for (const Volume& v : volumes) {
        const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
        ASSERT_FALSE(r.graph.nodes.empty()) << v.name;
        for (size_t i = 0; i < v.void_mask.size(); ++i) {
            if (v.void_mask[i]) {
                ASSERT_GE(r.node_grid[i], 0) << v.name;
                ASSERT_LT(r.node_grid[i], static_cast<int32_t>(r.graph.nodes.size()));
            } else {
                ASSERT_EQ(r.node_grid[i], -1) << v.name;
            }
        }
        // A node is a corner of some void voxel, and node_at there finds a node.
        for (const SkeletonNode& n : r.graph.nodes) {
            bool in_void = false;
            for (int dz = -1; dz <= 0; ++dz)
                for (int dy = -1; dy <= 0; ++dy)
                    for (int dx = -1; dx <= 0; ++dx) {
                        const glm::ivec3 voxel = n.vertex / 2 + glm::ivec3(dx, dy, dz);
                        in_void =
                            in_void || (v.grid.contains(voxel) && v.void_mask[v.grid.index(voxel)]);
                    }
            EXPECT_TRUE(in_void) << v.name;
            EXPECT_GT(n.distance, 0) << v.name;
            // A node is a vertex of the thin complex in no square.
            EXPECT_TRUE(r.complex.present(r.complex.index(n.vertex))) << v.name;
            for (int a = 0; a < 3; ++a)
                for (int da : {-1, 1})
                    for (int db : {-1, 1}) {
                        glm::ivec3 square = n.vertex;
                        square[a] += da, square[(a + 1) % 3] += db;
                        const glm::ivec3 k = r.complex.khalimsky_dims();
                        if (glm::all(glm::greaterThanEqual(square, glm::ivec3(0))) &&
                            glm::all(glm::lessThan(square, k))) {
                            EXPECT_FALSE(r.complex.present(r.complex.index(square))) << v.name;
                        }
                    }
        }
        // The graph's edges join nodes one grid step apart.
        for (const auto& e : r.graph.edges) {
            const glm::ivec3 d = glm::abs(r.graph.nodes[e[0]].vertex - r.graph.nodes[e[1]].vertex);
            EXPECT_EQ(d.x + d.y + d.z, 2) << v.name;
        }
    }
}

// Per node, the 6-neighbour geodesic distance of every voxel from the node's seeds: the void
// voxels around its vertex that no earlier node took (-1: out of its reach).
std::vector<std::vector<int>> node_distances(const Volume& v, const SkeletonGraph& graph) {
    const VoxelGrid& g = v.grid;
    std::vector<int32_t> owner(v.void_mask.size(), -1);
    std::vector<std::vector<int>> distance(graph.nodes.size());
    for (size_t n = 0; n < graph.nodes.size(); ++n) {
        std::vector<glm::ivec3> queue;
        distance[n].assign(v.void_mask.size(), -1);
        for (int dz = -1; dz <= 0; ++dz)
            for (int dy = -1; dy <= 0; ++dy)
                for (int dx = -1; dx <= 0; ++dx) {
                    const glm::ivec3 p = graph.nodes[n].vertex / 2 + glm::ivec3(dx, dy, dz);
                    if (!g.contains(p) || !v.void_mask[g.index(p)] || owner[g.index(p)] >= 0)
                        continue;
                    owner[g.index(p)] = static_cast<int32_t>(n);
                    distance[n][g.index(p)] = 0;
                    queue.push_back(p);
                }
        for (size_t head = 0; head < queue.size(); ++head) {
            const glm::ivec3 p = queue[head];
            for (int a = 0; a < 6; ++a) {
                glm::ivec3 q = p;
                q[a / 2] += a % 2 ? 1 : -1;
                if (!g.contains(q) || !v.void_mask[g.index(q)] || distance[n][g.index(q)] >= 0)
                    continue;
                distance[n][g.index(q)] = distance[n][g.index(p)] + 1;
                queue.push_back(q);
            }
        }
    }
    return distance;
}

TEST(Shapes, NodeGridGivesTheNearestNodeOfSmallestIndex) {
    const std::vector<Volume> volumes = {testing::room_with_torus(20), testing::corridor_maze(20),
                                         testing::random_blobs(18, 3, 10),
                                         testing::random_blobs(18, 4, 10)};
    for (const Volume& v : volumes) {
        const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
        const auto distance = node_distances(v, r.graph);
        size_t checked = 0;
        for (size_t i = 0; i < v.void_mask.size(); ++i) {
            int nearest = -1, best = 0;
            for (size_t n = 0; n < distance.size(); ++n) {
                const int d = distance[n][i];
                if (d >= 0 && (nearest < 0 || d < best)) nearest = static_cast<int>(n), best = d;
            }
            if (nearest < 0) continue;  // reached only through an edge or a corner
            ASSERT_EQ(r.node_grid[i], nearest) << v.name << " voxel " << i << " at " << best;
            ++checked;
        }
        const size_t void_voxels = std::count(v.void_mask.begin(), v.void_mask.end(), 1);
        EXPECT_GT(checked, void_voxels / 2) << v.name;
    }
}

TEST(Shapes, NodeGridDoesNotDependOnTheThreads) {
    // Large enough for BFS levels that the threads share.
    const Volume v = testing::random_blobs(96, 5, 30);
    Options one, three;
    one.threads = 1, three.threads = 3;
    const Result a = build_skeleton_from_void(v.grid, v.void_mask, one);
    const Result b = build_skeleton_from_void(v.grid, v.void_mask, three);
    ASSERT_EQ(a.graph.nodes.size(), b.graph.nodes.size());
    EXPECT_EQ(a.node_grid, b.node_grid);
}

// A void voxel joined to the rest by an edge or a corner only takes the node of the nearest
// reached voxel next to it, and passes it on to voxels joined to it alone.
TEST(Shapes, NodeGridReachesVoxelsJoinedByAnEdgeFromTheNearestReachedVoxel) {
    // An x line of voxels 1..6 at y = z = 2; p joins it by an edge, q joins p by a corner.
    const glm::ivec3 p(5, 3, 3), q(4, 4, 4);
    const Volume v =
        testing::make_volume("pockets", {9, 6, 6}, {-1, -1, -1}, [&](int x, int y, int z) {
            const glm::ivec3 c(x, y, z);
            return (y == 2 && z == 2 && x <= 6) || c == p || c == q;
        });
    // Node 0 seeds voxels 1 and 2 of the line, node 1 voxel 6. Voxel 4 is 2 steps from both
    // (node 0 then), voxel 5 is 1 step from node 1; p is next to voxels 4, 5 and 6.
    SkeletonGraph graph;
    graph.nodes.resize(2);
    graph.nodes[0].vertex = {4, 6, 6};
    graph.nodes[1].vertex = {14, 6, 6};
    WorkerPool pool(1);
    const auto labels = build_node_grid(v.grid, v.void_mask, graph, pool);
    const std::vector<int32_t> line = {-1, 0, 0, 0, 0, 1, 1, -1};
    for (int x = 0; x < 8; ++x) EXPECT_EQ(labels[v.grid.index(x, 2, 2)], line[x]) << x;
    EXPECT_EQ(labels[v.grid.index(p)], 1);
    EXPECT_EQ(labels[v.grid.index(q)], 1);
}

TEST(Shapes, NodeAtReadsTheNodeGrid) {
    const Volume v = testing::two_rooms(24);
    const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
    const glm::ivec3 voxel(3, 4, 5);
    ASSERT_TRUE(v.void_mask[v.grid.index(voxel)]);
    EXPECT_EQ(node_at(r, v.grid.voxel_center(voxel)), r.node_grid[v.grid.index(voxel)]);
    EXPECT_EQ(node_at(r, v.grid.origin - glm::vec3(1.0f)), -1);
    EXPECT_EQ(node_at(r, v.grid.voxel_center({0, 0, 0})), -1);  // a wall voxel
}

}  // namespace
}  // namespace vkskel::skeleton
