#include "skeleton/dates.h"

#include <string>

#include "skeleton/error.h"

namespace vkskel::skeleton {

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
    // ∞ for the cells of X, 0 for the others (padding included).
    const uint8_t* state = grid.data();
    uint16_t* death = map.data();
    pool.for_chunks(grid.cell_count(), 1 << 20, [&](int, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i)
            death[i] = (state[i] & cell::present) ? k_never : k_not_in_x;
    });
    DatesPolicy policy(map);
    map.iterations =
        DirCollapse<DatesPolicy>(grid, policy, pool).run(k_unbounded_layers).iterations;
    return map;
}

void restore_from_dates(CellGrid& grid, const DeathMap& dates, uint32_t iterations,
                        WorkerPool& pool) {
    uint8_t* state = grid.data();
    const uint16_t* death = dates.data();
    // Present: dies after those iterations (k_never is above any count; not in X is 0).
    pool.for_chunks(grid.cell_count(), 1 << 20, [&](int, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) state[i] = death[i] > iterations ? cell::present : 0;
    });
}

}  // namespace vkskel::skeleton
