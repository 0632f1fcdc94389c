#pragma once
// Betti numbers of a cubical complex in the grid: b0 = connected components (vertices joined
// by edges), b2 = bounded components of the complement (Alexander duality; absent cubes
// joined through absent squares, the outside of the grid being one), b1 from the Euler
// characteristic χ = V - E + F - C = b0 - b1 + b2.
#include <array>
#include <cstdint>

#include "skeleton/complex.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

struct Betti {
    std::array<int64_t, 3> b{0, 0, 0};
    int64_t euler = 0;
    bool operator==(const Betti&) const = default;
};

int64_t euler_characteristic(const CellGrid& grid, WorkerPool& pool);
int64_t connected_components(const CellGrid& grid);
int64_t complement_components(const CellGrid& grid);  // including the unbounded one
Betti betti_numbers(const CellGrid& grid, WorkerPool& pool);

}  // namespace vkskel::skeleton
