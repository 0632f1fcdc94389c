// The distance map D and the opening function Ω against their naive definitions on small
// random volumes, and the face extensions D̃, Ω̃ and the decenterness.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <optional>

#include "skeleton/distance.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

int l1(glm::ivec3 a, glm::ivec3 b) {
    const glm::ivec3 d = glm::abs(a - b);
    return d.x + d.y + d.z;
}

// D by definition: L1 distance to the nearest non-void voxel or to the outside of the grid.
std::vector<uint16_t> naive_distance(const Volume& v) {
    const VoxelGrid& g = v.grid;
    std::vector<uint16_t> d(g.voxel_count(), 0);
    for (size_t i = 0; i < d.size(); ++i) {
        if (!v.void_mask[i]) continue;
        const glm::ivec3 x = g.coords(i);
        int best =
            std::min({x.x + 1, x.y + 1, x.z + 1, g.dims.x - x.x, g.dims.y - x.y, g.dims.z - x.z});
        for (size_t j = 0; j < d.size(); ++j) {
            if (!v.void_mask[j]) best = std::min(best, l1(x, g.coords(j)));
        }
        d[i] = static_cast<uint16_t>(best);
    }
    return d;
}

// Ω by definition: max D(y) over the y whose open ball of radius D(y) holds x.
std::vector<uint16_t> naive_opening(const Volume& v, const std::vector<uint16_t>& d) {
    const VoxelGrid& g = v.grid;
    std::vector<uint16_t> omega(d.size(), 0);
    for (size_t i = 0; i < d.size(); ++i) {
        if (!v.void_mask[i]) continue;
        for (size_t j = 0; j < d.size(); ++j) {
            if (l1(g.coords(i), g.coords(j)) < d[j]) omega[i] = std::max(omega[i], d[j]);
        }
    }
    return omega;
}

TEST(Distance, DistanceMapMatchesTheDefinition) {
    WorkerPool pool(2);
    for (unsigned seed = 1; seed <= 4; ++seed) {
        const Volume v = seed % 2 ? testing::random_voxels({11, 9, 10}, seed, 0.85f)
                                  : testing::random_blobs(12, seed, 5);
        EXPECT_EQ(distance_map(v.grid.dims, v.void_mask, pool), naive_distance(v)) << v.name;
    }
}

TEST(Distance, OpeningMatchesTheDefinition) {
    WorkerPool pool(1);
    for (unsigned seed = 1; seed <= 6; ++seed) {
        const Volume v = seed % 2 ? testing::random_voxels({12, 11, 10}, seed, 0.9f)
                                  : testing::random_blobs(13, seed, 6);
        const std::vector<uint16_t> d = distance_map(v.grid.dims, v.void_mask, pool);
        const std::vector<uint16_t> expected = naive_opening(v, d);
        EXPECT_EQ(opening_map(v.grid.dims, d), expected) << v.name;
        EXPECT_EQ(opening_map(v.grid.dims, d, true), expected) << v.name << ", 16-bit reach";
    }
    // A big open room, where balls of many radii overlap.
    const Volume room = testing::room_with_boxes(16);
    const std::vector<uint16_t> d = distance_map(room.grid.dims, room.void_mask, pool);
    EXPECT_EQ(opening_map(room.grid.dims, d), naive_opening(room, d));
}

TEST(Distance, FaceExtensionsTakeTheMaxOverTheCubesAround) {
    // A 2x2x2 grid with D = 1..8 written by hand.
    DistanceMaps maps;
    maps.dims = {2, 2, 2};
    maps.d = {1, 2, 3, 4, 5, 6, 7, 8};
    maps.omega = {8, 2, 3, 4, 5, 6, 7, 9};
    EXPECT_EQ(maps.d_face({1, 1, 1}), 1);  // cube (0,0,0)
    EXPECT_EQ(maps.d_face({2, 1, 1}), 2);  // square between voxels 0 and 1
    EXPECT_EQ(maps.d_face({2, 2, 1}), 4);  // edge between voxels 0..3
    EXPECT_EQ(maps.d_face({2, 2, 2}), 8);  // the middle vertex: all eight
    EXPECT_EQ(maps.d_face({0, 0, 0}), 1);  // a corner: only voxel 0
    EXPECT_EQ(maps.omega_face({2, 2, 1}), 8);
    EXPECT_EQ(maps.decenter({2, 2, 1}), 4);
    EXPECT_EQ(maps.decenter({2, 2, 2}), 1);
}

TEST(Distance, DecenternessIsNeverNegative) {
    WorkerPool pool(2);
    const Volume v = testing::random_blobs(14, 9, 8);
    const DistanceMaps maps = compute_distance_maps(v.grid.dims, v.void_mask, pool);
    const glm::ivec3 k = 2 * v.grid.dims + 1;
    for (int c = 0; c < k.z; ++c)
        for (int b = 0; b < k.y; ++b)
            for (int a = 0; a < k.x; ++a) ASSERT_GE(maps.decenter({a, b, c}), 0);
}

TEST(Distance, OpeningProbeAgreesWithTheOpeningMap) {
    WorkerPool pool(1);
    std::vector<Volume> volumes = {testing::room_with_boxes(16), testing::room_with_torus(14)};
    for (unsigned seed = 1; seed <= 4; ++seed)
        volumes.push_back(seed % 2 ? testing::random_voxels({12, 11, 10}, seed, 0.9f)
                                   : testing::random_blobs(13, seed, 6));
    for (const Volume& v : volumes) {
        const DistanceMaps maps = compute_distance_maps(v.grid.dims, v.void_mask, pool);
        OpeningProbe probe(maps, SIZE_MAX);
        const glm::ivec3 k = 2 * v.grid.dims + 1;
        for (int c = 0; c < k.z; ++c)
            for (int b = 0; b < k.y; ++b)
                for (int a = 0; a < k.x; ++a) {
                    const int omega = maps.omega_face({a, b, c});
                    for (int bound : {omega - 1, omega, omega + 1}) {
                        if (bound < 0) continue;
                        const auto reaches = probe.reaches({a, b, c}, static_cast<uint16_t>(bound));
                        ASSERT_TRUE(reaches.has_value());
                        ASSERT_EQ(*reaches, omega >= bound)
                            << v.name << " at " << a << "," << b << "," << c << ", bound " << bound;
                    }
                }
    }
}

TEST(Distance, OpeningProbeStopsWhenItsBudgetIsSpent) {
    WorkerPool pool(1);
    const Volume room = testing::room_with_boxes(16);
    const DistanceMaps maps = compute_distance_maps(room.grid.dims, room.void_mask, pool);
    // A voxel by a wall, in the ball of a voxel further in: its probe must walk.
    const glm::ivec3 voxel(1, 5, 8);
    ASSERT_GT(maps.omega[room.grid.index(voxel)], maps.d[room.grid.index(voxel)]);
    const glm::ivec3 k = 2 * voxel + 1;
    const uint16_t omega = maps.omega_face(k);
    OpeningProbe spent(maps, 3);
    EXPECT_FALSE(spent.reaches(k, omega).has_value());
    OpeningProbe enough(maps, room.grid.voxel_count());
    EXPECT_EQ(enough.reaches(k, omega), std::optional<bool>(true));
    EXPECT_EQ(enough.reaches(k, omega + 1), std::optional<bool>(false));
}

}  // namespace
}  // namespace vkskel::skeleton
