#pragma once
// Birth, death and lifespan of every face (Defs. 9-11), from one run of
// ParDirCollapse(X, ∅, ∞): Death(f) is the 1-based iteration that removes f, Birth(f) the
// first iteration boundary at which f is a facet, which is the latest death among f's
// cofaces (0 when it has none; equal to Death(f) when f goes before it is ever a facet).
#include <cstdint>

#include "skeleton/buffer.h"
#include "skeleton/collapse.h"
#include "skeleton/complex.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

inline constexpr uint16_t k_never = 0xFFFF;  // a date of ∞ (never removed)
inline constexpr uint16_t k_not_in_x = 0;    // the death "date" of a cell not in X

// The death date of every cell, in one byte a cell while the dates fit (below 255; ∞ is 255),
// then in two: make_room_for widens the map at the first date that one byte cannot hold, so
// most grids take half the memory and the collapse writes half the cache lines.
class DeathMap {
public:
    DeathMap() = default;
    // Cells' dates are undefined until set.
    explicit DeathMap(size_t cells) : m_narrow(cells) {}

    uint16_t death(uint32_t cell) const {
        return wide() ? m_wide[cell] : from_narrow(m_narrow[cell]);
    }
    bool in_x(uint32_t cell) const { return death(cell) != k_not_in_x; }
    // The latest death among the cofaces of cell (k_never when one is never removed).
    uint16_t birth(const CellGrid& grid, uint32_t cell) const {
        const CellNeighbours& table = grid.neighbours_of(cell);
        return wide() ? latest(m_wide.data(), cell, table, table.coface_count)
                      : from_narrow(latest(m_narrow.data(), cell, table, table.coface_count));
    }
    // The same for a cell of known dimension: its 2 (3 - Dimension) cofaces, unrolled.
    template <int Dimension>
    uint16_t birth(const CellGrid& grid, uint32_t cell) const;
    // Death - Birth, or k_never when the cell is never removed.
    uint16_t lifespan(const CellGrid& grid, uint32_t cell) const {
        const uint16_t d = death(cell);
        return d == k_never ? k_never : static_cast<uint16_t>(d - birth(grid, cell));
    }

    // Writes dates: a date below the last make_room_for's, or 0 or k_never (which one byte
    // holds as 255). Valid until the next make_room_for; the collapse keeps one, so that its
    // hot path does not look up the width.
    struct Writer {
        uint8_t* narrow;  // null when the map is wide
        uint16_t* wide;
        void set(uint32_t cell, uint16_t date) const {
            if (narrow)
                narrow[cell] = static_cast<uint8_t>(date);
            else
                wide[cell] = date;
        }
    };
    Writer writer() {
        return wide() ? Writer{nullptr, m_wide.data()} : Writer{m_narrow.data(), nullptr};
    }
    void set(uint32_t cell, uint16_t date) { writer().set(cell, date); }
    // Readies the map for dates up to `date`: widens it when one byte cannot hold that; throws
    // a SkeletonError (too_large) when date is k_never or more.
    void make_room_for(uint32_t date);
    bool wide() const { return !m_wide.empty(); }

    // k_never for the cells of X, 0 for the others (the grid's padding included).
    void mark_cells_of_x(const CellGrid& grid, WorkerPool& pool);
    // Makes each cell of grid present when it dies after `iterations`, and clears every other
    // bit.
    void mark_survivors(CellGrid& grid, uint32_t iterations, WorkerPool& pool) const;

    uint32_t iterations = 0;  // iterations of the unconstrained run
    void release() { m_narrow.reset(), m_wide.reset(); }

private:
    static constexpr uint8_t k_narrow_never = 0xFF;
    static uint16_t from_narrow(uint8_t date) { return date == k_narrow_never ? k_never : date; }
    // The latest date among the first `count` cofaces of cell.
    template <class Date>
    static Date latest(const Date* dates, uint32_t cell, const CellNeighbours& table, int count);

    Buffer<uint8_t> m_narrow;
    Buffer<uint16_t> m_wide;  // empty while the dates fit one byte
};

template <class Date>
Date DeathMap::latest(const Date* dates, uint32_t cell, const CellNeighbours& table, int count) {
    Date result = 0;
#pragma GCC unroll 6
    for (int n = 0; n < count; ++n) {
        const Date d = dates[cell + table.cofaces[n]];
        result = d > result ? d : result;
    }
    return result;
}

template <int Dimension>
uint16_t DeathMap::birth(const CellGrid& grid, uint32_t cell) const {
    constexpr int cofaces = 2 * (3 - Dimension);
    const CellNeighbours& table = grid.neighbours_of(cell);
    return wide() ? latest(m_wide.data(), cell, table, cofaces)
                  : from_narrow(latest(m_narrow.data(), cell, table, cofaces));
}

// The policy of the unconstrained run: records each removed pair's date.
class DatesPolicy {
public:
    explicit DatesPolicy(DeathMap& map) : m_map(map), m_writer(map.writer()) {}
    bool may_not_remove(uint32_t) const { return false; }
    void begin_iteration(CellGrid&, uint32_t k) {
        m_map.make_room_for(k);
        m_writer = m_map.writer();
    }
    void removed(uint32_t f, uint32_t g, uint32_t k) {
        m_writer.set(f, static_cast<uint16_t>(k)), m_writer.set(g, static_cast<uint16_t>(k));
    }
    void became_facet(uint32_t, uint32_t, int) {}

private:
    DeathMap& m_map;
    DeathMap::Writer m_writer;
};

// Runs ParDirCollapse(X, ∅, ∞) on grid (which is left collapsed) and returns every date.
DeathMap compute_dates(CellGrid& grid, WorkerPool& pool);

// Puts grid in the state of the unconstrained run after `iterations` of its iterations (0: X
// itself): a cell is present when it dies later. Every other bit is cleared.
void restore_from_dates(CellGrid& grid, const DeathMap& dates, uint32_t iterations,
                        WorkerPool& pool);

}  // namespace vkskel::skeleton
