#include "skeleton/distance.h"

#include <algorithm>

namespace vkskel::skeleton {

namespace {

constexpr int k_far = 0xFFFF;

// One line of the 1D min-plus pass, forward then backward, with 0 beyond both ends.
template <class At>
void relax_line(int n, At&& at) {
    int previous = 0;
    for (int i = 0; i < n; ++i) {
        uint16_t& v = at(i);
        previous = std::min<int>(v, previous + 1);
        v = static_cast<uint16_t>(previous);
    }
    previous = 0;
    for (int i = n - 1; i >= 0; --i) {
        uint16_t& v = at(i);
        previous = std::min<int>(v, previous + 1);
        v = static_cast<uint16_t>(previous);
    }
}

}  // namespace

std::vector<uint16_t> distance_map(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool) {
    const size_t nx = static_cast<size_t>(dims.x), ny = static_cast<size_t>(dims.y);
    const size_t plane = nx * ny;
    std::vector<uint16_t> d(void_mask.size());
    // x lines, plane by plane (0 off the void, "far" on it).
    pool.for_chunks(static_cast<size_t>(dims.z), 2, [&](int, size_t begin, size_t end) {
        for (size_t z = begin; z < end; ++z) {
            for (size_t y = 0; y < ny; ++y) {
                const size_t row = (y + ny * z) * nx;
                for (size_t x = 0; x < nx; ++x) d[row + x] = void_mask[row + x] ? k_far : 0;
                relax_line(dims.x,
                           [&](int x) -> uint16_t& { return d[row + static_cast<size_t>(x)]; });
            }
        }
    });
    // y lines, plane by plane.
    pool.for_chunks(static_cast<size_t>(dims.z), 2, [&](int, size_t begin, size_t end) {
        for (size_t z = begin; z < end; ++z) {
            for (size_t x = 0; x < nx; ++x) {
                relax_line(dims.y, [&](int y) -> uint16_t& {
                    return d[x + nx * static_cast<size_t>(y) + plane * z];
                });
            }
        }
    });
    // z lines, by y rows.
    pool.for_chunks(ny, 2, [&](int, size_t begin, size_t end) {
        for (size_t y = begin; y < end; ++y) {
            for (size_t x = 0; x < nx; ++x) {
                relax_line(dims.z, [&](int z) -> uint16_t& {
                    return d[x + nx * y + plane * static_cast<size_t>(z)];
                });
            }
        }
    });
    return d;
}

std::vector<uint16_t> opening_map(glm::ivec3 dims, const std::vector<uint16_t>& distance) {
    const int64_t sx = 1, sy = dims.x, sz = static_cast<int64_t>(dims.x) * dims.y;
    const int64_t steps[6] = {-sx, sx, -sy, sy, -sz, sz};
    // Ball centres, bucketed by radius: voxels with no 6-neighbour at D + 1.
    uint16_t max_radius = 0;
    for (uint16_t v : distance) max_radius = std::max(max_radius, v);
    std::vector<std::vector<uint32_t>> centres(static_cast<size_t>(max_radius) + 1);
    for (int z = 0; z < dims.z; ++z) {
        for (int y = 0; y < dims.y; ++y) {
            for (int x = 0; x < dims.x; ++x) {
                const int64_t i = x + sy * y + sz * z;
                const int r = distance[i];
                if (r == 0) continue;
                // Every 6-neighbour of a void voxel with D > 1 is inside the grid.
                bool inside_other = false;
                if (r > 1) {
                    for (int64_t s : steps) inside_other = inside_other || distance[i + s] == r + 1;
                } else {
                    const int c[3] = {x, y, z};
                    for (int a = 0; a < 6; ++a) {
                        const int axis = a / 2, v = c[axis] + (a & 1 ? 1 : -1);
                        if (v >= 0 && v < dims[axis])
                            inside_other = inside_other || distance[i + steps[a]] == r + 1;
                    }
                }
                if (!inside_other) centres[r].push_back(static_cast<uint32_t>(i));
            }
        }
    }
    // Per voxel, Ω in the high half and 1 + the best remaining reach seen (0: never reached) in
    // the low half: one load per neighbour.
    std::vector<uint32_t> state(distance.size(), 0);
    std::vector<uint32_t> frontier, next;
    for (int radius = max_radius; radius >= 1; --radius) {
        const uint32_t here = static_cast<uint32_t>(radius) << 16;
        // Seed the centres of this radius with reach radius - 1.
        frontier.clear();
        for (uint32_t c : centres[radius]) {
            if ((state[c] & 0xFFFF) >= static_cast<uint32_t>(radius)) continue;
            state[c] = (state[c] ? state[c] & 0xFFFF0000u : here) | static_cast<uint32_t>(radius);
            frontier.push_back(c);
        }
        // BFS layer by layer, the reach dropping by one per layer; balls stay in the grid.
        for (uint32_t r = static_cast<uint32_t>(radius) - 1; r > 0 && !frontier.empty(); --r) {
            next.clear();
            for (uint32_t v : frontier) {
                for (int64_t s : steps) {
                    const uint32_t w = static_cast<uint32_t>(v + s);
                    const uint32_t old = state[w];
                    if ((old & 0xFFFF) >= r) continue;
                    state[w] = (old ? old & 0xFFFF0000u : here) | r;
                    next.push_back(w);
                }
            }
            frontier.swap(next);
        }
    }
    std::vector<uint16_t> omega(distance.size());
    for (size_t i = 0; i < omega.size(); ++i) omega[i] = static_cast<uint16_t>(state[i] >> 16);
    return omega;
}

uint16_t DistanceMaps::face_max(const std::vector<uint16_t>& map, glm::ivec3 dims, glm::ivec3 k) {
    // Voxels touching coordinate k along each axis: (k-1)/2 and k/2 (one when k is odd).
    uint16_t best = 0;
    for (int z = (k.z - 1) >> 1; z <= k.z >> 1; ++z) {
        if (z < 0 || z >= dims.z) continue;
        for (int y = (k.y - 1) >> 1; y <= k.y >> 1; ++y) {
            if (y < 0 || y >= dims.y) continue;
            for (int x = (k.x - 1) >> 1; x <= k.x >> 1; ++x) {
                if (x < 0 || x >= dims.x) continue;
                const size_t i = static_cast<size_t>(x) +
                                 static_cast<size_t>(dims.x) *
                                     (static_cast<size_t>(y) +
                                      static_cast<size_t>(dims.y) * static_cast<size_t>(z));
                best = std::max(best, map[i]);
            }
        }
    }
    return best;
}

DistanceMaps compute_distance_maps(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool) {
    DistanceMaps maps;
    maps.dims = dims;
    maps.d = distance_map(dims, void_mask, pool);
    maps.omega = opening_map(dims, maps.d);
    return maps;
}

}  // namespace vkskel::skeleton
