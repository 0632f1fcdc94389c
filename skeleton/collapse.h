#pragma once
// ParDirCollapse(X, W, ℓ) (Alg. 1): iterations ("layers") of directional parallel collapse.
// Each iteration fixes L = closure of Border(X) once, then for each (axis, orientation,
// dimension) step removes, all at once, the free pairs (f, g) of the current X with that
// direction, orientation and dim f, f in L and g not protected. Border(X) is the f of every
// free pair, whether its g is in W or not (the paper's border faces contain a free face), so
// the free pairs of W stay on the candidate list while they are free. Linear time: a
// candidate list holds the faces whose coface count may have dropped to one; nothing is
// rescanned.
//
// A Policy plugs in what the runs differ by:
//   bool may_not_remove(uint32_t g) const           beyond the cell's protect bit (W)
//   void begin_iteration(CellGrid&, uint32_t k)      serial, before the iteration's border scan
//   void removed(uint32_t f, uint32_t g, uint32_t k) just before the pair goes (concurrently
//                                                    for distinct pairs of one step)
//   void became_facet(uint32_t h, uint32_t k, int thread)  h lost its last coface in
//                                                    iteration k (may repeat for one h)
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "skeleton/complex.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

inline constexpr uint32_t k_unbounded_layers = 0xFFFFFFFFu;
// The (axis, orientation, dimension) steps of one iteration: x, y, z; negative orientation
// first (c_f - c_g < 0); dim f = 3, 2, 1.
inline constexpr int k_step_count = 18;

inline int step_index(int axis, int orientation, int f_dimension) {
    return axis * 6 + orientation * 3 + (3 - f_dimension);
}

struct FreePair {
    uint32_t g;
    uint32_t f;
};

struct CollapseReport {
    uint32_t iterations = 0;  // iterations that removed something
    uint64_t pairs = 0;       // pairs removed
};

// The policy of a run that only obeys the protect bits.
struct PlainPolicy {
    bool may_not_remove(uint32_t) const { return false; }
    void begin_iteration(CellGrid&, uint32_t) {}
    void removed(uint32_t, uint32_t, uint32_t) {}
    void became_facet(uint32_t, uint32_t, int) {}
};

template <class Policy>
class DirCollapse {
public:
    // Steps with at least parallel_min pairs are split among the pool's threads.
    DirCollapse(CellGrid& grid, Policy& policy, WorkerPool& pool, size_t parallel_min = 4096)
        : m_grid(grid),
          m_policy(policy),
          m_pool(pool),
          m_parallel_min(std::max<size_t>(parallel_min, 2)) {
        const size_t threads = static_cast<size_t>(pool.size());
        m_next.resize(threads), m_border.resize(threads);
        for (auto& bucket : m_buckets) bucket.resize(threads);
    }

    // Whether X is the closure of its cubes (as Φ(V)⁻ is, with any W): then only squares can
    // be free at the start. Set false for other complexes.
    void assume_pure(bool pure) { m_pure = pure; }

    // Runs at most max_layers iterations; the grid is collapsed in place.
    CollapseReport run(uint32_t max_layers) {
        CollapseReport report;
        seed_candidates();
        for (uint32_t k = 1; k <= max_layers; ++k) {
            m_policy.begin_iteration(m_grid, k);
            if (scan_candidates() == 0) break;
            set_border(true);
            uint64_t removed = 0;
            for (int step = 0; step < k_step_count; ++step) removed += run_step(step, k);
            set_border(false);
            // Safety net: an iteration with free pairs always removes some.
            if (removed == 0) break;
            report.iterations = k, report.pairs += removed;
        }
        clear_queue();
        return report;
    }

private:
    static constexpr uint32_t k_invalid = 0xFFFFFFFFu;

    // Whether g, present, is outside W: the protect bits and the policy's.
    bool removable(uint32_t g, uint8_t s) const {
        return !(s & cell::protect) && !m_policy.may_not_remove(g);
    }

    // The free pairs of X (of W too) start on the candidate list. In Φ(V)⁻ (pure: every cell
    // is a face of a cube) only squares can be free at first: an edge has two squares of any
    // cube around it, a vertex three edges. And a square is there when a cube on either side
    // is, free when just one is: so the cubes alone tell, each against its three lower
    // neighbours (those of the padding's first plane, absent, need no look).
    void seed_candidates() {
        if (!m_pure) {
            m_grid.for_each_present(m_pool, [&](int thread, uint32_t i) {
                int slot;
                if (m_grid.present_cofaces(i, &slot) == 1) push_next(thread, i, slot);
            });
            return;
        }
        const uint8_t* state = m_grid.data();
        const size_t first_block = static_cast<size_t>(m_grid.block_stride(2)) / 8;
        const size_t blocks = m_grid.cell_count() / 8 - first_block;
        const std::array<uint32_t, 3> strides = {static_cast<uint32_t>(m_grid.block_stride(0)),
                                                 static_cast<uint32_t>(m_grid.block_stride(1)),
                                                 static_cast<uint32_t>(m_grid.block_stride(2))};
        m_pool.for_chunks(blocks, 1 << 12, [&](int thread, size_t begin, size_t end) {
            std::vector<FreePair>& pairs = m_next[thread];
            for (size_t b = first_block + begin; b < first_block + end; ++b) {
                const uint32_t cube = static_cast<uint32_t>(8 * b + 7);
                const uint8_t here = state[cube] & cell::present;
                for (int axis = 0; axis < 3; ++axis) {
                    const uint32_t other = cube - strides[axis];
                    if (here == (state[other] & cell::present)) continue;
                    pairs.push_back({cube & ~(uint32_t{1} << axis), here ? cube : other});
                }
            }
        });
    }

    void push_next(int thread, uint32_t g, int slot) {
        const CellNeighbours& table = m_grid.neighbours_of(g);
        m_next[thread].push_back({g, static_cast<uint32_t>(g + table.cofaces[slot])});
    }

    // The step of a pair: its axis is the coordinate odd in f and even in g, and f lies after
    // g in the grid exactly when c_f > c_g along it.
    int step_of_pair(const FreePair& p) const {
        const int axis =
            std::countr_zero(static_cast<unsigned>(CellGrid::type(p.f) ^ CellGrid::type(p.g)));
        return step_index(axis, p.f > p.g ? 1 : 0, CellGrid::dimension(p.f));
    }

    // The iteration's free pairs: a candidate pair is still free when both its cells are
    // present (cofaces only ever go); their f into Border, those with g outside W into the
    // buckets of their steps, those of W back on the list for the next iteration. Returns the
    // number of pairs outside W.
    size_t scan_candidates() {
        gather_lists(m_next, m_work_pairs);
        std::array<size_t, 64> removable_pairs{};
        m_pool.for_chunks(
            m_work_pairs.size(), m_parallel_min, [&](int thread, size_t begin, size_t end) {
                size_t found = 0;  // stored once: the threads' counts share a cache line
                for (size_t n = begin; n < end; ++n) {
                    const FreePair p = m_work_pairs[n];
                    const uint8_t s = m_grid.load(p.g);
                    if (!(s & cell::present) || !(m_grid.load(p.f) & cell::present)) {
                        m_grid.atomic(p.g).store(s & ~cell::queued, std::memory_order_relaxed);
                        continue;
                    }
                    m_border[thread].push_back(p.f);
                    if (!removable(p.g, s)) {
                        m_next[thread].push_back(p);  // free again next iteration
                        continue;
                    }
                    m_grid.atomic(p.g).store(s & ~cell::queued, std::memory_order_relaxed);
                    m_buckets[step_of_pair(p)][thread].push_back(p);
                    ++found;
                }
                removable_pairs[thread] = found;
            });
        size_t pairs = 0;
        for (size_t count : removable_pairs) pairs += count;
        return pairs;
    }

    // Sets (or clears) the border bit of every f found by the scan.
    void set_border(bool on) {
        size_t total = 0;
        for (size_t t = 0; t < m_border.size(); ++t) total += m_border[t].size();
        auto mark = [&](int thread) {
            for (uint32_t f : m_border[thread]) {
                const uint8_t s = m_grid.load(f);
                m_grid.atomic(f).store(on ? (s | cell::border) : (s & ~cell::border),
                                       std::memory_order_relaxed);
            }
            if (!on) m_border[thread].clear();
        };
        if (total >= m_parallel_min)
            m_pool.run_all(mark);
        else
            for (int t = 0; t < m_pool.size(); ++t) mark(t);
    }

    // f in L = closure of Border: f or a cell containing f is a border cell. The grid's
    // states are passed in: a byte store may alias the grid's own pointer, which the compiler
    // would then load again for every cell.
    bool in_l(uint8_t* state, uint32_t f) const {
        auto border = [state](int64_t i) {
            return std::atomic_ref<uint8_t>(state[i]).load(std::memory_order_relaxed) &
                   cell::border;
        };
        if (border(f)) return true;
        const CellNeighbours& table = m_grid.neighbours_of(f);
        for (int n = 0; n < table.star_count; ++n)
            if (border(f + table.star[n])) return true;
        return false;
    }

    // Marks h as queued; true when this call set the mark (the one that pushes h).
    static bool try_queue(uint8_t* state, uint32_t h, bool concurrent) {
        if (concurrent)
            return !(std::atomic_ref<uint8_t>(state[h]).fetch_or(cell::queued,
                                                                 std::memory_order_relaxed) &
                     cell::queued);
        if (state[h] & cell::queued) return false;
        state[h] |= cell::queued;
        return true;
    }

    // One (axis, orientation, dimension) step: remove the step's pairs that are still free,
    // then look at the faces of what went for newly free pairs.
    uint64_t run_step(int step, uint32_t k) {
        gather_lists(m_buckets[step], m_work_pairs);
        if (m_work_pairs.empty()) return 0;
        const bool concurrent = m_work_pairs.size() >= m_parallel_min && m_pool.size() > 1;
        const int f_dimension = 3 - step % 3;
        const size_t min_parallel = concurrent ? 0 : m_work_pairs.size() + 1;
        // Phase 1: a pair whose f is still present is still free (cofaces only go away); g is
        // off the candidate list either way.
        std::array<uint64_t, 64> removed{};
        m_pool.for_chunks(m_work_pairs.size(), min_parallel,
                          [&](int thread, size_t begin, size_t end) {
                              // Stored once, as in scan_candidates.
                              removed[thread] = remove_pairs(begin, end, k);
                          });
        // Phase 2: faces of removed cells whose coface count dropped to one are new candidates.
        m_pool.for_chunks(m_work_pairs.size(), min_parallel,
                          [&](int thread, size_t begin, size_t end) {
                              switch (f_dimension) {
                                  case 3:
                                      visit_pairs<3>(begin, end, step, k, thread, concurrent);
                                      break;
                                  case 2:
                                      visit_pairs<2>(begin, end, step, k, thread, concurrent);
                                      break;
                                  default:
                                      visit_pairs<1>(begin, end, step, k, thread, concurrent);
                                      break;
                              }
                          });
        uint64_t total = 0;
        for (uint64_t r : removed) total += r;
        return total;
    }

    // Phase 1 for the work pairs [begin, end): those still free go (their f is marked
    // k_invalid otherwise). Returns how many went. The pointers are held in locals: a byte
    // store may alias the members they come from.
    uint64_t remove_pairs(size_t begin, size_t end, uint32_t k) {
        uint8_t* const state = m_grid.data();
        FreePair* const pairs = m_work_pairs.data();
        uint64_t count = 0;
        for (size_t n = begin; n < end; ++n) {
            const FreePair p = pairs[n];
            std::atomic_ref<uint8_t> g(state[p.g]), f(state[p.f]);
            const uint8_t g_state = g.load(std::memory_order_relaxed) & ~cell::queued;
            const uint8_t f_state = f.load(std::memory_order_relaxed);
            if (!(f_state & cell::present)) {
                g.store(g_state, std::memory_order_relaxed);
                pairs[n].f = k_invalid;
                continue;
            }
            m_policy.removed(p.f, p.g, k);
            f.store(f_state & ~cell::present, std::memory_order_relaxed);
            g.store(g_state & ~cell::present, std::memory_order_relaxed);
            ++count;
        }
        return count;
    }

    // What the face visits of one step share; the state pointer and the strides are held
    // here, not read through the grid: a byte store may alias the grid's members.
    struct StepVisit {
        uint8_t* state;
        int64_t y_stride;
        int64_t z_stride;
        int step;
        uint32_t k;
        int thread;
        bool concurrent;
    };

    // Phase 2 for the work pairs [begin, end), whose f have dimension D: the faces of each
    // removed f and g.
    template <int D>
    void visit_pairs(size_t begin, size_t end, int step, uint32_t k, int thread, bool concurrent) {
        const StepVisit visit{
            m_grid.data(), m_grid.block_stride(1), m_grid.block_stride(2), step, k, thread,
            concurrent};
        const FreePair* const pairs = m_work_pairs.data();
        for (size_t n = begin; n < end; ++n) {
            const FreePair p = pairs[n];
            if (p.f == k_invalid) continue;
            visit_faces<D>(p.f, p.g, visit);
            if constexpr (D > 1) visit_faces<D - 1>(p.g, k_invalid, visit);
        }
    }

    // The three cell types of dimension 1 or 2 (i = 0, 1, 2): one odd axis, or one even.
    static constexpr int type_of_dimension(int dimension, int i) {
        return dimension == 1 ? 1 << i : 7 ^ (1 << i);
    }

    // visit_faces_of for a removed cell of dimension D, by its type.
    template <int D>
    [[gnu::always_inline]] void visit_faces(uint32_t cell, uint32_t gone, StepVisit v) {
        if constexpr (D == 3) {
            visit_faces_of<7>(cell, gone, v);
        } else {
            switch (CellGrid::type(cell)) {
                case type_of_dimension(D, 0):
                    visit_faces_of<type_of_dimension(D, 0)>(cell, gone, v);
                    break;
                case type_of_dimension(D, 1):
                    visit_faces_of<type_of_dimension(D, 1)>(cell, gone, v);
                    break;
                default:
                    visit_faces_of<type_of_dimension(D, 2)>(cell, gone, v);
                    break;
            }
        }
    }

    // The faces h of a removed cell of this type (2D of them, D its dimension, each with
    // 2(4 - D) cofaces, one of them the removed cell) but `gone`, the face removed with it: a
    // face left with one coface is a new candidate pair, with none a new facet. Every other
    // face is present, X being a complex (closed under faces) before and after each step.
    // Inlined: as a call, its register saves and restores were a tenth of the dates run's
    // instructions.
    template <int Type>
    [[gnu::always_inline]] void visit_faces_of(uint32_t cell, uint32_t gone, StepVisit v) {
        static constexpr FaceShape<Type> shape = face_shape<Type>();
        // Captured by value: a local whose address escapes is read from memory again after
        // every store.
        uint8_t* const state = v.state;
        auto at = [cell, y = v.y_stride, z = v.z_stride](CellOffset o) {
            return static_cast<int64_t>(cell) + o.constant + o.y * y + o.z * z;
        };
        auto present = [state, at](CellOffset o) {
            return std::atomic_ref<uint8_t>(state[at(o)]).load(std::memory_order_relaxed) &
                   cell::present;
        };
#pragma GCC unroll 6
        for (int n = 0; n < shape.face_count; ++n) {
            const uint32_t h = static_cast<uint32_t>(at(shape.faces[n]));
            if (h == gone) continue;
            // Count the present cofaces but the removed cell without branches (the loop is
            // unrolled: a constant count of loads beats early exits that the branch predictor
            // cannot guess).
            int count = 0;
#pragma GCC unroll 5
            for (int c = 0; c < shape.sibling_count; ++c) count += present(shape.siblings[n][c]);
            if (count == 0) m_policy.became_facet(h, v.k, v.thread);
            if (count != 1 || !try_queue(state, h, v.concurrent)) continue;
            // Freed within the iteration: it goes now, in a later step, if f is in L (unless f
            // goes first, leaving h a facet); else it is a candidate for the next iteration.
            // Its last coface is the one sibling counted present (phase 1 is over: no cell
            // goes while the faces are visited), found only now, once per freed face; the
            // pair's step is that sibling's direction from h.
            int c = 0;
            while (c < shape.sibling_count - 1 && !present(shape.siblings[n][c])) ++c;
            const FreePair pair{h, static_cast<uint32_t>(at(shape.siblings[n][c]))};
            const uint8_t s = std::atomic_ref<uint8_t>(state[h]).load(std::memory_order_relaxed);
            const uint8_t direction = shape.directions[n][c];
            const int h_step = step_index(direction >> 1, direction & 1, shape.dimension);
            if (h_step > v.step && removable(h, s) && in_l(state, pair.f))
                m_buckets[h_step][v.thread].push_back(pair);
            else
                m_next[v.thread].push_back(pair);
        }
    }

    // Clears the queued marks left on the candidate list when the run stops early, and the
    // Border list of a last scan that found only pairs of W.
    void clear_queue() {
        for (size_t t = 0; t < m_next.size(); ++t) {
            m_border[t].clear();
            for (const FreePair& p : m_next[t])
                m_grid.data()[p.g] &= static_cast<uint8_t>(~cell::queued);
            m_next[t].clear();
        }
    }

    CellGrid& m_grid;
    Policy& m_policy;
    WorkerPool& m_pool;
    size_t m_parallel_min;
    bool m_pure = true;
    PerThread<std::vector<FreePair>> m_next;    // candidate pairs for the next scan
    PerThread<std::vector<uint32_t>> m_border;  // Border(X) of this iteration
    std::array<PerThread<std::vector<FreePair>>, k_step_count> m_buckets;  // per step
    std::vector<FreePair> m_work_pairs;
};

// ParDirCollapse with the protect bits as W; pure: X is the closure of its cubes.
inline CollapseReport par_dir_collapse(CellGrid& grid, uint32_t max_layers, WorkerPool& pool,
                                       bool pure = true) {
    PlainPolicy policy;
    DirCollapse<PlainPolicy> collapse(grid, policy, pool);
    collapse.assume_pure(pure);
    return collapse.run(max_layers);
}

}  // namespace vkskel::skeleton
