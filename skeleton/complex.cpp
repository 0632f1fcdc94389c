#include "skeleton/complex.h"

#include <algorithm>
#include <cstring>
#include <memory>

namespace vkskel::skeleton {

// No void, written by a one-thread pool that lives for the delegated call.
CellGrid::CellGrid(glm::ivec3 voxel_dims)
    : CellGrid(voxel_dims, nullptr, *std::make_unique<WorkerPool>(1)) {}

CellGrid::CellGrid(glm::ivec3 voxel_dims, const uint8_t* void_mask, WorkerPool& pool)
    : m_voxel_dims(voxel_dims) {
    const glm::ivec3 p = padded_dims(), k = khalimsky_dims();
    m_stride = {1, p.x, static_cast<int64_t>(p.x) * p.y};
    m_cells = static_cast<size_t>(m_stride[2]) * static_cast<size_t>(p.z);
    m_state.reset(new uint8_t[m_cells]);
    build_tables();
    // The padding planes, rows and cells are 0: absent, with no type bits.
    const size_t plane = static_cast<size_t>(m_stride[2]);
    std::memset(m_state.get(), 0, plane);
    std::memset(m_state.get() + (m_cells - plane), 0, plane);
    pool.for_chunks(static_cast<size_t>(k.z), 2, [&](int, size_t begin, size_t end) {
        std::vector<uint8_t> row_or(static_cast<size_t>(voxel_dims.x));
        for (int c = static_cast<int>(begin); c < static_cast<int>(end); ++c) {
            std::memset(m_state.get() + plane * static_cast<size_t>(c + 1), 0, plane);
            for (int b = 0; b < k.y; ++b) fill_row(b, c, void_mask, row_or);
        }
    });
}

void CellGrid::fill_row(int b, int c, const uint8_t* void_mask, std::vector<uint8_t>& row_or) {
    const glm::ivec3 n = m_voxel_dims;
    // The void voxels touching row (b, c): the OR of the up to four voxel rows around it.
    std::fill(row_or.begin(), row_or.end(), uint8_t{0});
    for (int z = (c - 1) >> 1; void_mask && z <= c >> 1; ++z) {
        if (z < 0 || z >= n.z) continue;
        for (int y = (b - 1) >> 1; y <= b >> 1; ++y) {
            if (y < 0 || y >= n.y) continue;
            const uint8_t* voxels =
                void_mask +
                (static_cast<size_t>(y) + static_cast<size_t>(n.y) * static_cast<size_t>(z)) *
                    static_cast<size_t>(n.x);
            for (int x = 0; x < n.x; ++x) row_or[x] |= voxels[x];
        }
    }
    // Each cell: its type bits, and present when a void voxel touches it: cell 2x + 1 lies in
    // voxel x, cell 2x between voxels x - 1 and x.
    uint8_t* row = m_state.get() + index({0, b, c});
    const uint8_t even = static_cast<uint8_t>(((b & 1) << 1 | (c & 1) << 2) << cell::type_shift);
    const uint8_t odd = static_cast<uint8_t>(even | 1 << cell::type_shift);
    uint8_t before = 0;  // row_or[x - 1]
    for (int x = 0; x < n.x; ++x) {
        const uint8_t here = row_or[x] ? cell::present : 0;
        row[2 * x] = static_cast<uint8_t>(even | before | here);
        row[2 * x + 1] = static_cast<uint8_t>(odd | here);
        before = here;
    }
    row[2 * n.x] = static_cast<uint8_t>(even | before);
}

void CellGrid::build_tables() {
    for (int type = 0; type < 8; ++type) {
        CellNeighbours& n = m_tables[type];
        n.dimension = cell::dimension_of_type(type);
        // Faces: move an odd coordinate by ±1; cofaces: move an even one.
        for (int axis = 0; axis < 3; ++axis) {
            const bool odd = (type >> axis) & 1;
            for (int sign : {-1, 1}) {
                if (odd) {
                    n.faces[n.face_count++] = sign * m_stride[axis];
                } else {
                    n.coface_axis[n.coface_count] = static_cast<uint8_t>(axis);
                    n.coface_sign[n.coface_count] = static_cast<int8_t>(sign);
                    n.cofaces[n.coface_count++] = sign * m_stride[axis];
                }
            }
        }
        // Star: every nonzero combination of moves of the even coordinates.
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int d[3] = {dx, dy, dz};
                    bool ok = dx || dy || dz;
                    for (int axis = 0; axis < 3; ++axis)
                        ok = ok && (d[axis] == 0 || !((type >> axis) & 1));
                    if (ok)
                        n.star[n.star_count++] =
                            dx * m_stride[0] + dy * m_stride[1] + dz * m_stride[2];
                }
            }
        }
    }
}

CellGrid CellGrid::from_void(glm::ivec3 voxel_dims, const std::vector<uint8_t>& void_mask,
                             WorkerPool& pool) {
    return CellGrid(voxel_dims, void_mask.data(), pool);
}

CellGrid CellGrid::clone() const {
    CellGrid copy;
    copy.m_voxel_dims = m_voxel_dims;
    copy.m_cells = m_cells;
    copy.m_stride = m_stride;
    copy.m_tables = m_tables;
    copy.m_state.reset(new uint8_t[m_cells]);
    std::memcpy(copy.m_state.get(), m_state.get(), m_cells);
    return copy;
}

glm::ivec3 CellGrid::coords(uint32_t index) const {
    const int64_t i = index;
    const int64_t z = i / m_stride[2], rest = i % m_stride[2];
    return {static_cast<int>(rest % m_stride[1]) - 1, static_cast<int>(rest / m_stride[1]) - 1,
            static_cast<int>(z) - 1};
}

std::array<uint64_t, 4> CellGrid::count_by_dimension(WorkerPool& pool) const {
    PerThread<std::array<uint64_t, 4>> partial(static_cast<size_t>(pool.size()), {0, 0, 0, 0});
    for_each_cell(pool, [&](int thread, uint32_t i, glm::ivec3) {
        const uint8_t s = m_state[i];
        if (s & cell::present) ++partial[thread][cell::dimension_of_type(cell::type(s))];
    });
    std::array<uint64_t, 4> total{0, 0, 0, 0};
    for (size_t t = 0; t < partial.size(); ++t)
        for (int d = 0; d < 4; ++d) total[d] += partial[t][d];
    return total;
}

std::vector<uint8_t> CellGrid::presence_raw() const {
    const glm::ivec3 k = khalimsky_dims();
    std::vector<uint8_t> raw(static_cast<size_t>(k.x) * k.y * k.z);
    size_t out = 0;
    for (int c = 0; c < k.z; ++c) {
        for (int b = 0; b < k.y; ++b) {
            const uint8_t* row = m_state.get() + index({0, b, c});
            for (int a = 0; a < k.x; ++a) raw[out++] = row[a] & cell::present;
        }
    }
    return raw;
}

void CellGrid::clear_bits(uint8_t bits, WorkerPool& pool) {
    const uint8_t keep = static_cast<uint8_t>(~bits);
    pool.for_chunks(m_cells, 1 << 20, [&](int, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) m_state[i] &= keep;
    });
}

}  // namespace vkskel::skeleton
