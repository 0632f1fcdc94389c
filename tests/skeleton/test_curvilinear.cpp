// LOC₁ and Alg. 2: the edges kept, W kept whole, and the constrained run started where it
// parts from the unconstrained one giving exactly the run from X.
#include <gtest/gtest.h>

#include "skeleton/curvilinear.h"
#include "skeleton/dates.h"
#include "skeleton/distance.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

struct Prepared {
    CellGrid grid;
    DeathMap dates;
    DistanceMaps maps;
};

Prepared prepare(const Volume& v, WorkerPool& pool) {
    Prepared p{CellGrid::from_void(v.grid.dims, v.void_mask, pool), {}, {}};
    p.maps = compute_distance_maps(v.grid.dims, v.void_mask, pool);
    p.dates = compute_dates(p.grid, pool);
    return p;
}

TEST(Curvilinear, ShortcutGivesTheRunFromX) {
    WorkerPool pool(2);
    std::vector<Volume> volumes = {testing::tube(40, 3.5f), testing::room_with_torus(20),
                                   testing::corridor_maze(24), testing::four_pillars(20),
                                   testing::random_blobs(20, 4, 14)};
    for (unsigned seed = 1; seed <= 16; ++seed)
        volumes.push_back(testing::random_voxels({10, 9, 10}, seed, 0.7f));
    for (const Volume& v : volumes) {
        for (Loc1Rule rule : {Loc1Rule::birth, Loc1Rule::max_over_squares}) {
            Prepared a = prepare(v, pool);
            const std::vector<uint32_t> edges = loc1_edges(a.grid, a.dates, a.maps, rule, pool);
            CellGrid b = a.grid.clone();
            const CollapseReport from_shortcut = thin_to_curves(a.grid, a.dates, edges, pool, true);
            const CollapseReport from_x = thin_to_curves(b, a.dates, edges, pool, false);
            EXPECT_EQ(a.grid.presence_raw(), b.presence_raw()) << v.name;
            EXPECT_EQ(from_shortcut.iterations, from_x.iterations) << v.name;
        }
    }
}

TEST(Curvilinear, TheShortcutSkipsIterationsOnATube) {
    WorkerPool pool(1);
    Prepared p = prepare(testing::tube(40, 3.5f), pool);
    const std::vector<uint32_t> edges = loc1_edges(p.grid, p.dates, p.maps, Loc1Rule::birth, pool);
    ASSERT_FALSE(edges.empty());
    const uint32_t first = first_w_removal(p.dates, edges);
    EXPECT_GT(first, 1u);
    EXPECT_LT(first, p.dates.iterations);
    // No LOC₁ edge: the constrained run is the unconstrained one.
    EXPECT_EQ(first_w_removal(p.dates, {}), k_unbounded_layers);
}

void expect_rule(const Volume& v, size_t& immortal, size_t& on_threshold) {
    WorkerPool pool(2);
    Prepared p = prepare(v, pool);
    const std::vector<uint32_t> edges = loc1_edges(p.grid, p.dates, p.maps, Loc1Rule::birth, pool);
    for (uint32_t i = 0; i < p.grid.cell_count(); ++i) {
        if (!p.dates.in_x(i) || p.grid.dimension(i) != 1) continue;
        const bool kept = std::binary_search(edges.begin(), edges.end(), i);
        const int death = p.dates.death(i), birth = p.dates.birth(p.grid, i);
        if (death == k_never) {
            EXPECT_TRUE(kept);  // the torus's loop and cavity surface never die
            ++immortal;
            continue;
        }
        const int threshold = p.maps.decenter(p.grid.coords(i)) + birth;
        EXPECT_EQ(kept, death - birth > threshold) << v.name;
        on_threshold += death - birth == threshold;
        if (death == birth) {
            EXPECT_FALSE(kept);
        }
    }
}

// Without Ω, LOC₁ probes it at the edges that need it, or computes it when its budget is spent:
// the same edges either way.
TEST(Curvilinear, EdgesDoNotDependOnHowTheOpeningIsFound) {
    WorkerPool pool(2);
    std::vector<Volume> volumes = {testing::room_with_torus(20), testing::two_rooms(24),
                                   testing::corridor_maze(24), testing::tube(40, 3.5f)};
    for (unsigned seed = 1; seed <= 4; ++seed)
        volumes.push_back(testing::random_blobs(20, seed, 14));
    size_t probed = 0;
    for (const Volume& v : volumes) {
        const Prepared p = prepare(v, pool);
        DistanceMaps d_only = p.maps;
        d_only.omega.clear();
        for (Loc1Rule rule : {Loc1Rule::birth, Loc1Rule::max_over_squares}) {
            const auto expected = loc1_edges(p.grid, p.dates, p.maps, rule, pool);
            EXPECT_EQ(loc1_edges(p.grid, p.dates, d_only, rule, pool), expected) << v.name;
            EXPECT_EQ(loc1_edges(p.grid, p.dates, d_only, rule, pool, 0.0), expected) << v.name;
            probed += expected.size();
        }
    }
    EXPECT_GT(probed, 0u);
}

TEST(Curvilinear, KeptEdgesFollowTheRule) {
    size_t immortal = 0, on_threshold = 0;
    expect_rule(testing::room_with_torus(20), immortal, on_threshold);
    for (unsigned seed = 1; seed <= 6; ++seed)
        expect_rule(testing::random_blobs(20, seed, 14), immortal, on_threshold);
    expect_rule(testing::tube(40, 3.5f), immortal, on_threshold);
    EXPECT_GT(immortal, 0u);
    EXPECT_GT(on_threshold, 0u) << "some edge must sit exactly on the threshold";
}

TEST(Curvilinear, WStaysWhole) {
    WorkerPool pool(2);
    Prepared p = prepare(testing::corridor_maze(24), pool);
    const std::vector<uint32_t> edges = loc1_edges(p.grid, p.dates, p.maps, Loc1Rule::birth, pool);
    ASSERT_FALSE(edges.empty());
    thin_to_curves(p.grid, p.dates, edges, pool);
    for (uint32_t e : edges) {
        ASSERT_TRUE(p.grid.present(e));
        const CellNeighbours& n = p.grid.neighbours_of(e);
        for (int f = 0; f < n.face_count; ++f)
            ASSERT_TRUE(p.grid.present(static_cast<uint32_t>(e + n.faces[f])));
    }
    EXPECT_EQ(p.grid.count_by_dimension(pool)[3], 0u);
}

}  // namespace
}  // namespace vkskel::skeleton
