// Voxelization: the separating-axis triangle-box test against polygon clipping, the grid, and
// the void components that are kept (the camera's) and dropped (the outside, closed objects).
#include <gtest/gtest.h>

#include <random>

#include "scenes.h"
#include "skeleton/betti.h"
#include "skeleton/complex.h"
#include "skeleton/error.h"
#include "skeleton/voxelize.h"

namespace vkskel::skeleton {
namespace {

// Reference: clip the triangle by the six closed half-spaces of the box; overlap iff a point
// is left.
bool clipped_overlap(glm::dvec3 center, glm::dvec3 half, const std::vector<glm::dvec3>& triangle) {
    std::vector<glm::dvec3> poly = triangle;
    for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
        for (int side : {-1, 1}) {
            const double bound = center[axis] + side * half[axis];
            auto inside = [&](glm::dvec3 p) {
                return side < 0 ? p[axis] >= bound : p[axis] <= bound;
            };
            std::vector<glm::dvec3> out;
            for (size_t i = 0; i < poly.size(); ++i) {
                const glm::dvec3 a = poly[i], b = poly[(i + 1) % poly.size()];
                if (inside(a)) out.push_back(a);
                if (inside(a) != inside(b))
                    out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
            }
            poly = out;
        }
    }
    return !poly.empty();
}

// Only the box axes and the triangle's plane (what the 9 edge axes add to).
bool bounds_and_plane_overlap(glm::dvec3 center, glm::dvec3 half, glm::dvec3 a, glm::dvec3 b,
                              glm::dvec3 c) {
    const glm::dvec3 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
    for (int k = 0; k < 3; ++k) {
        if (lo[k] > center[k] + half[k] || hi[k] < center[k] - half[k]) return false;
    }
    const glm::dvec3 n = glm::cross(b - a, c - a);
    return std::abs(glm::dot(n, a - center)) <= glm::dot(half, glm::abs(n));
}

TEST(Voxelize, TriangleBoxOverlapMatchesClipping) {
    std::mt19937 random(42);
    std::uniform_real_distribution<double> coord(-1.6, 1.6);
    const glm::dvec3 center(0.1, -0.2, 0.05), half(0.5, 0.4, 0.6);
    int edge_axis_cases = 0;
    for (int n = 0; n < 20000; ++n) {
        const glm::dvec3 a(coord(random), coord(random), coord(random));
        const glm::dvec3 b = a + 0.6 * glm::dvec3(coord(random), coord(random), coord(random));
        const glm::dvec3 c = a + 0.6 * glm::dvec3(coord(random), coord(random), coord(random));
        const bool expected = clipped_overlap(center, half, {a, b, c});
        ASSERT_EQ(triangle_box_overlap(center, half, a, b, c), expected) << n;
        edge_axis_cases += !expected && bounds_and_plane_overlap(center, half, a, b, c);
    }
    EXPECT_GT(edge_axis_cases, 20) << "the random cases must need the edge axes";
}

TEST(Voxelize, ClosedBoxTouchCounts) {
    const glm::dvec3 center(0.0), half(0.5);
    // A triangle lying in the box's +x face plane, and one touching only its corner.
    EXPECT_TRUE(triangle_box_overlap(center, half, {0.5, -2, -2}, {0.5, 2, -2}, {0.5, 0, 2}));
    EXPECT_TRUE(triangle_box_overlap(center, half, {0.5, 0.5, 0.5}, {2, 0.5, 0.5}, {2, 2, 2}));
    EXPECT_FALSE(triangle_box_overlap(center, half, {0.51, -2, -2}, {0.51, 2, -2}, {0.51, 0, 2}));
}

TEST(Voxelize, GridHasTheVoxelsAlongTheLongestAxisPlusMargin) {
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {4, 2, 1});
    const VoxelGrid grid = make_grid(tris, 16);
    EXPECT_FLOAT_EQ(grid.voxel_size, 0.25f);
    EXPECT_EQ(grid.dims, glm::ivec3(18, 10, 6));
    EXPECT_NEAR(grid.origin.x, -0.25f, 1e-5f);
    EXPECT_NEAR(grid.origin.y, -0.25f, 1e-5f);
    // A flat scene still gets a grid: one cell plus margins along the flat axis.
    std::vector<glm::vec3> floor;
    testing::add_quad(floor, {0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});
    EXPECT_EQ(make_grid(floor, 8).dims, glm::ivec3(10, 3, 10));
}

TEST(Voxelize, BadInputIsRefused) {
    std::vector<glm::vec3> none, point = {glm::vec3(1), glm::vec3(1), glm::vec3(1)}, tris;
    testing::add_box(tris, {0, 0, 0}, {1, 1, 1});
    EXPECT_THROW(make_grid(none, 16), SkeletonError);
    EXPECT_THROW(make_grid(point, 16), SkeletonError);
    EXPECT_THROW(make_grid(tris, 1), SkeletonError);
}

TEST(Voxelize, KeepsTheCameraComponentAndDropsTheOthers) {
    // A closed room with a closed box floating inside: the room and the box's inside are two
    // components (the walls lie on the margin's inner faces, so the margin is solid); the
    // camera is in the room.
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {4, 4, 4});
    testing::add_box(tris, {1.5f, 1.5f, 1.5f}, {2.6f, 2.6f, 2.6f});
    const VoxelGrid grid = make_grid(tris, 16);
    WorkerPool pool(2);
    const std::vector<uint8_t> solid = voxelize_solid(grid, tris, pool);
    const glm::vec3 camera(0.7f, 0.9f, 3.1f);
    const VoidSelection s = select_void(grid, solid, std::vector<glm::vec3>{camera});
    EXPECT_EQ(s.kept_components, 1u);
    EXPECT_EQ(s.dropped_components, 1u);
    EXPECT_GT(s.dropped_voxels, 0u);
    ASSERT_GE(s.seed_voxels[0], 0);
    EXPECT_TRUE(s.void_mask[static_cast<size_t>(s.seed_voxels[0])]);
    // The kept void is the room around a floating box: one cavity.
    EXPECT_EQ(betti_numbers(CellGrid::from_void(grid.dims, s.void_mask, pool), pool).b,
              (std::array<int64_t, 3>{1, 0, 1}));
    // The walls are solid where the planes pass: x = 0 falls on a voxel boundary (closed boxes
    // on both sides touch it).
    const glm::ivec3 on_wall = grid.voxel_of({0.0f, 2.0f, 2.0f});
    EXPECT_TRUE(solid[grid.index(on_wall)]);
    EXPECT_TRUE(solid[grid.index(on_wall - glm::ivec3(1, 0, 0))]);
}

TEST(Voxelize, NoPathOfEmptyVoxelsCrossesATiltedWall) {
    // A room split by a tilted wall x + y = 4: the halves are separate components, at
    // resolutions that put the wall through voxels in every way.
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {4, 4, 4});
    testing::add_quad(tris, {0, 4, 0}, {4, 0, 0}, {4, 0, 4}, {0, 4, 4});
    WorkerPool pool(1);
    for (int voxels : {11, 16, 23}) {
        const VoxelGrid grid = make_grid(tris, voxels);
        const std::vector<uint8_t> solid = voxelize_solid(grid, tris, pool);
        const VoidSelection s =
            select_void(grid, solid, std::vector<glm::vec3>{{1.0f, 1.0f, 2.0f}});
        EXPECT_EQ(s.kept_components, 1u) << voxels;
        EXPECT_EQ(s.dropped_components, 1u) << voxels;
        EXPECT_EQ(s.void_mask[static_cast<size_t>(place_seed(grid, solid, {3.0f, 3.0f, 2.0f}))], 0)
            << voxels;
    }
}

TEST(Voxelize, OpenSceneKeepsTheSpaceAroundIt) {
    // A floor and a low wall: the margin joins all the empty space into one component.
    std::vector<glm::vec3> tris;
    testing::add_quad(tris, {0, 0, 0}, {4, 0, 0}, {4, 0, 4}, {0, 0, 4});
    testing::add_box(tris, {1, 0, 1}, {3, 1, 1.2f});
    const VoxelGrid grid = make_grid(tris, 16);
    WorkerPool pool(1);
    const std::vector<uint8_t> solid = voxelize_solid(grid, tris, pool);
    const VoidSelection s = select_void(grid, solid, std::vector<glm::vec3>{{2, 2, 3}});
    EXPECT_EQ(s.kept_components, 1u);
    EXPECT_EQ(s.dropped_components, 0u);
    EXPECT_TRUE(s.void_mask[grid.index({0, grid.dims.y - 1, 0})]);  // the margin above
    EXPECT_FALSE(s.void_mask[grid.index({0, 0, 0})]);               // touches the floor's corner
}

TEST(Voxelize, SeedInASolidVoxelMovesToTheNearestEmptyOne) {
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {4, 4, 4});
    const VoxelGrid grid = make_grid(tris, 16);
    WorkerPool pool(1);
    const std::vector<uint8_t> solid = voxelize_solid(grid, tris, pool);
    // Just inside the floor, where the voxel is solid: the voxel above it.
    const glm::vec3 seed(2.1f, 0.01f, 2.1f);
    ASSERT_TRUE(solid[grid.index(grid.voxel_of(seed))]);
    const int64_t placed = place_seed(grid, solid, seed);
    ASSERT_GE(placed, 0);
    EXPECT_EQ(grid.coords(static_cast<size_t>(placed)), grid.voxel_of(seed) + glm::ivec3(0, 1, 0));
}

}  // namespace
}  // namespace vkskel::skeleton
