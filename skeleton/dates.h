#pragma once
// Birth, death and lifespan of every face (Defs. 9-11), from one run of
// ParDirCollapse(X, ∅, ∞): Death(f) is the 1-based iteration that removes f, Birth(f) the
// first iteration boundary at which f is a facet, which is the latest death among f's
// cofaces (0 when it has none; equal to Death(f) when f goes before it is ever a facet).
#include <cstdint>

#include "skeleton/buffer.h"
#include "skeleton/collapse.h"
#include "skeleton/complex.h"

namespace vkskel::skeleton {

inline constexpr uint16_t k_never = 0xFFFF;  // a date of ∞ (never removed)
inline constexpr uint16_t k_not_in_x = 0;    // the death "date" of a cell not in X

class DeathMap {
public:
    DeathMap() = default;
    explicit DeathMap(size_t cells) : m_death(cells) {}

    uint16_t death(uint32_t cell) const { return m_death[cell]; }
    bool in_x(uint32_t cell) const { return m_death[cell] != k_not_in_x; }
    // The latest death among the cofaces of cell (k_never when one is never removed).
    uint16_t birth(const CellGrid& grid, uint32_t cell) const {
        const CellNeighbours& table = grid.neighbours_of(cell);
        uint16_t latest = 0;
        for (int n = 0; n < table.coface_count; ++n) latest = later(latest, cell, table, n);
        return latest;
    }
    // The same for a cell of known dimension: its 2 (3 - Dimension) cofaces, unrolled.
    template <int Dimension>
    uint16_t birth(const CellGrid& grid, uint32_t cell) const;
    // Death - Birth, or k_never when the cell is never removed.
    uint16_t lifespan(const CellGrid& grid, uint32_t cell) const {
        const uint16_t d = death(cell);
        return d == k_never ? k_never : static_cast<uint16_t>(d - birth(grid, cell));
    }

    uint16_t* data() { return m_death.data(); }
    const uint16_t* data() const { return m_death.data(); }
    void set(uint32_t cell, uint16_t date) { m_death[cell] = date; }
    uint32_t iterations = 0;  // iterations of the unconstrained run
    void release() { m_death.reset(); }

private:
    // The later of `latest` and the death of coface n of cell.
    uint16_t later(uint16_t latest, uint32_t cell, const CellNeighbours& table, int n) const {
        const uint16_t d = m_death[cell + table.cofaces[n]];
        return d > latest ? d : latest;
    }

    Buffer<uint16_t> m_death;
};

template <int Dimension>
uint16_t DeathMap::birth(const CellGrid& grid, uint32_t cell) const {
    const CellNeighbours& table = grid.neighbours_of(cell);
    uint16_t latest = 0;
#pragma GCC unroll 6
    for (int n = 0; n < 2 * (3 - Dimension); ++n) latest = later(latest, cell, table, n);
    return latest;
}

// The policy of the unconstrained run: records each removed pair's date.
class DatesPolicy {
public:
    explicit DatesPolicy(DeathMap& map) : m_map(map) {}
    bool may_not_remove(uint32_t) const { return false; }
    void begin_iteration(CellGrid&, uint32_t k);
    void removed(uint32_t f, uint32_t g, uint32_t k) {
        m_map.set(f, static_cast<uint16_t>(k)), m_map.set(g, static_cast<uint16_t>(k));
    }
    void became_facet(uint32_t, uint32_t, int) {}

private:
    DeathMap& m_map;
};

// Runs ParDirCollapse(X, ∅, ∞) on grid (which is left collapsed) and returns every date.
DeathMap compute_dates(CellGrid& grid, WorkerPool& pool);

// Puts grid in the state of the unconstrained run after `iterations` of its iterations (0: X
// itself): a cell is present when it dies later. Every other bit is cleared.
void restore_from_dates(CellGrid& grid, const DeathMap& dates, uint32_t iterations,
                        WorkerPool& pool);

}  // namespace vkskel::skeleton
