#include "skeleton/node_grid.h"

#include <cstdlib>

namespace vkskel::skeleton {

namespace {

constexpr int32_t k_unassigned = -1;
constexpr int32_t k_blocked = -2;

// Labels on the grid padded by one blocked voxel per side, so BFS steps need no bounds check.
class PaddedLabels {
public:
    PaddedLabels(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask)
        : m_dims(grid.dims + 2),
          m_labels(static_cast<size_t>(m_dims.x) * m_dims.y * m_dims.z, k_blocked) {
        for (int z = 0; z < grid.dims.z; ++z) {
            for (int y = 0; y < grid.dims.y; ++y) {
                for (int x = 0; x < grid.dims.x; ++x) {
                    if (void_mask[grid.index(x, y, z)]) m_labels[index({x, y, z})] = k_unassigned;
                }
            }
        }
    }
    size_t index(glm::ivec3 v) const {
        return static_cast<size_t>(v.x + 1) +
               static_cast<size_t>(m_dims.x) *
                   (static_cast<size_t>(v.y + 1) +
                    static_cast<size_t>(m_dims.y) * static_cast<size_t>(v.z + 1));
    }
    int64_t stride(int axis) const {
        return axis == 0 ? 1 : axis == 1 ? m_dims.x : static_cast<int64_t>(m_dims.x) * m_dims.y;
    }
    int32_t& operator[](size_t i) { return m_labels[i]; }

private:
    glm::ivec3 m_dims;
    std::vector<int32_t> m_labels;
};

// BFS from the queue, labelling unassigned neighbours (given offsets) with their parent's node.
void spread(PaddedLabels& labels, std::vector<uint32_t>& queue,
            const std::vector<int64_t>& offsets) {
    for (size_t head = 0; head < queue.size(); ++head) {
        const uint32_t v = queue[head];
        const int32_t node = labels[v];
        for (int64_t o : offsets) {
            const uint32_t w = static_cast<uint32_t>(v + o);
            if (labels[w] != k_unassigned) continue;
            labels[w] = node;
            queue.push_back(w);
        }
    }
}

}  // namespace

std::vector<int32_t> build_node_grid(const VoxelGrid& grid, const std::vector<uint8_t>& void_mask,
                                     const SkeletonGraph& graph) {
    PaddedLabels labels(grid, void_mask);
    // Seeds: the void voxels around each node's vertex, first node first.
    std::vector<uint32_t> queue;
    for (size_t n = 0; n < graph.nodes.size(); ++n) {
        const glm::ivec3 corner = graph.nodes[n].vertex / 2;
        for (int dz = -1; dz <= 0; ++dz) {
            for (int dy = -1; dy <= 0; ++dy) {
                for (int dx = -1; dx <= 0; ++dx) {
                    const glm::ivec3 v = corner + glm::ivec3(dx, dy, dz);
                    if (!grid.contains(v)) continue;
                    const size_t i = labels.index(v);
                    if (labels[i] != k_unassigned) continue;
                    labels[i] = static_cast<int32_t>(n);
                    queue.push_back(static_cast<uint32_t>(i));
                }
            }
        }
    }
    // Geodesic 6-neighbour BFS, then a 26-neighbour pass for whatever it could not reach.
    std::vector<int64_t> six, all;
    for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int64_t o =
                    dx * labels.stride(0) + dy * labels.stride(1) + dz * labels.stride(2);
                if (o == 0) continue;
                all.push_back(o);
                if (std::abs(dx) + std::abs(dy) + std::abs(dz) == 1) six.push_back(o);
            }
        }
    }
    spread(labels, queue, six);
    size_t void_count = 0;
    for (uint8_t v : void_mask) void_count += v;
    if (queue.size() < void_count) spread(labels, queue, all);
    // Unpad.
    std::vector<int32_t> result(grid.voxel_count());
    for (int z = 0; z < grid.dims.z; ++z) {
        for (int y = 0; y < grid.dims.y; ++y) {
            for (int x = 0; x < grid.dims.x; ++x) {
                const int32_t label = labels[labels.index({x, y, z})];
                result[grid.index(x, y, z)] = label >= 0 ? label : -1;
            }
        }
    }
    return result;
}

}  // namespace vkskel::skeleton
