#include "skeleton/dates.h"

#include <string>

#include "skeleton/error.h"

namespace vkskel::skeleton {

namespace {

// The two full passes over the cells, a block of 8 at a time (the grid has whole blocks): loops
// of a constant count over unaliased arrays, which GCC vectorizes at -O2.

// ∞ for the cells of X, 0 for the others (padding included), in blocks [first, last).
void mark_cells_of_x(const uint8_t* __restrict state, uint16_t* __restrict death, size_t first,
                     size_t last) {
    for (size_t block = first; block < last; ++block)
        for (size_t i = 8 * block; i < 8 * block + 8; ++i)
            death[i] = (state[i] & cell::present) ? k_never : k_not_in_x;
}

// Present when a cell dies after `iterations` (k_never is above any count; not in X is 0).
void mark_survivors(const uint16_t* __restrict death, uint8_t* __restrict state,
                    uint32_t iterations, size_t first, size_t last) {
    for (size_t block = first; block < last; ++block)
        for (size_t i = 8 * block; i < 8 * block + 8; ++i)
            state[i] = death[i] > iterations ? cell::present : 0;
}

}  // namespace

void DatesPolicy::begin_iteration(CellGrid&, uint32_t k) {
    // Dates are 16 bit with ∞ as the top value.
    if (k >= k_never) {
        throw SkeletonError(SkeletonError::Kind::too_large,
                            "the collapse needs more than " + std::to_string(k_never - 1) +
                                " iterations: the grid is too large");
    }
}

DeathMap compute_dates(CellGrid& grid, WorkerPool& pool) {
    DeathMap map(grid.cell_count());
    pool.for_chunks(grid.cell_count() / 8, 1 << 17, [&](int, size_t begin, size_t end) {
        mark_cells_of_x(grid.data(), map.data(), begin, end);
    });
    DatesPolicy policy(map);
    map.iterations =
        DirCollapse<DatesPolicy>(grid, policy, pool).run(k_unbounded_layers).iterations;
    return map;
}

void restore_from_dates(CellGrid& grid, const DeathMap& dates, uint32_t iterations,
                        WorkerPool& pool) {
    pool.for_chunks(grid.cell_count() / 8, 1 << 17, [&](int, size_t begin, size_t end) {
        mark_survivors(dates.data(), grid.data(), iterations, begin, end);
    });
}

}  // namespace vkskel::skeleton
