#pragma once
// LOC₁ and the curvilinear skeleton (sect. 4.3, Alg. 2): the edges worth keeping, by their
// lifespan against their decenterness, become W (with their end vertices), and
// ParDirCollapse(X, W, ∞) thins X to a complex with no cube and the homotopy type of X.
#include <cstdint>
#include <vector>

#include "skeleton/collapse.h"
#include "skeleton/complex.h"
#include "skeleton/dates.h"
#include "skeleton/distance.h"

namespace vkskel::skeleton {

enum class Loc1Rule {
    birth,             // Lifespan(e) > Decenter(e) + Birth(e) (the authors' rule, default)
    max_over_squares,  // Lifespan(e) > Decenter(e) + max over squares s ∋ e of Lifespan(s)
};

// The LOC₁ edges of X, sorted, from the dates run (grid: X's cell types; its presence bits
// are not read). Only the edges that pass on their lifespan need a decenterness, so maps may
// come without Ω: it is then probed at those edges (OpeningProbe), up to probe_budget visits
// per voxel of the grid in all, and computed whole if that does not suffice.
std::vector<uint32_t> loc1_edges(const CellGrid& grid, const DeathMap& dates,
                                 const DistanceMaps& maps, Loc1Rule rule, WorkerPool& pool,
                                 double probe_budget = 1.0);

// The first iteration of the unconstrained run that removes a cell of W = the edges with
// their vertices (a vertex goes no earlier than its edges, so the edges' deaths tell);
// k_unbounded_layers when none is ever removed (1 for an edge not in X). Before it,
// ParDirCollapse(X, W, ·) and ParDirCollapse(X, ∅, ·) remove the same pairs: Border and L do not
// depend on W, and no pair of any G has its g in W, since each of them dies then.
uint32_t first_w_removal(const DeathMap& dates, const std::vector<uint32_t>& edges);

// Alg. 2: ParDirCollapse(X, W, ∞) with W = the edges and their vertices. grid is X's grid
// after the dates run. With shortcut, the run starts from the unconstrained run's state after
// first_w_removal - 1 iterations (the same pairs would go until then); without, from X. The
// report's iterations are the whole run's either way; its pairs, those after the start.
CollapseReport thin_to_curves(CellGrid& grid, const DeathMap& dates,
                              const std::vector<uint32_t>& edges, WorkerPool& pool,
                              bool shortcut = true);

// The online mode: one run that protects an edge as soon as its lifespan so far passes the
// LOC₁ threshold (the threshold uses the current date instead of the final death).
CollapseReport thin_online(CellGrid& grid, const DistanceMaps& maps, Loc1Rule rule,
                           WorkerPool& pool, uint64_t* protected_edges);

}  // namespace vkskel::skeleton
