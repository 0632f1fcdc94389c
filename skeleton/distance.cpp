#include "skeleton/distance.h"

#include <algorithm>

namespace vkskel::skeleton {

namespace {

constexpr uint16_t k_far = 0xFFFF;

// One x line of the 1D min-plus pass, forward then backward, with 0 beyond both ends.
void relax_line(uint16_t* line, size_t n) {
    auto relax = [](uint16_t& v, int& previous) {
        previous = std::min<int>(v, previous + 1);
        v = static_cast<uint16_t>(previous);
    };
    int previous = 0;
    for (size_t i = 0; i < n; ++i) relax(line[i], previous);
    previous = 0;
    for (size_t i = n; i-- > 0;) relax(line[i], previous);
}

// The same pass along y or z, a whole row of x at a time so that memory is read in order:
// `count` rows of n values, `stride` apart (values are below k_far after the x pass).
void relax_rows(uint16_t* first, size_t n, size_t count, size_t stride) {
    auto relax = [n](uint16_t* row, const uint16_t* previous) {
        for (size_t x = 0; x < n; ++x)
            row[x] = std::min<uint16_t>(row[x], static_cast<uint16_t>(previous[x] + 1));
    };
    auto clamp_to_one = [n](uint16_t* row) {
        for (size_t x = 0; x < n; ++x) row[x] = std::min<uint16_t>(row[x], 1);
    };
    clamp_to_one(first);
    for (size_t i = 1; i < count; ++i) relax(first + i * stride, first + (i - 1) * stride);
    clamp_to_one(first + (count - 1) * stride);
    for (size_t i = count - 1; i-- > 0;) relax(first + i * stride, first + (i + 1) * stride);
}

// Calls fn(index) for the grid's voxels that contain the face at Khalimsky coords k: along each
// axis (k - 1) / 2 and k / 2 (one voxel when k is odd), within the grid.
template <class Fn>
void for_each_voxel_of_face(glm::ivec3 dims, glm::ivec3 k, Fn&& fn) {
    const glm::ivec3 lo = glm::max((k - 1) >> 1, glm::ivec3(0)), hi = glm::min(k >> 1, dims - 1);
    for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x)
                fn(static_cast<uint32_t>(x + dims.x * (y + static_cast<int64_t>(dims.y) * z)));
}

// Ball centres, bucketed by radius: voxels with no 6-neighbour at D + 1 (whose ball is not
// inside a neighbour's).
std::vector<std::vector<uint32_t>> ball_centres(glm::ivec3 dims,
                                                const std::vector<uint16_t>& distance) {
    const int64_t sy = dims.x, sz = static_cast<int64_t>(dims.x) * dims.y;
    const int64_t steps[6] = {-1, 1, -sy, sy, -sz, sz};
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
    return centres;
}

// Paints Ω ball by ball, largest radius first. Reach holds per voxel 1 + the best remaining
// reach seen (0: never reached); it must hold the largest radius. The BFS reads only it, so a
// narrow type keeps its working set small.
template <class Reach>
std::vector<uint16_t> paint_balls(glm::ivec3 dims,
                                  const std::vector<std::vector<uint32_t>>& centres) {
    const int64_t sy = dims.x, sz = static_cast<int64_t>(dims.x) * dims.y;
    const int64_t steps[6] = {-1, 1, -sy, sy, -sz, sz};
    const size_t voxels = static_cast<size_t>(sz) * static_cast<size_t>(dims.z);
    std::vector<Reach> reach(voxels, 0);
    std::vector<uint16_t> omega(voxels, 0);
    std::vector<uint32_t> frontier, next;
    // Marks w reached with remaining reach r - 1 by a ball of this radius, when that is more;
    // it goes on when some reach remains.
    auto reach_voxel = [&](uint32_t w, uint32_t r, uint16_t radius, std::vector<uint32_t>& out) {
        if (reach[w] >= r) return;
        if (reach[w] == 0) omega[w] = radius;
        reach[w] = static_cast<Reach>(r);
        if (r > 1) out.push_back(w);
    };
    for (size_t radius = centres.size() - 1; radius >= 1; --radius) {
        const uint16_t here = static_cast<uint16_t>(radius);
        frontier.clear();
        for (uint32_t c : centres[radius]) reach_voxel(c, here, here, frontier);
        // BFS layer by layer, the reach dropping by one per layer; balls stay in the grid.
        for (uint32_t r = here - 1u; r > 0 && !frontier.empty(); --r) {
            next.clear();
            for (uint32_t v : frontier)
                for (int64_t s : steps) reach_voxel(static_cast<uint32_t>(v + s), r, here, next);
            frontier.swap(next);
        }
    }
    return omega;
}

}  // namespace

std::vector<uint16_t> distance_map(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool) {
    const size_t nx = static_cast<size_t>(dims.x), ny = static_cast<size_t>(dims.y),
                 nz = static_cast<size_t>(dims.z);
    const size_t plane = nx * ny;
    std::vector<uint16_t> d(void_mask.size());
    // x lines, then y lines, plane by plane (0 off the void, "far" on it).
    pool.for_chunks(nz, 2, [&](int, size_t begin, size_t end) {
        for (size_t z = begin; z < end; ++z) {
            for (size_t y = 0; y < ny; ++y) {
                const size_t row = (y + ny * z) * nx;
                for (size_t x = 0; x < nx; ++x) d[row + x] = void_mask[row + x] ? k_far : 0;
                relax_line(&d[row], nx);
            }
            relax_rows(&d[plane * z], nx, ny, nx);
        }
    });
    // z lines, a block of rows of every plane per thread.
    pool.for_chunks(ny, 2, [&](int, size_t begin, size_t end) {
        relax_rows(&d[begin * nx], (end - begin) * nx, nz, plane);
    });
    return d;
}

std::vector<uint16_t> opening_map(glm::ivec3 dims, const std::vector<uint16_t>& distance,
                                  bool wide_reach) {
    const auto centres = ball_centres(dims, distance);
    if (wide_reach || centres.size() > 0x100) return paint_balls<uint16_t>(dims, centres);
    return paint_balls<uint8_t>(dims, centres);
}

uint16_t DistanceMaps::face_max(const std::vector<uint16_t>& map, glm::ivec3 dims, glm::ivec3 k) {
    uint16_t best = 0;
    for_each_voxel_of_face(dims, k, [&](uint32_t i) { best = std::max(best, map[i]); });
    return best;
}

OpeningProbe::OpeningProbe(const DistanceMaps& maps, size_t budget)
    : m_maps(maps), m_budget(budget), m_visited((maps.d.size() + 63) / 64, 0) {
    for (uint16_t v : maps.d) m_max_d = std::max(m_max_d, v);
}

bool OpeningProbe::visit(uint32_t v) {
    uint64_t& word = m_visited[v / 64];
    const uint64_t bit = uint64_t{1} << (v % 64);
    if (word & bit) return false;
    word |= bit;
    m_visits.push_back(v);
    return true;
}

void OpeningProbe::clear_visits() {
    for (uint32_t v : m_visits) m_visited[v / 64] = 0;
    m_budget -= std::min(m_budget, m_visits.size());
    m_visits.clear();
}

std::optional<bool> OpeningProbe::reaches(glm::ivec3 k, uint16_t bound) {
    if (bound == 0) return true;
    if (bound > m_max_d) return false;
    const glm::ivec3 dims = m_maps.dims;
    const std::vector<uint16_t>& d = m_maps.d;
    const int64_t sy = dims.x, sz = static_cast<int64_t>(dims.x) * dims.y;
    // The face's voxels, each in its own ball when void.
    bool found = false;
    m_frontier.clear();
    for_each_voxel_of_face(dims, k, [&](uint32_t v) {
        if (!visit(v) || d[v] == 0) return;
        found = found || d[v] >= bound;
        m_frontier.push_back(v);
    });
    // Layer t + 1: a voxel w goes on when D(w) > t + 1 and a ball of radius >= bound may still
    // lie beyond it (D(y) <= D(w) + s for a y at s more steps, and s < max D - (t + 1)).
    for (uint32_t t = 0; !found && !m_frontier.empty() && m_visits.size() <= m_budget; ++t) {
        const int far = static_cast<int>(t) + 1;
        m_next.clear();
        for (uint32_t v : m_frontier) {
            const int64_t i = v;
            const int c[3] = {static_cast<int>(i % sy), static_cast<int>(i / sy % dims.y),
                              static_cast<int>(i / sz)};
            const int64_t steps[3] = {1, sy, sz};
            for (int axis = 0; axis < 3; ++axis)
                for (int sign : {-1, 1}) {
                    const int to = c[axis] + sign;
                    if (to < 0 || to >= dims[axis]) continue;
                    const uint32_t w = static_cast<uint32_t>(i + sign * steps[axis]);
                    if (!visit(w) || d[w] <= far) continue;
                    found = found || d[w] >= bound;
                    if (d[w] + m_max_d - far - 1 >= bound) m_next.push_back(w);
                }
        }
        m_frontier.swap(m_next);
    }
    const bool spent = !found && !m_frontier.empty();
    clear_visits();
    if (spent) return std::nullopt;
    return found;
}

DistanceMaps compute_distance_maps(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool, bool with_opening) {
    DistanceMaps maps;
    maps.dims = dims;
    maps.d = distance_map(dims, void_mask, pool);
    if (with_opening) maps.omega = opening_map(dims, maps.d);
    return maps;
}

}  // namespace vkskel::skeleton
