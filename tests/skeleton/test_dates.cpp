// Birth, death and lifespan: hand-checked dates on tiny complexes, agreement with the literal
// algorithm, and ParDirCollapse(X, ∅, d) = the unbounded run after d iterations.
#include <gtest/gtest.h>

#include "reference.h"
#include "skeleton/collapse.h"
#include "skeleton/dates.h"
#include "skeleton/distance.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

CellGrid complex_of(const Volume& v, WorkerPool& pool) {
    return CellGrid::from_void(v.grid.dims, v.void_mask, pool);
}

// A single voxel goes in one iteration: (x, -, 3) takes the cube with its +x square, the
// cascade of later steps takes the rest, and the corner (0, 0, 0) is left (worked by hand).
TEST(Dates, SingleVoxel) {
    WorkerPool pool(1);
    std::vector<uint8_t> one = {1};
    CellGrid grid = CellGrid::from_void({1, 1, 1}, one, pool);
    const CellGrid x0 = grid.clone();
    const DeathMap dates = compute_dates(grid, pool);
    EXPECT_EQ(dates.iterations, 1u);
    for (int c = 0; c < 3; ++c)
        for (int b = 0; b < 3; ++b)
            for (int a = 0; a < 3; ++a) {
                const uint32_t i = grid.index({a, b, c});
                const uint16_t expected = (a == 0 && b == 0 && c == 0) ? k_never : 1;
                EXPECT_EQ(dates.death(i), expected) << a << b << c;
            }
    // Births: the cube is a facet from the start; everything else is freed in iteration 1.
    EXPECT_EQ(dates.birth(x0, x0.index({1, 1, 1})), 0);
    EXPECT_EQ(dates.birth(x0, x0.index({2, 1, 1})), 1);
    EXPECT_EQ(dates.birth(x0, x0.index({1, 0, 0})), 1);
    EXPECT_EQ(dates.birth(x0, x0.index({0, 0, 0})), 1);
    EXPECT_EQ(dates.lifespan(x0, x0.index({1, 0, 0})), 0);
    EXPECT_EQ(dates.lifespan(x0, x0.index({0, 0, 0})), k_never);
}

// A 3x3x3 block: the 26 outer cubes hold a free square at the start, so they are in Border
// and go in iteration 1; the centre cube is not in L (no border cube contains it), so it
// waits for iteration 2, where it is a border cube.
TEST(Dates, BlockPeelsOneLayerPerIteration) {
    WorkerPool pool(1);
    const Volume v =
        testing::make_volume("block", {5, 5, 5}, {1, 0, 0}, [](int, int, int) { return true; });
    CellGrid grid = complex_of(v, pool);
    const CellGrid x0 = grid.clone();
    const DeathMap dates = compute_dates(grid, pool);
    for (int z = 1; z <= 3; ++z)
        for (int y = 1; y <= 3; ++y)
            for (int x = 1; x <= 3; ++x) {
                const uint32_t cube = grid.index({2 * x + 1, 2 * y + 1, 2 * z + 1});
                EXPECT_EQ(dates.death(cube), (x == 2 && y == 2 && z == 2) ? 2 : 1);
                EXPECT_EQ(dates.birth(x0, cube), 0);
            }
    // The square between the centre cube and its -x neighbour: a facet once both cubes are
    // gone (birth 2), so it cannot die before iteration 2.
    const uint32_t square = grid.index({4, 5, 5});
    EXPECT_EQ(dates.birth(x0, square), 2);
    EXPECT_GE(dates.death(square), 2);
    // A square on the block's outside has one cube: birth 1 (the outer cube's death).
    EXPECT_EQ(dates.birth(x0, grid.index({2, 5, 5})), 1);
}

// A ring of eight voxels: a loop of edges never dies, and everything else does.
TEST(Dates, RingKeepsALoopForever) {
    WorkerPool pool(1);
    const Volume ring = testing::make_volume("ring", {5, 3, 5}, {1, 1, 0},
                                             [](int x, int, int z) { return !(x == 2 && z == 2); });
    CellGrid grid = complex_of(ring, pool);
    const DeathMap dates = compute_dates(grid, pool);
    const std::array<uint64_t, 4> left = grid.count_by_dimension(pool);
    EXPECT_EQ(left[2] + left[3], 0u);
    EXPECT_EQ(left[0], left[1]);  // a cycle
    EXPECT_GT(left[1], 3u);
    uint64_t immortal_edges = 0;
    for (uint32_t i = 0; i < grid.cell_count(); ++i) {
        if (dates.in_x(i) && dates.death(i) == k_never) {
            EXPECT_TRUE(grid.present(i));
            immortal_edges += grid.dimension(i) == 1;
        }
    }
    EXPECT_EQ(immortal_edges, left[1]);
}

TEST(Dates, AgreeWithTheLiteralAlgorithm) {
    WorkerPool pool(2);
    for (unsigned seed = 20; seed < 26; ++seed) {
        CellGrid grid = complex_of(testing::random_voxels({7, 6, 6}, seed, 0.65f), pool);
        testing::RefComplex ref = testing::to_reference(grid);
        const uint32_t iterations = testing::reference_collapse(ref, k_unbounded_layers);
        const DeathMap dates = compute_dates(grid, pool);
        EXPECT_EQ(dates.iterations, iterations);
        for (size_t i = 0; i < ref.death.size(); ++i) {
            ASSERT_EQ(dates.death(grid.index(ref.coords(i))), ref.death[i]) << "seed " << seed;
        }
    }
}

// A tube of 520 voxels shrinks by one voxel at each end per iteration: 260 iterations, dates
// past one byte.
TEST(Dates, AgreeWithTheLiteralAlgorithmOnALongTube) {
    WorkerPool pool(2);
    const Volume tube =
        testing::make_volume("tube", {3, 3, 522}, {1, 0, 0}, [](int, int, int) { return true; });
    CellGrid grid = complex_of(tube, pool);
    const CellGrid x0 = grid.clone();
    testing::RefComplex ref = testing::to_reference(grid);
    const uint32_t iterations = testing::reference_collapse(ref, k_unbounded_layers);
    const DeathMap dates = compute_dates(grid, pool);
    ASSERT_GT(iterations, 255u);
    EXPECT_EQ(dates.iterations, iterations);
    for (size_t i = 0; i < ref.death.size(); ++i) {
        const glm::ivec3 c = ref.coords(i);
        const uint32_t cell = grid.index(c);
        ASSERT_EQ(dates.death(cell), ref.death[i]) << c.x << " " << c.y << " " << c.z;
        // Birth: the latest death among the cofaces in X.
        uint16_t birth = 0;
        for (int n = 0; n < x0.neighbours_of(cell).coface_count; ++n) {
            const glm::ivec3 coface =
                grid.coords(static_cast<uint32_t>(cell + x0.neighbours_of(cell).cofaces[n]));
            if (ref.inside(coface)) birth = std::max(birth, ref.death[ref.index(coface)]);
        }
        ASSERT_EQ(dates.birth(x0, cell), birth);
        if (testing::RefComplex::dim(c) == 1) {
            ASSERT_EQ(dates.birth<1>(x0, cell), birth);
        }
    }
    // Restored part-way and beyond the run's end.
    for (uint32_t d : {254u, 255u, 259u, 300u}) {
        CellGrid restored = x0.clone();
        restore_from_dates(restored, dates, d, pool);
        for (size_t i = 0; i < ref.death.size(); ++i) {
            const uint32_t cell = grid.index(ref.coords(i));
            ASSERT_EQ(restored.present(cell), ref.death[i] > d) << "d = " << d;
        }
    }
}

// A restore past the run's end leaves what the run left.
TEST(Dates, RestoreBeyondTheLastIterationKeepsOnlyTheSurvivors) {
    WorkerPool pool(1);
    const Volume ring = testing::make_volume("ring", {5, 3, 5}, {1, 1, 0},
                                             [](int x, int, int z) { return !(x == 2 && z == 2); });
    CellGrid grid = complex_of(ring, pool);
    const CellGrid x0 = grid.clone();
    const DeathMap dates = compute_dates(grid, pool);
    for (uint32_t d : {dates.iterations, 254u, 255u, 1000u}) {
        CellGrid restored = x0.clone();
        restore_from_dates(restored, dates, d, pool);
        for (uint32_t i = 0; i < grid.cell_count(); ++i)
            ASSERT_EQ(restored.present(i), grid.present(i)) << "d = " << d;
    }
}

TEST(Dates, BoundedRunIsTheUnboundedRunCutAfterDIterations) {
    WorkerPool pool(2);
    const Volume v = testing::random_blobs(18, 3, 8);
    CellGrid full = complex_of(v, pool);
    const DeathMap dates = compute_dates(full, pool);
    ASSERT_GT(dates.iterations, 3u);
    for (uint32_t d = 0; d <= dates.iterations; ++d) {
        CellGrid bounded = complex_of(v, pool);
        par_dir_collapse(bounded, d, pool);
        for (uint32_t i = 0; i < bounded.cell_count(); ++i) {
            const bool alive = dates.in_x(i) && dates.death(i) > d;  // k_never > any d
            ASSERT_EQ(bounded.present(i), alive) << "d = " << d;
        }
    }
}

TEST(Dates, BirthNeverAfterDeath) {
    WorkerPool pool(2);
    CellGrid grid = complex_of(testing::random_blobs(16, 11), pool);
    const CellGrid x0 = grid.clone();
    const DeathMap dates = compute_dates(grid, pool);
    for (uint32_t i = 0; i < grid.cell_count(); ++i) {
        if (!dates.in_x(i)) continue;
        ASSERT_LE(dates.birth(x0, i), dates.death(i));
        if (dates.death(i) == k_never) continue;
        ASSERT_EQ(dates.lifespan(x0, i), dates.death(i) - dates.birth(x0, i));
    }
}

// Every cube of X with a free square at the start of an iteration goes in that iteration, and no
// other cube can (nothing contains a cube, so a cube is in L only when it is in Border): so a
// cube dies at its voxel's distance D to the outside of the void. No face dies before the last
// cube that contains it (it can go only with that cube, or once it is a facet): Death >= D̃.
TEST(Dates, CubesDieAtTheirDistanceAndNoFaceBeforeItsCubes) {
    WorkerPool pool(2);
    for (unsigned seed = 1; seed <= 4; ++seed) {
        const Volume v = seed % 2 ? testing::random_blobs(20, seed, 8)
                                  : testing::random_voxels({14, 12, 13}, seed, 0.8f);
        DistanceMaps maps;
        maps.dims = v.grid.dims;
        maps.d = distance_map(v.grid.dims, v.void_mask, pool);
        CellGrid grid = complex_of(v, pool);
        const DeathMap dates = compute_dates(grid, pool);
        const glm::ivec3 k = grid.khalimsky_dims();
        for (int c = 0; c < k.z; ++c)
            for (int b = 0; b < k.y; ++b)
                for (int a = 0; a < k.x; ++a) {
                    const uint32_t i = grid.index({a, b, c});
                    if (!dates.in_x(i)) continue;
                    const uint16_t d_face = maps.d_face({a, b, c});
                    if (grid.dimension(i) == 3)
                        ASSERT_EQ(dates.death(i), d_face) << v.name << " cube " << a << b << c;
                    else
                        ASSERT_GE(dates.death(i), d_face) << v.name << " face " << a << b << c;
                }
    }
}

}  // namespace
}  // namespace vkskel::skeleton
