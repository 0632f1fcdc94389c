#include "skeleton/betti.h"

#include <vector>

namespace vkskel::skeleton {

int64_t euler_characteristic(const CellGrid& grid, WorkerPool& pool) {
    const std::array<uint64_t, 4> n = grid.count_by_dimension(pool);
    return static_cast<int64_t>(n[0]) - static_cast<int64_t>(n[1]) + static_cast<int64_t>(n[2]) -
           static_cast<int64_t>(n[3]);
}

int64_t connected_components(const CellGrid& grid) {
    // Flood fill over present vertices through present edges (every cell holds a vertex).
    const glm::ivec3 k = grid.khalimsky_dims();
    const CellNeighbours& vertex = grid.neighbours_of_type(0);  // its cofaces: the edges
    std::vector<uint8_t> seen(grid.cell_count(), 0);
    std::vector<uint32_t> stack;
    int64_t components = 0;
    for (int c = 0; c < k.z; c += 2) {
        for (int b = 0; b < k.y; b += 2) {
            for (int a = 0; a < k.x; a += 2) {
                const uint32_t start = grid.index({a, b, c});
                if (seen[start] || !grid.present(start)) continue;
                ++components;
                seen[start] = 1;
                stack.assign(1, start);
                while (!stack.empty()) {
                    const uint32_t v = stack.back();
                    stack.pop_back();
                    for (int e = 0; e < vertex.coface_count; ++e) {
                        if (!grid.present(static_cast<uint32_t>(v + vertex.cofaces[e]))) continue;
                        const uint32_t w = static_cast<uint32_t>(
                            v + vertex.coface_sign[e] * grid.block_stride(vertex.coface_axis[e]));
                        if (!seen[w]) seen[w] = 1, stack.push_back(w);
                    }
                }
            }
        }
    }
    return components;
}

int64_t complement_components(const CellGrid& grid) {
    // Cubes at odd coordinates -1 .. 2n+1 (the padding ring is the outside), flood filled
    // through absent squares; an absent edge or vertex always has absent squares around it.
    const glm::ivec3 n = grid.voxel_dims() + 2;  // cubes per axis, padding included
    auto cube_cell = [&](glm::ivec3 c) { return grid.index(2 * c - 1); };
    const CellNeighbours& cube = grid.neighbours_of_type(7);  // its faces: -x, +x, -y, ...
    auto cube_id = [&](glm::ivec3 c) {
        return static_cast<size_t>(c.x) +
               static_cast<size_t>(n.x) *
                   (static_cast<size_t>(c.y) + static_cast<size_t>(n.y) * static_cast<size_t>(c.z));
    };
    std::vector<uint8_t> seen(static_cast<size_t>(n.x) * n.y * n.z, 0);
    std::vector<glm::ivec3> stack;
    int64_t components = 0;
    for (int z = 0; z < n.z; ++z) {
        for (int y = 0; y < n.y; ++y) {
            for (int x = 0; x < n.x; ++x) {
                const glm::ivec3 start(x, y, z);
                if (seen[cube_id(start)] || grid.present(cube_cell(start))) continue;
                ++components;
                seen[cube_id(start)] = 1;
                stack.assign(1, start);
                while (!stack.empty()) {
                    const glm::ivec3 c = stack.back();
                    stack.pop_back();
                    for (int axis = 0; axis < 3; ++axis) {
                        for (int sign : {-1, 1}) {
                            glm::ivec3 d = c;
                            d[axis] += sign;
                            if (d[axis] < 0 || d[axis] >= n[axis] || seen[cube_id(d)]) continue;
                            const uint32_t square = static_cast<uint32_t>(
                                cube_cell(c) + cube.faces[2 * axis + (sign > 0)]);
                            if (grid.present(square) || grid.present(cube_cell(d))) continue;
                            seen[cube_id(d)] = 1;
                            stack.push_back(d);
                        }
                    }
                }
            }
        }
    }
    return components;
}

Betti betti_numbers(const CellGrid& grid, WorkerPool& pool) {
    Betti result;
    result.euler = euler_characteristic(grid, pool);
    result.b[0] = connected_components(grid);
    result.b[2] = complement_components(grid) - 1;
    result.b[1] = result.b[0] + result.b[2] - result.euler;
    return result;
}

}  // namespace vkskel::skeleton
