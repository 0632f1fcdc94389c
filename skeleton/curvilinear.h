#pragma once
// LOC₁ and the curvilinear skeleton (sect. 4.3, Alg. 2): the edges worth keeping, by their
// lifespan against their decenterness, become W (with their end vertices), and
// ParDirCollapse(X, W, ∞) thins X to a complex with no cube and the homotopy type of X.
#include <cstdint>

#include "skeleton/collapse.h"
#include "skeleton/complex.h"
#include "skeleton/dates.h"
#include "skeleton/distance.h"

namespace vkskel::skeleton {

enum class Loc1Rule {
    birth,             // Lifespan(e) > Decenter(e) + Birth(e) (the authors' rule, default)
    max_over_squares,  // Lifespan(e) > Decenter(e) + max over squares s ∋ e of Lifespan(s)
};

// The LOC₁ test of one edge e of X (Khalimsky coords k).
bool keeps_edge(const CellGrid& grid, const DeathMap& dates, const DistanceMaps& maps,
                uint32_t edge, glm::ivec3 k, Loc1Rule rule);

// Sets the protect bit on every LOC₁ edge and both its vertices (W = LOC₁⁻) in grid, whose
// presence bits must be X. Returns the number of LOC₁ edges.
uint64_t protect_loc1(CellGrid& grid, const DeathMap& dates, const DistanceMaps& maps,
                      Loc1Rule rule, WorkerPool& pool);

// Alg. 2 on grid (X with W set): ParDirCollapse(X, W, ∞).
CollapseReport thin_to_curves(CellGrid& grid, WorkerPool& pool);

// The online mode: one run that protects an edge as soon as its lifespan so far passes the
// LOC₁ threshold (the threshold uses the current date instead of the final death).
CollapseReport thin_online(CellGrid& grid, const DistanceMaps& maps, Loc1Rule rule,
                           WorkerPool& pool, uint64_t* protected_edges);

}  // namespace vkskel::skeleton
