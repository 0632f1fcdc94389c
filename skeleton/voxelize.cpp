#include "skeleton/voxelize.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <sstream>

#include "skeleton/error.h"

namespace vkskel::skeleton {

namespace {

// Slack on box sizes (in voxels) so that rounding never opens a gap at an exact touch: a
// plane on a voxel boundary marks the voxels on both sides.
constexpr double k_box_slack = 1e-5;

// Whether the projections of the triangle onto an axis miss [-r, r].
bool separated(glm::dvec3 axis, glm::dvec3 half, glm::dvec3 v0, glm::dvec3 v1, glm::dvec3 v2) {
    const double p0 = glm::dot(axis, v0), p1 = glm::dot(axis, v1), p2 = glm::dot(axis, v2);
    const double r = glm::dot(half, glm::abs(axis));
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
}

// Rasterizes one triangle (in voxel units) by recursive halving of its voxel bounding box,
// keeping only sub-boxes the triangle touches.
class TriangleRasterizer {
public:
    TriangleRasterizer(const VoxelGrid& grid, uint8_t* solid, glm::dvec3 a, glm::dvec3 b,
                       glm::dvec3 c)
        : m_grid(grid), m_solid(solid), m_a(a), m_b(b), m_c(c) {}

    void run() {
        // Voxel range whose closed boxes can touch the triangle's bounds.
        const glm::dvec3 lo = glm::min(m_a, glm::min(m_b, m_c));
        const glm::dvec3 hi = glm::max(m_a, glm::max(m_b, m_c));
        glm::ivec3 first, last;
        for (int k = 0; k < 3; ++k) {
            first[k] = std::max(0, static_cast<int>(std::floor(lo[k] - 1e-6)));
            last[k] = std::min(m_grid.dims[k] - 1, static_cast<int>(std::floor(hi[k] + 1e-6)));
            if (first[k] > last[k]) return;
        }
        visit(first, last);
    }

private:
    void visit(glm::ivec3 first, glm::ivec3 last) {
        // Test the union box of the range; stop when the triangle misses it.
        const glm::dvec3 lo(first), hi(glm::dvec3(last) + 1.0);
        const glm::dvec3 half = 0.5 * (hi - lo) + k_box_slack;
        if (!triangle_box_overlap(0.5 * (lo + hi), half, m_a, m_b, m_c)) return;
        if (first == last) {
            std::atomic_ref<uint8_t>(m_solid[m_grid.index(first)])
                .store(1, std::memory_order_relaxed);
            return;
        }
        // Halve the longest side of the range.
        const glm::ivec3 size = last - first;
        const int axis = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
        const int mid = (first[axis] + last[axis]) / 2;
        glm::ivec3 left_last = last, right_first = first;
        left_last[axis] = mid;
        right_first[axis] = mid + 1;
        visit(first, left_last);
        visit(right_first, last);
    }

    const VoxelGrid& m_grid;
    uint8_t* m_solid;
    glm::dvec3 m_a, m_b, m_c;
};

// Union-find over row runs, with path halving.
struct DisjointSets {
    std::vector<uint32_t> parent;
    explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    uint32_t find(uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    }
    void unite(uint32_t a, uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

// Runs of empty voxels along x, row by row (row = y + ny * z), in CSR form.
struct RowRuns {
    std::vector<uint32_t> row_start;  // rows + 1
    std::vector<glm::ivec2> runs;     // [x0, x1] inclusive
};

RowRuns collect_runs(const VoxelGrid& grid, const std::vector<uint8_t>& solid) {
    RowRuns result;
    const size_t rows = static_cast<size_t>(grid.dims.y) * static_cast<size_t>(grid.dims.z);
    result.row_start.reserve(rows + 1);
    for (size_t row = 0; row < rows; ++row) {
        result.row_start.push_back(static_cast<uint32_t>(result.runs.size()));
        const uint8_t* line = solid.data() + row * static_cast<size_t>(grid.dims.x);
        // Scan the row for maximal runs of zeros.
        for (int x = 0; x < grid.dims.x;) {
            if (line[x]) {
                ++x;
                continue;
            }
            int end = x;
            while (end + 1 < grid.dims.x && !line[end + 1]) ++end;
            result.runs.push_back({x, end});
            x = end + 1;
        }
    }
    result.row_start.push_back(static_cast<uint32_t>(result.runs.size()));
    return result;
}

// Unites the runs of two neighbouring rows that are 26-adjacent (x ranges within one voxel).
void unite_rows(const RowRuns& rr, size_t row_a, size_t row_b, DisjointSets& sets) {
    uint32_t i = rr.row_start[row_a], j = rr.row_start[row_b];
    const uint32_t i_end = rr.row_start[row_a + 1], j_end = rr.row_start[row_b + 1];
    while (i < i_end && j < j_end) {
        const glm::ivec2 a = rr.runs[i], b = rr.runs[j];
        if (a.x <= b.y + 1 && b.x <= a.y + 1) sets.unite(i, j);
        // Advance the run that ends first.
        if (a.y < b.y)
            ++i;
        else
            ++j;
    }
}

// The run of a row holding voxel x (binary search), or -1.
int64_t run_of(const RowRuns& rr, size_t row, int x) {
    auto first = rr.runs.begin() + rr.row_start[row],
         last = rr.runs.begin() + rr.row_start[row + 1];
    auto it = std::lower_bound(first, last, x, [](glm::ivec2 run, int v) { return run.y < v; });
    if (it == last || it->x > x) return -1;
    return it - rr.runs.begin();
}

}  // namespace

bool triangle_box_overlap(glm::dvec3 center, glm::dvec3 half, glm::dvec3 a, glm::dvec3 b,
                          glm::dvec3 c) {
    const glm::dvec3 v0 = a - center, v1 = b - center, v2 = c - center;
    // The box's own axes: the triangle's bounds against the box.
    for (int k = 0; k < 3; ++k) {
        if (std::min({v0[k], v1[k], v2[k]}) > half[k]) return false;
        if (std::max({v0[k], v1[k], v2[k]}) < -half[k]) return false;
    }
    // The triangle's plane against the box.
    const glm::dvec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
    const glm::dvec3 normal = glm::cross(e0, -e2);
    const double s = glm::dot(normal, v0), r = glm::dot(half, glm::abs(normal));
    if (s > r || s < -r) return false;
    // The nine cross products of a box axis with a triangle edge.
    for (const glm::dvec3& edge : {e0, e1, e2}) {
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 unit(0.0);
            unit[k] = 1.0;
            if (separated(glm::cross(unit, edge), half, v0, v1, v2)) return false;
        }
    }
    return true;
}

VoxelGrid make_grid(std::span<const glm::vec3> triangle_positions, int voxels) {
    if (voxels < 2 || voxels > 16384) {
        throw SkeletonError(
            SkeletonError::Kind::bad_input,
            "the voxel count must be between 2 and 16384, got " + std::to_string(voxels));
    }
    if (triangle_positions.size() < 3) {
        throw SkeletonError(SkeletonError::Kind::bad_input,
                            "the scene has no triangles: there is nothing to voxelize");
    }
    // Bounds of the finite vertices.
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : triangle_positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    const glm::vec3 extent = hi - lo;
    const float longest = std::max({extent.x, extent.y, extent.z});
    const float scale = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                  std::abs(hi.y), std::abs(hi.z), 1e-30f});
    if (!(longest > 1e-6f * scale)) {
        throw SkeletonError(SkeletonError::Kind::bad_input,
                            "the scene is too small for a grid: its bounds are a single point");
    }
    // Cells along each axis, plus one margin cell on both sides, centred on the bounds.
    VoxelGrid grid;
    grid.voxel_size = longest / static_cast<float>(voxels);
    for (int k = 0; k < 3; ++k) {
        const int inner =
            std::max(1, static_cast<int>(std::ceil(extent[k] / grid.voxel_size - 1e-3f)));
        grid.dims[k] = inner + 2;
    }
    grid.origin = 0.5f * (lo + hi) - 0.5f * glm::vec3(grid.dims) * grid.voxel_size;
    return grid;
}

std::vector<uint8_t> voxelize_solid(const VoxelGrid& grid,
                                    std::span<const glm::vec3> triangle_positions,
                                    WorkerPool& pool) {
    std::vector<uint8_t> solid(grid.voxel_count(), 0);
    const size_t triangles = triangle_positions.size() / 3;
    const glm::dvec3 origin(grid.origin);
    const double inv_size = 1.0 / static_cast<double>(grid.voxel_size);
    // Each thread rasterizes a contiguous share of the triangles, in voxel units.
    pool.for_chunks(triangles, 64, [&](int, size_t begin, size_t end) {
        for (size_t t = begin; t < end; ++t) {
            glm::dvec3 v[3];
            bool finite = true;
            for (int i = 0; i < 3; ++i) {
                const glm::vec3 p = triangle_positions[3 * t + i];
                finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
                v[i] = (glm::dvec3(p) - origin) * inv_size;
            }
            if (finite) TriangleRasterizer(grid, solid.data(), v[0], v[1], v[2]).run();
        }
    });
    return solid;
}

int64_t place_seed(const VoxelGrid& grid, const std::vector<uint8_t>& solid, glm::vec3 seed) {
    if (!std::isfinite(seed.x) || !std::isfinite(seed.y) || !std::isfinite(seed.z)) return -1;
    const glm::ivec3 home = glm::clamp(grid.voxel_of(seed), glm::ivec3(0), grid.dims - 1);
    if (!solid[grid.index(home)]) return static_cast<int64_t>(grid.index(home));
    // The nearest empty voxel centre within two voxels.
    int64_t best = -1;
    float best_distance = 1e30f;
    for (int dz = -2; dz <= 2; ++dz) {
        for (int dy = -2; dy <= 2; ++dy) {
            for (int dx = -2; dx <= 2; ++dx) {
                const glm::ivec3 v = home + glm::ivec3(dx, dy, dz);
                if (!grid.contains(v) || solid[grid.index(v)]) continue;
                const glm::vec3 d = grid.voxel_center(v) - seed;
                const float distance = glm::dot(d, d);
                if (distance < best_distance)
                    best_distance = distance, best = static_cast<int64_t>(grid.index(v));
            }
        }
    }
    return best;
}

VoidSelection select_void(const VoxelGrid& grid, const std::vector<uint8_t>& solid,
                          std::span<const glm::vec3> seeds) {
    // Components of empty voxels: runs along x, united with the 26-adjacent runs of the four
    // forward neighbour rows (the other four are covered from the other side).
    const RowRuns rr = collect_runs(grid, solid);
    DisjointSets sets(rr.runs.size());
    const int ny = grid.dims.y, nz = grid.dims.z;
    for (int z = 0; z < nz; ++z) {
        for (int y = 0; y < ny; ++y) {
            const size_t row =
                static_cast<size_t>(y) + static_cast<size_t>(ny) * static_cast<size_t>(z);
            const int neighbours[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
            for (const auto& d : neighbours) {
                const int y2 = y + d[0], z2 = z + d[1];
                if (y2 < 0 || y2 >= ny || z2 >= nz) continue;
                unite_rows(
                    rr, row,
                    static_cast<size_t>(y2) + static_cast<size_t>(ny) * static_cast<size_t>(z2),
                    sets);
            }
        }
    }
    // Mark the roots that hold a seed (every root when there are no seeds).
    VoidSelection result;
    std::vector<uint8_t> keep(rr.runs.size(), seeds.empty() ? 1 : 0);
    for (const glm::vec3& seed : seeds) {
        const int64_t voxel = place_seed(grid, solid, seed);
        result.seed_voxels.push_back(voxel);
        if (voxel < 0) continue;
        const glm::ivec3 v = grid.coords(static_cast<size_t>(voxel));
        const int64_t run = run_of(
            rr, static_cast<size_t>(v.y) + static_cast<size_t>(ny) * static_cast<size_t>(v.z), v.x);
        if (run >= 0) keep[sets.find(static_cast<uint32_t>(run))] = 1;
    }
    // Write the kept runs into the mask and count components and voxels.
    result.void_mask.assign(grid.voxel_count(), 0);
    for (size_t row = 0; row + 1 < rr.row_start.size(); ++row) {
        for (uint32_t r = rr.row_start[row]; r < rr.row_start[row + 1]; ++r) {
            const uint32_t root = sets.find(r);
            const glm::ivec2 run = rr.runs[r];
            const uint64_t length = static_cast<uint64_t>(run.y - run.x + 1);
            if (root == r) ++(keep[root] ? result.kept_components : result.dropped_components);
            if (!keep[root]) {
                result.dropped_voxels += length;
                continue;
            }
            result.void_voxels += length;
            uint8_t* line = result.void_mask.data() + row * static_cast<size_t>(grid.dims.x);
            std::fill(line + run.x, line + run.y + 1, uint8_t{1});
        }
    }
    return result;
}

}  // namespace vkskel::skeleton
