// ParDirCollapse: its invariants (every removal an elementary collapse of a free pair, steps
// in order, f in L, W respected), its agreement with a literal implementation, its result
// (thin; a ball goes to one vertex), and its independence of the thread count.
#include <gtest/gtest.h>

#include <random>

#include "reference.h"
#include "skeleton/betti.h"
#include "skeleton/collapse.h"
#include "skeleton/complex.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

using testing::Volume;

// Checks, at the moment each pair goes, that it is free in the current complex, that steps
// come in order within an iteration, that f is in L, and that g is not protected.
class CheckingPolicy {
public:
    explicit CheckingPolicy(const CellGrid& grid) : m_grid(grid) {}
    bool may_not_remove(uint32_t) const { return false; }
    void begin_iteration(CellGrid& grid, uint32_t) {
        // L by a full scan: closure of every f of a free pair (g protected or not).
        const testing::RefComplex ref = testing::to_reference(grid);
        m_in_l.assign(ref.present.size(), 0);
        for (size_t i = 0; i < ref.present.size(); ++i) {
            if (!ref.present[i]) continue;
            const auto co = ref.cofaces(ref.coords(i));
            if (co.size() == 1) {
                for (const glm::ivec3& c : ref.closure(co[0])) m_in_l[ref.index(c)] = 1;
            }
        }
        m_last_step = -1;
    }
    void removed(uint32_t f, uint32_t g, uint32_t) {
        ++pairs;
        const glm::ivec3 cf = m_grid.coords(f), cg = m_grid.coords(g);
        ASSERT_TRUE(m_grid.present(f) && m_grid.present(g));
        ASSERT_FALSE(m_grid.state(g) & cell::protect);
        ASSERT_EQ(m_grid.dimension(f), m_grid.dimension(g) + 1);
        int slot = -1;
        ASSERT_EQ(m_grid.present_cofaces(g, &slot), 1) << "g is not free";
        ASSERT_EQ(g + m_grid.neighbours_of(g).cofaces[slot], f);
        const glm::ivec3 v = cf - cg;
        const int axis = v.x ? 0 : (v.y ? 1 : 2);
        const int step = step_index(axis, v[axis] > 0 ? 1 : 0, m_grid.dimension(f));
        ASSERT_GE(step, m_last_step) << "steps out of order";
        m_last_step = step;
        const glm::ivec3 k = m_grid.khalimsky_dims();
        ASSERT_TRUE(m_in_l[static_cast<size_t>(cf.x) +
                           static_cast<size_t>(k.x) *
                               (static_cast<size_t>(cf.y) +
                                static_cast<size_t>(k.y) * static_cast<size_t>(cf.z))])
            << "f not in L";
    }
    void became_facet(uint32_t, uint32_t, int) {}

    uint64_t pairs = 0;

private:
    const CellGrid& m_grid;
    std::vector<uint8_t> m_in_l;
    int m_last_step = -1;
};

CellGrid complex_of(const Volume& v, WorkerPool& pool) {
    return CellGrid::from_void(v.grid.dims, v.void_mask, pool);
}

// Protects random edges and their vertices (W must be a complex).
void protect_random_edges(CellGrid& grid, unsigned seed, float p) {
    std::mt19937 random(seed);
    std::bernoulli_distribution coin(p);
    grid.for_each_cell(*std::make_unique<WorkerPool>(1), [&](int, uint32_t i, glm::ivec3) {
        if (!grid.present(i) || grid.dimension(i) != 1 || !coin(random)) return;
        grid.data()[i] |= cell::protect;
        const CellNeighbours& n = grid.neighbours_of(i);
        for (int f = 0; f < n.face_count; ++f) grid.data()[i + n.faces[f]] |= cell::protect;
    });
}

TEST(Collapse, EveryRemovalIsAnElementaryCollapseOfAFreePair) {
    WorkerPool pool(1);
    for (unsigned seed = 1; seed <= 6; ++seed) {
        CellGrid grid = complex_of(testing::random_voxels({7, 6, 7}, seed, 0.55f), pool);
        if (seed % 2 == 0) protect_random_edges(grid, seed, 0.05f);
        CheckingPolicy policy(grid);
        DirCollapse<CheckingPolicy>(grid, policy, pool).run(k_unbounded_layers);
        EXPECT_GT(policy.pairs, 0u);
        EXPECT_EQ(grid.count_by_dimension(pool)[3], 0u) << "not thin";
    }
}

TEST(Collapse, AgreesWithTheLiteralAlgorithm) {
    WorkerPool pool(2);
    for (unsigned seed = 10; seed < 18; ++seed) {
        CellGrid grid = complex_of(testing::random_voxels({6, 7, 5}, seed, 0.6f), pool);
        if (seed % 2) protect_random_edges(grid, seed, 0.08f);
        testing::RefComplex ref = testing::to_reference(grid);
        const uint32_t layers = seed % 3 == 0 ? 2 : k_unbounded_layers;
        testing::reference_collapse(ref, layers);
        // Small parallel threshold: the concurrent paths run on this small complex too.
        PlainPolicy policy;
        DirCollapse<PlainPolicy>(grid, policy, pool, seed % 4 == 0 ? 2 : 4096).run(layers);
        for (size_t i = 0; i < ref.present.size(); ++i) {
            ASSERT_EQ(grid.present(grid.index(ref.coords(i))), ref.present[i] != 0)
                << "seed " << seed;
        }
    }
}

TEST(Collapse, UnconstrainedBallGoesToOneVertex) {
    WorkerPool pool(2);
    CellGrid grid = complex_of(testing::ball(14), pool);
    par_dir_collapse(grid, k_unbounded_layers, pool);
    EXPECT_EQ(grid.count_by_dimension(pool), (std::array<uint64_t, 4>{1, 0, 0, 0}));
}

TEST(Collapse, ProtectedCellsStayAndTheResultKeepsTheTopology) {
    WorkerPool pool(2);
    const Volume v = testing::random_blobs(20, 5);
    CellGrid grid = complex_of(v, pool);
    const Betti before = betti_numbers(grid, pool);
    protect_random_edges(grid, 9, 0.01f);
    std::vector<uint32_t> protected_cells;
    for (uint32_t i = 0; i < grid.cell_count(); ++i) {
        if (grid.state(i) & cell::protect) protected_cells.push_back(i);
    }
    par_dir_collapse(grid, k_unbounded_layers, pool);
    for (uint32_t i : protected_cells) ASSERT_TRUE(grid.present(i));
    EXPECT_EQ(grid.count_by_dimension(pool)[3], 0u);
    EXPECT_EQ(betti_numbers(grid, pool), before);
}

TEST(Collapse, ResultDoesNotDependOnTheThreads) {
    const Volume v = testing::random_blobs(28, 7, 20);
    WorkerPool one(1), two(2);
    CellGrid a = complex_of(v, one), b = complex_of(v, two);
    PlainPolicy policy;
    const CollapseReport ra = DirCollapse<PlainPolicy>(a, policy, one).run(k_unbounded_layers);
    const CollapseReport rb = DirCollapse<PlainPolicy>(b, policy, two, 2).run(k_unbounded_layers);
    EXPECT_EQ(ra.iterations, rb.iterations);
    EXPECT_EQ(ra.pairs, rb.pairs);
    EXPECT_EQ(a.presence_raw(), b.presence_raw());
}

}  // namespace
}  // namespace vkskel::skeleton
