#include "skeleton/complex.h"

#include <algorithm>
#include <cstring>
#include <memory>

namespace vkskel::skeleton {

// No void, written by a one-thread pool that lives for the delegated call.
CellGrid::CellGrid(glm::ivec3 voxel_dims)
    : CellGrid(voxel_dims, nullptr, *std::make_unique<WorkerPool>(1)) {}

uint64_t CellGrid::cell_count(glm::ivec3 voxel_dims) {
    const glm::u64vec3 blocks = glm::u64vec3(voxel_dims) + uint64_t{2};
    return 8 * blocks.x * blocks.y * blocks.z;
}

CellGrid::CellGrid(glm::ivec3 voxel_dims, const uint8_t* void_mask, WorkerPool& pool)
    : m_voxel_dims(voxel_dims) {
    const glm::ivec3 k = khalimsky_dims();
    const glm::ivec3 n = blocks();
    m_block_stride = {8, 8 * int64_t{n.x}, 8 * int64_t{n.x} * n.y};
    m_cells = cell_count(voxel_dims);
    m_state.reset(new uint8_t[m_cells]);
    build_tables();
    // Plane by plane of blocks: zeroed (the padding stays so: absent), then its two planes of
    // cells written where they lie in the grid.
    const size_t block_plane = static_cast<size_t>(m_block_stride[2]);
    pool.for_chunks(static_cast<size_t>(n.z), 2, [&](int, size_t begin, size_t end) {
        std::vector<uint8_t> row_or(static_cast<size_t>(voxel_dims.x));
        for (size_t z = begin; z < end; ++z) {
            std::memset(m_state.get() + block_plane * z, 0, block_plane);
            for (int c = 2 * static_cast<int>(z) - 2; c < 2 * static_cast<int>(z); ++c) {
                if (c < 0 || c >= k.z) continue;
                for (int b = 0; b < k.y; ++b) fill_row(b, c, void_mask, row_or);
            }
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
    // Each cell: present when a void voxel touches it: cell 2x + 1 lies in voxel x, cell 2x
    // between voxels x - 1 and x.
    uint8_t* row = m_state.get() + index({0, b, c});  // cell 2x at row[8x], 2x + 1 after it
    uint8_t before = 0;                               // row_or[x - 1]
    for (int x = 0; x < n.x; ++x) {
        const uint8_t here = row_or[x] ? cell::present : 0;
        row[8 * x] = static_cast<uint8_t>(before | here);
        row[8 * x + 1] = here;
        before = here;
    }
    row[8 * n.x] = before;
}

void CellGrid::build_tables() {
    for (int type = 0; type < 8; ++type) {
        CellNeighbours& n = m_tables[type];
        // Offsets from a cell of this type to the cell d away (the same for every such cell).
        const glm::ivec3 at(2 + (type & 1), 2 + ((type >> 1) & 1), 2 + ((type >> 2) & 1));
        auto offset = [&](glm::ivec3 d) {
            return static_cast<int64_t>(index(at + d)) - static_cast<int64_t>(index(at));
        };
        n.dimension = cell::dimension_of_type(type);
        // Faces: move an odd coordinate by ±1; cofaces: move an even one.
        for (int axis = 0; axis < 3; ++axis) {
            const bool odd = (type >> axis) & 1;
            for (int sign : {-1, 1}) {
                glm::ivec3 d(0);
                d[axis] = sign;
                if (odd) {
                    n.faces[n.face_count++] = offset(d);
                } else {
                    n.coface_axis[n.coface_count] = static_cast<uint8_t>(axis);
                    n.coface_sign[n.coface_count] = static_cast<int8_t>(sign);
                    n.cofaces[n.coface_count++] = offset(d);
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
                    if (ok) n.star[n.star_count++] = offset({dx, dy, dz});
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
    copy.m_block_stride = m_block_stride;
    copy.m_tables = m_tables;
    copy.m_state.reset(new uint8_t[m_cells]);
    std::memcpy(copy.m_state.get(), m_state.get(), m_cells);
    return copy;
}

glm::ivec3 CellGrid::coords(uint32_t index) const {
    const int type = static_cast<int>(index & 7);
    const glm::ivec3 n = blocks();
    const uint32_t block = index >> 3, row = static_cast<uint32_t>(n.x),
                   plane = static_cast<uint32_t>(n.x * n.y);
    const glm::ivec3 b(static_cast<int>(block % plane % row), static_cast<int>(block % plane / row),
                       static_cast<int>(block / plane));
    return 2 * b + glm::ivec3(type & 1, (type >> 1) & 1, (type >> 2) & 1) - 2;
}

std::array<uint64_t, 4> CellGrid::count_by_dimension(WorkerPool& pool) const {
    PerThread<std::array<uint64_t, 4>> partial(static_cast<size_t>(pool.size()), {0, 0, 0, 0});
    for_each_present(pool, [&](int thread, uint32_t i) { ++partial[thread][dimension(i)]; });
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
            for (int a = 0; a < k.x; ++a) raw[out++] = m_state[index({a, b, c})] & cell::present;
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
