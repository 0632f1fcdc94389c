#include "skeleton/node_grid.h"

#include <array>
#include <atomic>
#include <cstdlib>

#include "skeleton/error.h"

namespace vkskel::skeleton {

namespace {

// A voxel's label: a node's index, or unassigned, or blocked (off the void). A voxel reached
// in the BFS level being built carries that level's tag, so that another parent of the same
// level with a smaller node can still take it; levels alternate between two tags, and a voxel
// drops its tag when its turn as a parent comes. Unassigned is above every tagged label.
constexpr uint32_t k_node_bits = 0x1FFFFFFFu;
constexpr uint32_t k_tag_bits = 0x60000000u;
constexpr uint32_t k_unassigned = 0x7FFFFFFFu;
constexpr uint32_t k_blocked = 0xFFFFFFFFu;
// Levels smaller than this are spread by one thread.
constexpr size_t k_parallel_min = 4096;

constexpr uint32_t level_tag(size_t level) {
    return level & 1 ? 0x40000000u : 0x20000000u;
}

// Labels on the grid padded by one blocked voxel per side, so BFS steps need no bounds check.
class PaddedLabels {
public:
    PaddedLabels(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask, WorkerPool& pool)
        : m_grid(grid),
          m_dims(grid.dims + 2),
          m_labels(static_cast<size_t>(m_dims.x) * m_dims.y * m_dims.z, k_blocked) {
        PerThread<size_t> counts(static_cast<size_t>(pool.size()), 0);
        for_each_row(pool, [&](int thread, size_t row, size_t padded_row) {
            for (int x = 0; x < grid.dims.x; ++x) {
                const uint8_t in_void = void_mask[row + x];
                if (in_void) m_labels[padded_row + x] = k_unassigned;
                counts[thread] += in_void;
            }
        });
        for (size_t t = 0; t < counts.size(); ++t) m_void_voxels += counts[t];
    }
    size_t void_voxels() const { return m_void_voxels; }
    size_t index(glm::ivec3 v) const {
        return static_cast<size_t>(v.x + 1) +
               static_cast<size_t>(m_dims.x) *
                   (static_cast<size_t>(v.y + 1) +
                    static_cast<size_t>(m_dims.y) * static_cast<size_t>(v.z + 1));
    }
    int64_t stride(int axis) const {
        return axis == 0 ? 1 : axis == 1 ? m_dims.x : static_cast<int64_t>(m_dims.x) * m_dims.y;
    }
    uint32_t& operator[](size_t i) { return m_labels[i]; }
    std::atomic_ref<uint32_t> atomic(size_t i) { return std::atomic_ref<uint32_t>(m_labels[i]); }

    // The labels on the unpadded grid: the node, or -1 where there is none.
    std::vector<int32_t> unpadded(WorkerPool& pool) {
        std::vector<int32_t> result(m_grid.voxel_count());
        for_each_row(pool, [&](int, size_t row, size_t padded_row) {
            for (int x = 0; x < m_grid.dims.x; ++x) {
                const uint32_t label = m_labels[padded_row + x];
                result[row + x] = label <= k_node_bits ? static_cast<int32_t>(label) : -1;
            }
        });
        return result;
    }

    int row_length() const { return m_grid.dims.x; }
    // Calls fn(thread, row, padded_row) for every x row of the grid: the index of its first
    // voxel in the grid and in the padded grid, planes split among the threads.
    template <class Fn>
    void for_each_row(WorkerPool& pool, Fn&& fn) {
        const glm::ivec3 d = m_grid.dims;
        pool.for_chunks(static_cast<size_t>(d.z), 8, [&](int thread, size_t begin, size_t end) {
            for (int z = static_cast<int>(begin); z < static_cast<int>(end); ++z)
                for (int y = 0; y < d.y; ++y) fn(thread, m_grid.index(0, y, z), index({0, y, z}));
        });
    }

private:
    VoxelGrid m_grid;
    glm::ivec3 m_dims;
    std::vector<uint32_t> m_labels;
    size_t m_void_voxels = 0;
};

// Gives w the label `want` when it is smaller than w's label u; true when w was unassigned
// (whoever takes it from there puts it on the next level). Threads reaching one voxel at once
// settle it with compare-and-swap.
template <bool Concurrent>
bool lower(PaddedLabels& labels, uint32_t w, uint32_t u, uint32_t want) {
    if constexpr (!Concurrent) {
        if (want >= u) return false;
        labels[w] = want;
        return u == k_unassigned;
    } else {
        std::atomic_ref<uint32_t> label = labels.atomic(w);
        while (want < u) {
            if (label.compare_exchange_weak(u, want, std::memory_order_relaxed))
                return u == k_unassigned;
        }
        return false;
    }
}

// The parents in [begin, end) of a level pass their node to the neighbours (given offsets) that
// are unassigned or reached in this level (tag) from a larger node; newly reached ones go to
// next.
template <bool Concurrent, size_t N>
void spread_parents(PaddedLabels& labels, const uint32_t* parents, size_t begin, size_t end,
                    const std::array<int64_t, N>& offsets, uint32_t tag,
                    std::vector<uint32_t>& next) {
    for (size_t n = begin; n < end; ++n) {
        const uint32_t v = parents[n];
        const uint32_t node = labels.atomic(v).load(std::memory_order_relaxed) & k_node_bits;
        labels.atomic(v).store(node, std::memory_order_relaxed);  // final now
#pragma GCC unroll 26
        for (int64_t o : offsets) {
            const uint32_t w = static_cast<uint32_t>(v + o);
            const uint32_t u = labels.atomic(w).load(std::memory_order_relaxed);
            if (u != k_unassigned && (u & k_tag_bits) != tag) continue;
            if (lower<Concurrent>(labels, w, u, node | tag)) next.push_back(w);
        }
    }
}

// The voxels of a BFS in the order it reached them: level L is voxels[starts[L], starts[L + 1]).
struct BfsOrder {
    std::vector<uint32_t> voxels;
    std::vector<size_t> starts;
};

// A labelled, untagged voxel that joins the BFS as a parent at a given level.
struct Joiner {
    size_t level;
    uint32_t voxel;
};

// Level-synchronous BFS from the joiners (sorted by level): a voxel takes the smallest node
// among its neighbours of the level before.
template <size_t N>
BfsOrder spread(PaddedLabels& labels, const std::vector<Joiner>& joiners,
                const std::array<int64_t, N>& offsets, WorkerPool& pool) {
    PerThread<std::vector<uint32_t>> next(static_cast<size_t>(pool.size()));
    BfsOrder order;
    order.voxels.reserve(labels.void_voxels());
    size_t joined = 0;
    auto join = [&](size_t level) {
        for (; joined < joiners.size() && joiners[joined].level == level; ++joined)
            order.voxels.push_back(joiners[joined].voxel);
    };
    order.starts.push_back(0);
    join(0);
    for (size_t level = 1; order.starts.back() < order.voxels.size() || joined < joiners.size();
         ++level) {
        const size_t first = order.starts.back(), count = order.voxels.size() - first;
        const uint32_t tag = level_tag(level);
        const bool concurrent = count >= k_parallel_min && pool.size() > 1;
        const uint32_t* parents = order.voxels.data() + first;
        pool.for_chunks(
            count, concurrent ? 0 : count + 1, [&](int thread, size_t begin, size_t end) {
                if (concurrent)
                    spread_parents<true>(labels, parents, begin, end, offsets, tag, next[thread]);
                else
                    spread_parents<false>(labels, parents, begin, end, offsets, tag, next[thread]);
            });
        order.starts.push_back(order.voxels.size());
        for (size_t t = 0; t < next.size(); ++t) {
            order.voxels.insert(order.voxels.end(), next[t].begin(), next[t].end());
            next[t].clear();
        }
        join(level);
    }
    order.starts.push_back(order.voxels.size());
    return order;
}

// Offsets to the 6 (N = 6) or the 26 (N = 26) neighbours of a voxel; a fixed count, so that
// the BFS's loop over them unrolls.
template <size_t N>
std::array<int64_t, N> neighbour_offsets(const PaddedLabels& labels) {
    static_assert(N == 6 || N == 26);
    std::array<int64_t, N> offsets{};
    size_t n = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int steps = std::abs(dx) + std::abs(dy) + std::abs(dz);
                if (steps == 0 || (N == 6 && steps > 1)) continue;
                offsets[n++] =
                    dx * labels.stride(0) + dy * labels.stride(1) + dz * labels.stride(2);
            }
    return offsets;
}

// Seeds: the void voxels around each node's vertex, a voxel shared by several nodes going to
// the first.
std::vector<Joiner> seed_nodes(PaddedLabels& labels, const VoxelGrid& grid,
                               const SkeletonGraph& graph) {
    std::vector<Joiner> seeds;
    for (size_t n = 0; n < graph.nodes.size(); ++n) {
        const glm::ivec3 corner = graph.nodes[n].vertex / 2;
        for (int dz = -1; dz <= 0; ++dz)
            for (int dy = -1; dy <= 0; ++dy)
                for (int dx = -1; dx <= 0; ++dx) {
                    const glm::ivec3 v = corner + glm::ivec3(dx, dy, dz);
                    if (!grid.contains(v)) continue;
                    const size_t i = labels.index(v);
                    if (labels[i] != k_unassigned) continue;
                    labels[i] = static_cast<uint32_t>(n);
                    seeds.push_back({0, static_cast<uint32_t>(i)});
                }
    }
    return seeds;
}

// The reached voxels next (26) to a void voxel that the BFS of `order` did not reach, each at
// its level in that BFS, in its order.
std::vector<Joiner> edges_of_unreached(PaddedLabels& labels, const BfsOrder& order,
                                       const std::array<int64_t, 26>& all, WorkerPool& pool) {
    // Mark them with a tag bit (no label is tagged after a BFS).
    constexpr uint32_t mark = level_tag(0);
    labels.for_each_row(pool, [&](int, size_t, size_t padded_row) {
        for (size_t w = padded_row; w < padded_row + labels.row_length(); ++w) {
            if (labels.atomic(w).load(std::memory_order_relaxed) != k_unassigned) continue;
            for (int64_t o : all) {
                const size_t v = static_cast<size_t>(static_cast<int64_t>(w) + o);
                const uint32_t u = labels.atomic(v).load(std::memory_order_relaxed);
                if (u <= k_node_bits) labels.atomic(v).store(u | mark, std::memory_order_relaxed);
            }
        }
    });
    // Collect them, level by level, and clear the marks.
    std::vector<Joiner> joiners;
    for (size_t level = 0; level + 1 < order.starts.size(); ++level)
        for (size_t p = order.starts[level]; p < order.starts[level + 1]; ++p) {
            const uint32_t v = order.voxels[p];
            if (!(labels[v] & mark)) continue;
            labels[v] &= k_node_bits;
            joiners.push_back({level, v});
        }
    return joiners;
}

}  // namespace

std::vector<int32_t> build_node_grid(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask,
                                     const SkeletonGraph& graph, WorkerPool& pool) {
    if (graph.nodes.size() > k_node_bits)
        throw SkeletonError(SkeletonError::Kind::too_large, "too many skeleton nodes");
    PaddedLabels labels(grid, void_mask, pool);
    // Geodesic 6-neighbour BFS from the nodes; then whatever it could not reach is reached by
    // 26-neighbour steps from the voxels next to it, each joining at its own distance.
    const auto six = neighbour_offsets<6>(labels);
    const auto all = neighbour_offsets<26>(labels);
    const BfsOrder order = spread(labels, seed_nodes(labels, grid, graph), six, pool);
    if (order.voxels.size() < labels.void_voxels())
        spread(labels, edges_of_unreached(labels, order, all, pool), all, pool);
    return labels.unpadded(pool);
}

}  // namespace vkskel::skeleton
