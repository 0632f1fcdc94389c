#pragma once
// The voxel grid over a scene: dimensions, the world position of voxel (0,0,0)'s min corner
// and the edge length of a voxel. Voxel arrays are x fastest: index = x + nx * (y + ny * z).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace vkskel::skeleton {

struct VoxelGrid {
    glm::ivec3 dims{0};
    glm::vec3 origin{0.0f};
    float voxel_size = 1.0f;

    size_t voxel_count() const {
        return static_cast<size_t>(dims.x) * static_cast<size_t>(dims.y) *
               static_cast<size_t>(dims.z);
    }
    size_t index(int x, int y, int z) const {
        return static_cast<size_t>(x) +
               static_cast<size_t>(dims.x) *
                   (static_cast<size_t>(y) + static_cast<size_t>(dims.y) * static_cast<size_t>(z));
    }
    size_t index(glm::ivec3 v) const { return index(v.x, v.y, v.z); }
    glm::ivec3 coords(size_t i) const {
        const size_t row = i / static_cast<size_t>(dims.x);
        return {static_cast<int>(i % static_cast<size_t>(dims.x)),
                static_cast<int>(row % static_cast<size_t>(dims.y)),
                static_cast<int>(row / static_cast<size_t>(dims.y))};
    }
    bool contains(glm::ivec3 v) const {
        return v.x >= 0 && v.y >= 0 && v.z >= 0 && v.x < dims.x && v.y < dims.y && v.z < dims.z;
    }
    // The voxel whose half-open box holds a world position (possibly outside the grid).
    glm::ivec3 voxel_of(glm::vec3 world) const {
        const glm::vec3 local = (world - origin) / voxel_size;
        return {static_cast<int>(std::floor(local.x)), static_cast<int>(std::floor(local.y)),
                static_cast<int>(std::floor(local.z))};
    }
    // World position of a grid corner (voxel (i,j,k)'s min corner is corner(i,j,k)).
    glm::vec3 corner(glm::vec3 v) const { return origin + v * voxel_size; }
    glm::vec3 voxel_center(glm::ivec3 v) const { return corner(glm::vec3(v) + 0.5f); }
};

}  // namespace vkskel::skeleton
