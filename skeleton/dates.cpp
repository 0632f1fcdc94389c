#include "skeleton/dates.h"

#include <algorithm>
#include <string>

#include "skeleton/error.h"

namespace vkskel::skeleton {

namespace {

// The full passes over the cells, a block of 8 at a time (the grid has whole blocks): loops of
// a constant count over unaliased arrays, which GCC vectorizes at -O2. Date is the map's
// width; `never` its ∞.

// never for the cells of X, 0 for the others (padding included), in blocks [first, last).
template <class Date>
void write_cells_of_x(const uint8_t* __restrict state, Date* __restrict death, Date never,
                      size_t first, size_t last) {
    for (size_t block = first; block < last; ++block)
        for (size_t i = 8 * block; i < 8 * block + 8; ++i)
            death[i] = (state[i] & cell::present) ? never : Date(k_not_in_x);
}

// Present when a cell dies after `iterations` (∞ is above any count; not in X is 0).
template <class Date>
void write_survivors(const Date* __restrict death, uint8_t* __restrict state, uint32_t iterations,
                     size_t first, size_t last) {
    for (size_t block = first; block < last; ++block)
        for (size_t i = 8 * block; i < 8 * block + 8; ++i)
            state[i] = death[i] > iterations ? cell::present : 0;
}

// Runs fn(first, last) on ranges of the grid's blocks, split among the pool's threads.
template <class Fn>
void for_block_ranges(const CellGrid& grid, WorkerPool& pool, Fn&& fn) {
    pool.for_chunks(grid.cell_count() / 8, 1 << 17,
                    [&](int, size_t begin, size_t end) { fn(begin, end); });
}

}  // namespace

void DeathMap::make_room_for(uint32_t date) {
    // Dates are 16 bit with ∞ as the top value.
    if (date >= k_never) {
        throw SkeletonError(SkeletonError::Kind::too_large,
                            "the collapse needs more than " + std::to_string(k_never - 1) +
                                " iterations: the grid is too large");
    }
    if (wide() || date < k_narrow_never) return;
    m_wide = Buffer<uint16_t>(m_narrow.size());
    for (size_t i = 0; i < m_narrow.size(); ++i) m_wide[i] = from_narrow(m_narrow[i]);
    m_narrow.reset();
}

void DeathMap::mark_cells_of_x(const CellGrid& grid, WorkerPool& pool) {
    for_block_ranges(grid, pool, [&](size_t first, size_t last) {
        if (wide())
            write_cells_of_x(grid.data(), m_wide.data(), k_never, first, last);
        else
            write_cells_of_x(grid.data(), m_narrow.data(), k_narrow_never, first, last);
    });
}

void DeathMap::mark_survivors(CellGrid& grid, uint32_t iterations, WorkerPool& pool) const {
    // One byte's dates are below 255 and ∞ is 255: a count past 254 compares as 254.
    if (!wide()) iterations = std::min<uint32_t>(iterations, k_narrow_never - 1);
    for_block_ranges(grid, pool, [&](size_t first, size_t last) {
        if (wide())
            write_survivors(m_wide.data(), grid.data(), iterations, first, last);
        else
            write_survivors(m_narrow.data(), grid.data(), iterations, first, last);
    });
}

DeathMap compute_dates(CellGrid& grid, WorkerPool& pool) {
    DeathMap map(grid.cell_count());
    map.mark_cells_of_x(grid, pool);
    DatesPolicy policy(map);
    map.iterations =
        DirCollapse<DatesPolicy>(grid, policy, pool).run(k_unbounded_layers).iterations;
    return map;
}

void restore_from_dates(CellGrid& grid, const DeathMap& dates, uint32_t iterations,
                        WorkerPool& pool) {
    dates.mark_survivors(grid, iterations, pool);
}

}  // namespace vkskel::skeleton
