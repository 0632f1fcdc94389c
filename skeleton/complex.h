#pragma once
// The cubical complex Φ(void)⁻ in Khalimsky coordinates: a (2nx+1)(2ny+1)(2nz+1) grid of cells,
// a cell's dimension being the number of its odd coordinates; voxel (i,j,k) is the cube
// (2i+1, 2j+1, 2k+1). One byte per cell holds its state bits. The grid is padded with absent
// cells on every side, so neighbour offsets never need a bounds check.
//
// Cells are stored in blocks of 2×2×2, one block per voxel with its lower faces, blocks x
// fastest. A cell's place in its block is its type (which coordinates are odd): the low three
// bits of its index. The offset from a cell to a neighbour depends on the type alone, as in a
// plain x-fastest layout, but half of a cell's y and z neighbours share its block, so the
// collapse, which reads neighbours along every axis, touches fewer cache lines; and the type
// needs no load, so a cell's neighbours can be read before its own state has arrived.
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/grid.h"
#include "skeleton/parallel.h"

namespace vkskel::skeleton {

// Bits of a cell's state byte.
namespace cell {
inline constexpr uint8_t present = 1;  // the face is in X
inline constexpr uint8_t protect = 2;  // the face is in W: never removed
inline constexpr uint8_t border = 4;   // the face is in Border(X) of the current iteration
inline constexpr uint8_t queued = 8;   // the collapse found the face newly free (pushed once)
// A type: bit 0, 1, 2 set when the x, y, z coordinate is odd.
inline int dimension_of_type(int type) {
    return (type & 1) + ((type >> 1) & 1) + ((type >> 2) & 1);
}
}  // namespace cell

// Neighbour offsets of one cell type (index deltas in the padded grid).
struct CellNeighbours {
    int dimension = 0;
    int face_count = 0;  // proper faces one dimension down
    std::array<int64_t, 6> faces{};
    int coface_count = 0;  // proper cofaces one dimension up
    std::array<int64_t, 6> cofaces{};
    std::array<uint8_t, 6> coface_axis{};  // axis along which the coface lies
    std::array<int8_t, 6> coface_sign{};   // +1 when the coface lies at +axis
    int star_count = 0;                    // every cell strictly containing this one
    std::array<int64_t, 26> star{};
};

// An index offset known at compile time up to the grid's y and z block strides (the x block
// stride is always 8): constant + y * block_stride(1) + z * block_stride(2).
struct CellOffset {
    int64_t constant = 0;
    int y = 0;
    int z = 0;

    constexpr CellOffset operator+(CellOffset o) const {
        return {constant + o.constant, y + o.y, z + o.z};
    }
};

// The offset from a cell of this type to the cell one step (sign = ±1) along axis: an odd
// coordinate stepping down, or an even one stepping up, stays in the block.
constexpr CellOffset step_offset(int type, int axis, int sign) {
    const int64_t bit = int64_t{1} << axis;
    const bool odd = (type >> axis) & 1;
    const int blocks = odd ? (sign > 0 ? 1 : 0) : (sign < 0 ? -1 : 0);
    CellOffset offset{odd ? -bit : bit};
    if (axis == 0) offset.constant += 8 * blocks;
    if (axis == 1) offset.y = blocks;
    if (axis == 2) offset.z = blocks;
    return offset;
}

// A cell type's faces and, per face, its cofaces other than the cell, as compile-time offsets
// (the faces in the order of CellNeighbours::faces), each coface with its direction from the
// face: the collapse's innermost loop reads neighbours at constant offsets from strides held in
// registers, where a table costs a load per neighbour.
template <int Type>
struct FaceShape {
    static constexpr int dimension = std::popcount(static_cast<unsigned>(Type));
    static constexpr int face_count = 2 * dimension;
    static constexpr int sibling_count = 2 * (4 - dimension) - 1;
    std::array<CellOffset, face_count> faces{};
    std::array<std::array<CellOffset, sibling_count>, face_count> siblings{};
    // 2 * axis + 1 when the sibling lies at +axis from the face, 2 * axis when at -axis.
    std::array<std::array<uint8_t, sibling_count>, face_count> directions{};
};

template <int Type>
constexpr FaceShape<Type> face_shape() {
    FaceShape<Type> shape;
    int n = 0;
    for (int axis = 0; axis < 3; ++axis) {
        if (!((Type >> axis) & 1)) continue;
        for (int sign = -1; sign <= 1; sign += 2, ++n) {
            shape.faces[n] = step_offset(Type, axis, sign);
            // The face's cofaces: a step along each of its even axes, but the one back.
            const int face_type = Type ^ (1 << axis);
            int c = 0;
            for (int b = 0; b < 3; ++b) {
                if ((face_type >> b) & 1) continue;
                for (int t = -1; t <= 1; t += 2) {
                    if (b == axis && t == -sign) continue;
                    shape.siblings[n][c] = shape.faces[n] + step_offset(face_type, b, t);
                    shape.directions[n][c++] = static_cast<uint8_t>(2 * b + (t > 0));
                }
            }
        }
    }
    return shape;
}

class CellGrid {
public:
    CellGrid() = default;
    // A grid of absent cells for a voxel grid of the given dimensions.
    explicit CellGrid(glm::ivec3 voxel_dims);
    // Φ(void)⁻: every void cube with all its faces.
    static CellGrid from_void(glm::ivec3 voxel_dims, const std::vector<uint8_t>& void_mask,
                              WorkerPool& pool);

    CellGrid(CellGrid&&) = default;
    CellGrid& operator=(CellGrid&&) = default;
    CellGrid clone() const;

    glm::ivec3 voxel_dims() const { return m_voxel_dims; }
    glm::ivec3 khalimsky_dims() const { return 2 * m_voxel_dims + 1; }
    size_t cell_count() const { return m_cells; }  // padded
    // The cells of a grid of the given voxel dimensions, padding included.
    static uint64_t cell_count(glm::ivec3 voxel_dims);
    // The index offset between two cells two apart along an axis (whatever their type).
    int64_t block_stride(int axis) const { return m_block_stride[axis]; }

    // Index of the cell at Khalimsky coordinates k (-2 <= k <= khalimsky_dims(): the padding
    // too). Padded coordinates p = k + 2 have the parity of k.
    uint32_t index(glm::ivec3 k) const {
        const glm::ivec3 p = k + 2;
        const int type = (p.x & 1) | (p.y & 1) << 1 | (p.z & 1) << 2;
        return static_cast<uint32_t>(m_block_stride[0] * (p.x >> 1) +
                                     m_block_stride[1] * (p.y >> 1) +
                                     m_block_stride[2] * (p.z >> 1) + type);
    }
    // Khalimsky coordinates of a cell (a division; not for inner loops).
    glm::ivec3 coords(uint32_t index) const;

    uint8_t* data() { return m_state.get(); }
    const uint8_t* data() const { return m_state.get(); }
    uint8_t state(uint32_t i) const { return m_state[i]; }
    // A relaxed atomic view of one state byte, for the parallel phases.
    std::atomic_ref<uint8_t> atomic(uint32_t i) const {
        return std::atomic_ref<uint8_t>(m_state[i]);
    }
    bool present(uint32_t i) const { return load(i) & cell::present; }
    uint8_t load(uint32_t i) const { return atomic(i).load(std::memory_order_relaxed); }
    static int type(uint32_t i) { return static_cast<int>(i & 7); }
    static int dimension(uint32_t i) { return cell::dimension_of_type(type(i)); }
    const CellNeighbours& neighbours_of(uint32_t i) const { return m_tables[type(i)]; }
    const CellNeighbours& neighbours_of_type(int type) const { return m_tables[type]; }

    // Number of present proper cofaces of cell i; *unique gets the table slot of the last one.
    int present_cofaces(uint32_t i, int* unique) const {
        const CellNeighbours& n = neighbours_of(i);
        int count = 0;
        for (int s = 0; s < n.coface_count; ++s) {
            if (load(static_cast<uint32_t>(i + n.cofaces[s])) & cell::present) ++count, *unique = s;
        }
        return count;
    }

    // Present cells per dimension (0..3).
    std::array<uint64_t, 4> count_by_dimension(WorkerPool& pool) const;
    // Unpadded presence bytes, x fastest (the COMPLEX.raw format).
    std::vector<uint8_t> presence_raw() const;
    // Sets or clears a state bit on every cell.
    void clear_bits(uint8_t bits, WorkerPool& pool);

    // Calls fn(index, khalimsky coords) for every cell of the unpadded grid, plane by plane
    // (z planes split among the pool's threads; fn gets the thread too). Along x, an even cell
    // is followed by the odd one of its block, an odd one by the even one of the next block.
    template <class Fn>
    void for_each_cell(WorkerPool& pool, Fn&& fn) const {
        const glm::ivec3 k = khalimsky_dims();
        pool.for_chunks(static_cast<size_t>(k.z), 2, [&](int thread, size_t begin, size_t end) {
            for (int c = static_cast<int>(begin); c < static_cast<int>(end); ++c) {
                for (int b = 0; b < k.y; ++b) {
                    uint32_t i = index({0, b, c});
                    for (int a = 0; a < k.x; i += (a & 1) ? 7 : 1, ++a)
                        fn(thread, i, glm::ivec3(a, b, c));
                }
            }
        });
    }

    // Calls fn(thread, index) for every present cell, padding included (it is absent), in index
    // order: a block's eight state bytes are read as one word, and a block with no present cell
    // costs one test. The threads take consecutive ranges of blocks.
    template <class Fn>
    void for_each_present(WorkerPool& pool, Fn&& fn) const {
        static_assert(std::endian::native == std::endian::little, "byte k is bits 8k..8k+7");
        constexpr uint64_t present_bits = 0x0101010101010101ull * cell::present;
        pool.for_chunks(m_cells / 8, 1 << 12, [&](int thread, size_t begin, size_t end) {
            for (size_t block = begin; block < end; ++block) {
                uint64_t bytes;
                std::memcpy(&bytes, m_state.get() + 8 * block, 8);
                for (uint64_t present = bytes & present_bits; present; present &= present - 1)
                    fn(thread, static_cast<uint32_t>(8 * block + std::countr_zero(present) / 8));
            }
        });
    }

    // The same for the cells of one dimension only (the others are not visited): in a row of
    // fixed y and z, they are every other cell, from an odd or an even x.
    template <class Fn>
    void for_each_cell_of_dimension(WorkerPool& pool, int dimension, Fn&& fn) const {
        const glm::ivec3 k = khalimsky_dims();
        pool.for_chunks(static_cast<size_t>(k.z), 2, [&](int thread, size_t begin, size_t end) {
            for (int c = static_cast<int>(begin); c < static_cast<int>(end); ++c) {
                for (int b = 0; b < k.y; ++b) {
                    const int first = dimension - (b & 1) - (c & 1);  // x odd (1) or even (0)
                    if (first != 0 && first != 1) continue;
                    uint32_t i = index({first, b, c});
                    for (int a = first; a < k.x; a += 2, i += 8) fn(thread, i, glm::ivec3(a, b, c));
                }
            }
        });
    }

private:
    // Every cell written: present where a voxel of void_mask (null: none) is void and touches
    // it; the padding is 0.
    CellGrid(glm::ivec3 voxel_dims, const uint8_t* void_mask, WorkerPool& pool);
    // Row (b, c) of the unpadded grid; row_or: scratch of voxel_dims.x bytes.
    void fill_row(int b, int c, const uint8_t* void_mask, std::vector<uint8_t>& row_or);
    void build_tables();
    glm::ivec3 blocks() const { return m_voxel_dims + 2; }  // per axis, padding included

    glm::ivec3 m_voxel_dims{0};
    size_t m_cells = 0;
    std::array<int64_t, 3> m_block_stride{};  // 8 cells per block
    std::unique_ptr<uint8_t[]> m_state;
    std::array<CellNeighbours, 8> m_tables{};
};

}  // namespace vkskel::skeleton
