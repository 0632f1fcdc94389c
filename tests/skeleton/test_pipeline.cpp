// The pipeline from triangles: a scene's void, the camera's component, the graph and node
// grid; and the bad input a user can cause (empty scene, absurd resolution, camera in a wall).
#include <gtest/gtest.h>

#include "scenes.h"
#include "skeleton/skeleton.h"

namespace vkskel::skeleton {
namespace {

// A closed room with a pillar from floor to ceiling and a closed box on the floor.
std::vector<glm::vec3> room_scene() {
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {6, 3, 4});
    testing::add_box(tris, {2.5f, 0, 1.5f}, {3.5f, 3, 2.5f});
    testing::add_box(tris, {0.5f, 0, 0.5f}, {1.5f, 1, 1.5f});
    return tris;
}

TEST(Pipeline, RoomWithAPillar) {
    const std::vector<glm::vec3> tris = room_scene(), seeds = {{5.0f, 1.5f, 3.0f}};
    Options options;
    options.voxels = 40;
    options.required_seeds = 1;
    const Result r = build_skeleton(tris, seeds, options);
    // The pillar makes a tunnel loop; the closed box's inside is dropped.
    EXPECT_EQ(r.stats.betti_void.b, (std::array<int64_t, 3>{1, 1, 0}));
    EXPECT_EQ(r.stats.betti_skeleton, r.stats.betti_void);
    EXPECT_GE(r.stats.dropped_components, 1u);
    ASSERT_FALSE(r.graph.nodes.empty());
    EXPECT_GE(r.graph.edges.size(), r.graph.nodes.size());  // a loop
    EXPECT_GE(node_at(r, seeds[0]), 0);
    EXPECT_EQ(node_at(r, {3.0f, 1.5f, 2.0f}), -1);  // inside the pillar
    EXPECT_GT(r.stats.seconds.voxelize, 0.0);
    // The adjacency lists are the edges, both ways.
    size_t degree_sum = 0;
    for (size_t n = 0; n < r.graph.nodes.size(); ++n)
        degree_sum += r.graph.neighbours(static_cast<int32_t>(n)).size();
    EXPECT_EQ(degree_sum, 2 * r.graph.edges.size());
}

TEST(Pipeline, CameraInsideAWallIsRefused) {
    // A thick wall (parallel planes closer than a voxel), the camera deep inside it.
    std::vector<glm::vec3> tris = room_scene();
    for (int p = 0; p <= 10; ++p) {
        const float x = 4.0f + 0.1f * static_cast<float>(p);
        testing::add_quad(tris, {x, 0, 0}, {x, 3, 0}, {x, 3, 4}, {x, 0, 4});
    }
    const std::vector<glm::vec3> seeds = {{4.5f, 1.5f, 2.0f}};
    Options options;
    options.voxels = 40;
    options.required_seeds = 1;
    try {
        build_skeleton(tris, seeds, options);
        FAIL();
    } catch (const SkeletonError& e) {
        EXPECT_EQ(e.kind(), SkeletonError::Kind::seed_outside);
        EXPECT_EQ(e.seed(), 0);
    }
}

TEST(Pipeline, EmptySceneAndAbsurdResolutionsAreRefused) {
    EXPECT_THROW(build_skeleton({}, {}, Options{}), SkeletonError);
    // Too many cells for 32-bit indices, and more memory than a given limit: the figure.
    try {
        check_memory({2000, 2000, 2000}, 0);
        FAIL();
    } catch (const SkeletonError& e) {
        EXPECT_EQ(e.kind(), SkeletonError::Kind::too_large);
    }
    try {
        check_memory({600, 600, 600}, uint64_t{1} << 30);
        FAIL();
    } catch (const SkeletonError& e) {
        EXPECT_EQ(e.kind(), SkeletonError::Kind::too_large);
        EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(check_memory({64, 64, 64}, uint64_t{1} << 30));
    EXPECT_GT(estimate_memory({258, 258, 258}), estimate_memory({130, 130, 130}) * 7);
}

}  // namespace
}  // namespace vkskel::skeleton
