// The curvilinear skeleton keeps the homotopy type of the void: on every synthetic volume the
// Betti numbers and Euler characteristic of the thin complex equal those of the void (and the
// void's are the ones the volume was built to have), and the result has no cube. Default
// rule, max-over-squares rule and online mode.
#include <gtest/gtest.h>

#include "skeleton/skeleton.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

struct Mode {
    const char* name;
    Options options;
};

std::vector<Mode> modes() {
    Options by_birth, by_squares, online;
    by_squares.max_over_squares = true;
    online.online = true;
    return {{"birth", by_birth}, {"max over squares", by_squares}, {"online", online}};
}

void expect_homotopic(const Volume& v, const Options& options, const char* mode) {
    const Result r = build_skeleton_from_void(v.grid, v.void_mask, options);
    const Stats& s = r.stats;
    ASSERT_TRUE(s.betti_computed);
    if (v.betti[0] >= 0) {
        EXPECT_EQ(s.betti_void.b, v.betti) << v.name << " (" << mode << ")";
    }
    EXPECT_EQ(s.betti_skeleton.b, s.betti_void.b) << v.name << " (" << mode << ")";
    EXPECT_EQ(s.betti_skeleton.euler, s.betti_void.euler) << v.name << " (" << mode << ")";
    EXPECT_EQ(r.complex.count_by_dimension(*std::make_unique<WorkerPool>(1))[3], 0u)
        << v.name << " (" << mode << "): not thin";
}

TEST(Homotopy, SyntheticVolumes) {
    const std::vector<Volume> volumes = {testing::room_with_boxes(28), testing::two_rooms(28),
                                         testing::room_with_torus(28), testing::four_pillars(28),
                                         testing::corridor_maze(28)};
    for (const Mode& mode : modes()) {
        for (const Volume& v : volumes) expect_homotopic(v, mode.options, mode.name);
    }
}

TEST(Homotopy, RandomBlobs) {
    for (const Mode& mode : modes()) {
        for (unsigned seed = 1; seed <= 4; ++seed)
            expect_homotopic(testing::random_blobs(22, seed, 16), mode.options, mode.name);
    }
}

TEST(Homotopy, RandomVoxels) {
    Options options;
    options.threads = 2;
    for (unsigned seed = 1; seed <= 6; ++seed)
        expect_homotopic(testing::random_voxels({12, 10, 11}, seed, 0.6f), options, "birth");
}

}  // namespace
}  // namespace vkskel::skeleton
