// The Khalimsky grid Φ(void)⁻ and the Betti numbers of cubical complexes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "skeleton/betti.h"
#include "skeleton/complex.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

CellGrid complex_of(const Volume& v, WorkerPool& pool) {
    return CellGrid::from_void(v.grid.dims, v.void_mask, pool);
}

TEST(Complex, SingleVoxelIsACubeWithAllItsFaces) {
    WorkerPool pool(1);
    std::vector<uint8_t> one = {1};
    const CellGrid grid = CellGrid::from_void({1, 1, 1}, one, pool);
    EXPECT_EQ(grid.khalimsky_dims(), glm::ivec3(3));
    const std::array<uint64_t, 4> counts = grid.count_by_dimension(pool);
    EXPECT_EQ(counts, (std::array<uint64_t, 4>{8, 12, 6, 1}));
    EXPECT_EQ(grid.dimension(grid.index({1, 1, 1})), 3);
    EXPECT_EQ(grid.dimension(grid.index({0, 1, 1})), 2);
    EXPECT_EQ(grid.dimension(grid.index({0, 0, 1})), 1);
    EXPECT_EQ(grid.dimension(grid.index({2, 2, 2})), 0);
    EXPECT_EQ(grid.coords(grid.index({2, 0, 1})), glm::ivec3(2, 0, 1));
}

TEST(Complex, CellsArePresentExactlyWhenAVoxelAroundThemIsVoid) {
    WorkerPool pool(2);
    const Volume v = testing::random_voxels({7, 6, 5}, 3, 0.5f);
    const CellGrid grid = complex_of(v, pool);
    const glm::ivec3 k = grid.khalimsky_dims();
    for (int c = 0; c < k.z; ++c) {
        for (int b = 0; b < k.y; ++b) {
            for (int a = 0; a < k.x; ++a) {
                // The voxels whose closed box holds this cell.
                bool any = false;
                for (int z = (c - 1) >> 1; z <= c >> 1; ++z)
                    for (int y = (b - 1) >> 1; y <= b >> 1; ++y)
                        for (int x = (a - 1) >> 1; x <= a >> 1; ++x)
                            if (v.grid.contains({x, y, z}) && v.void_mask[v.grid.index(x, y, z)])
                                any = true;
                ASSERT_EQ(grid.present(grid.index({a, b, c})), any) << a << " " << b << " " << c;
            }
        }
    }
}

TEST(Complex, NeighbourTablesMatchTheDefinitions) {
    const CellGrid grid({3, 3, 3});
    const uint32_t edge = grid.index({2, 3, 2});  // odd y: an edge along y
    const CellNeighbours& n = grid.neighbours_of(edge);
    EXPECT_EQ(n.dimension, 1);
    EXPECT_EQ(n.face_count, 2);
    EXPECT_EQ(n.coface_count, 4);
    EXPECT_EQ(n.star_count, 8);  // 4 squares and 4 cubes
    EXPECT_EQ(edge + n.faces[0], grid.index({2, 2, 2}));
    EXPECT_EQ(edge + n.faces[1], grid.index({2, 4, 2}));
    const CellNeighbours& vertex = grid.neighbours_of(grid.index({2, 2, 2}));
    EXPECT_EQ(vertex.coface_count, 6);
    EXPECT_EQ(vertex.star_count, 26);
}

// The block layout's promise: every cell, padding included, has its own index, and the
// table offsets of its type lead to the neighbours it names, whatever the cell's place.
TEST(Complex, NeighbourOffsetsDependOnTheTypeAlone) {
    const CellGrid grid(glm::ivec3(3, 4, 5));
    const glm::ivec3 k = grid.khalimsky_dims();
    std::vector<int> indexed(grid.cell_count(), 0);
    for (int c = -2; c <= k.z; ++c) {
        for (int b = -2; b <= k.y; ++b) {
            for (int a = -2; a <= k.x; ++a) {
                const uint32_t i = grid.index({a, b, c});
                ASSERT_LT(i, grid.cell_count());
                ASSERT_EQ(grid.coords(i), glm::ivec3(a, b, c));
                ++indexed[i];
            }
        }
    }
    for (int n : indexed) ASSERT_EQ(n, 1);
    // Inside the grid, every face, coface and star cell through the tables, and two steps.
    for (int c = 0; c < k.z; ++c) {
        for (int b = 0; b < k.y; ++b) {
            for (int a = 0; a < k.x; ++a) {
                const glm::ivec3 here(a, b, c);
                const uint32_t i = grid.index(here);
                const int type = (a & 1) | (b & 1) << 1 | (c & 1) << 2;
                const CellNeighbours& n = grid.neighbours_of_type(type);
                // A face: one odd coordinate moved by one; a coface: one even one; a star
                // cell: any even ones.
                auto moved_axes = [&](int64_t offset) {
                    const glm::ivec3 d = grid.coords(static_cast<uint32_t>(i + offset)) - here;
                    EXPECT_LE(std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)}), 1);
                    return (d.x != 0) | (d.y != 0) << 1 | (d.z != 0) << 2;
                };
                for (int f = 0; f < n.face_count; ++f) {
                    const int axes = moved_axes(n.faces[f]);
                    ASSERT_TRUE(axes == 1 || axes == 2 || axes == 4);
                    ASSERT_EQ(axes & type, axes);
                }
                for (int f = 0; f < n.coface_count; ++f) {
                    glm::ivec3 d(0);
                    d[n.coface_axis[f]] = n.coface_sign[f];
                    ASSERT_EQ(i + n.cofaces[f], grid.index(here + d));
                }
                for (int f = 0; f < n.star_count; ++f) {
                    const int axes = moved_axes(n.star[f]);
                    ASSERT_NE(axes, 0);
                    ASSERT_EQ(axes & type, 0);
                }
                for (int axis = 0; axis < 3; ++axis) {
                    glm::ivec3 d(0);
                    d[axis] = 2;
                    ASSERT_EQ(grid.index(here + d), i + grid.block_stride(axis));
                }
            }
        }
    }
}

// The compile-time shape of one cell type (what the collapse reads) names the cells of its
// table: the same faces in the same order, and per face its cofaces in the face's own table but
// the cell itself, each once, with the direction the face's table gives it.
template <int Type>
void expect_shape_of_table(const CellGrid& grid) {
    constexpr FaceShape<Type> shape = face_shape<Type>();
    const CellNeighbours& table = grid.neighbours_of_type(Type);
    const glm::ivec3 at(2 + (Type & 1), 2 + (Type >> 1 & 1), 2 + (Type >> 2 & 1));
    auto offset = [&](CellOffset o) {
        return o.constant + o.y * grid.block_stride(1) + o.z * grid.block_stride(2);
    };
    ASSERT_EQ(shape.face_count, table.face_count) << "type " << Type;
    for (int n = 0; n < shape.face_count; ++n) {
        EXPECT_EQ(offset(shape.faces[n]), table.faces[n]) << "type " << Type << ", face " << n;
        const CellNeighbours& face = grid.neighbours_of(grid.index(at) + table.faces[n]);
        ASSERT_EQ(shape.sibling_count, face.coface_count - 1) << "type " << Type;
        std::vector<int> slots;
        for (int c = 0; c < shape.sibling_count; ++c) {
            const int64_t sibling = offset(shape.siblings[n][c]);
            int slot = 0;
            while (slot < face.coface_count && table.faces[n] + face.cofaces[slot] != sibling)
                ++slot;
            ASSERT_LT(slot, face.coface_count) << "type " << Type << ", face " << n;
            EXPECT_NE(sibling, 0) << "type " << Type << ", face " << n;
            EXPECT_EQ(shape.directions[n][c],
                      2 * face.coface_axis[slot] + (face.coface_sign[slot] > 0))
                << "type " << Type << ", face " << n << ", sibling " << c;
            slots.push_back(slot);
        }
        std::sort(slots.begin(), slots.end());
        EXPECT_EQ(std::unique(slots.begin(), slots.end()), slots.end()) << "type " << Type;
    }
}

TEST(Complex, FaceShapesNameTheCellsOfTheTables) {
    const CellGrid grid(glm::ivec3(5, 3, 4));
    expect_shape_of_table<1>(grid);
    expect_shape_of_table<2>(grid);
    expect_shape_of_table<3>(grid);
    expect_shape_of_table<4>(grid);
    expect_shape_of_table<5>(grid);
    expect_shape_of_table<6>(grid);
    expect_shape_of_table<7>(grid);
}

TEST(Complex, CellsOfOneDimensionAreVisitedOnceEach) {
    WorkerPool pool(2);
    const CellGrid grid(glm::ivec3(5, 3, 4));
    for (int dimension = 0; dimension <= 3; ++dimension) {
        std::vector<int> visits(grid.cell_count(), 0);
        grid.for_each_cell_of_dimension(pool, dimension, [&](int, uint32_t i, glm::ivec3 k) {
            EXPECT_EQ(grid.index(k), i);
            ++visits[i];
        });
        grid.for_each_cell(pool, [&](int, uint32_t i, glm::ivec3) {
            EXPECT_EQ(visits[i], grid.dimension(i) == dimension ? 1 : 0)
                << "dimension " << dimension;
            visits[i] = 0;
        });
        for (int v : visits) ASSERT_EQ(v, 0);  // nothing outside the grid
    }
}

TEST(Complex, PresentCellsAreVisitedOnceEachInIndexOrder) {
    WorkerPool pool(2);
    const CellGrid grid = complex_of(testing::random_voxels({9, 7, 6}, 5, 0.3f), pool);
    PerThread<std::vector<uint32_t>> seen(2);
    grid.for_each_present(pool, [&](int thread, uint32_t i) { seen[thread].push_back(i); });
    std::vector<uint32_t> visited, present;
    gather_lists(seen, visited);
    for (uint32_t i = 0; i < grid.cell_count(); ++i)
        if (grid.present(i)) present.push_back(i);
    EXPECT_GT(present.size(), 100u);
    EXPECT_EQ(visited, present);
}

TEST(Betti, OfTheSyntheticVolumes) {
    WorkerPool pool(2);
    for (const Volume& v :
         {testing::room_with_boxes(24), testing::two_rooms(24), testing::room_with_torus(24),
          testing::four_pillars(24), testing::corridor_maze(24)}) {
        const Betti b = betti_numbers(complex_of(v, pool), pool);
        EXPECT_EQ(b.b, v.betti) << v.name;
        EXPECT_EQ(b.euler, v.betti[0] - v.betti[1] + v.betti[2]) << v.name;
    }
}

TEST(Betti, HollowBallHasACavityAndTwoBallsTwoComponents) {
    WorkerPool pool(1);
    const Volume shell =
        testing::make_volume("shell", {12, 12, 12}, {1, 0, 1}, [](int x, int y, int z) {
            return !testing::in_box(x, y, z, {4, 4, 4}, {7, 7, 7});
        });
    EXPECT_EQ(betti_numbers(complex_of(shell, pool), pool).b, shell.betti);
    const Volume two =
        testing::make_volume("two", {12, 6, 6}, {2, 0, 0}, [](int x, int, int) { return x != 5; });
    EXPECT_EQ(betti_numbers(complex_of(two, pool), pool).b, two.betti);
    // Voxels touching along an edge only are one component of the complex.
    const Volume diagonal = testing::make_volume(
        "diagonal", {4, 4, 3}, {1, 0, 0},
        [](int x, int y, int) { return (x == 1 && y == 1) || (x == 2 && y == 2); });
    EXPECT_EQ(betti_numbers(complex_of(diagonal, pool), pool).b, diagonal.betti);
}

}  // namespace
}  // namespace vkskel::skeleton
