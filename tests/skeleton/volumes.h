#pragma once
// Synthetic void volumes for the skeleton tests: each comes with the Betti numbers its void
// must have. A volume's outer layer of voxels is solid (the walls), and the outside of the grid
// is never void, as in a voxelized scene.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/grid.h"

namespace vkskel::skeleton::testing {

struct Volume {
    std::string name;
    VoxelGrid grid;
    std::vector<uint8_t> void_mask;
    std::array<int64_t, 3> betti{0, 0, 0};  // expected; {-1,...} when unknown
};

// A volume whose void is where is_void(x, y, z) holds, inside a one-voxel wall.
inline Volume make_volume(std::string name, glm::ivec3 dims, std::array<int64_t, 3> betti,
                          const std::function<bool(int, int, int)>& is_void) {
    Volume v;
    v.name = std::move(name);
    v.grid.dims = dims;
    v.grid.voxel_size = 0.1f;
    v.grid.origin = glm::vec3(-1.0f, 0.0f, 2.0f);
    v.void_mask.resize(v.grid.voxel_count());
    v.betti = betti;
    for (int z = 0; z < dims.z; ++z) {
        for (int y = 0; y < dims.y; ++y) {
            for (int x = 0; x < dims.x; ++x) {
                const bool inside =
                    x > 0 && y > 0 && z > 0 && x < dims.x - 1 && y < dims.y - 1 && z < dims.z - 1;
                v.void_mask[v.grid.index(x, y, z)] = inside && is_void(x, y, z);
            }
        }
    }
    return v;
}

inline bool in_box(int x, int y, int z, glm::ivec3 lo, glm::ivec3 hi) {
    return x >= lo.x && y >= lo.y && z >= lo.z && x <= hi.x && y <= hi.y && z <= hi.z;
}

// A box room with three boxes standing on the floor (y = 1).
inline Volume room_with_boxes(int n) {
    return make_volume("room with boxes", {n, n * 3 / 4, n}, {1, 0, 0}, [n](int x, int y, int z) {
        return !in_box(x, y, z, {3, 1, 3}, {n / 3, n / 4, n / 3}) &&
               !in_box(x, y, z, {n / 2, 1, n / 5}, {n - 5, n / 3, n / 2}) &&
               !in_box(x, y, z, {n / 4, 1, n * 2 / 3}, {n / 2, n / 5, n - 4});
    });
}

// Two rooms split by a wall at x = n/2, joined by a doorway.
inline Volume two_rooms(int n) {
    return make_volume("two rooms", {n, n / 2, n / 2}, {1, 0, 0}, [n](int x, int y, int z) {
        const bool wall = x == n / 2 || x == n / 2 + 1;
        const bool door = y < n / 3 && z >= n / 8 && z <= n / 4;
        return !wall || door;
    });
}

// A room with a solid torus floating in the middle (a tunnel and a cavity).
inline Volume room_with_torus(int n) {
    const float c = 0.5f * static_cast<float>(n), major = 0.25f * n, minor = 0.1f * n;
    return make_volume("room with torus", {n, n, n}, {1, 1, 1}, [=](int x, int y, int z) {
        const float px = x + 0.5f - c, py = y + 0.5f - c, pz = z + 0.5f - c;
        const float ring = std::sqrt(px * px + pz * pz) - major;
        return ring * ring + py * py > minor * minor;
    });
}

// A room with four pillars from floor to ceiling.
inline Volume four_pillars(int n) {
    return make_volume("four pillars", {n, n / 2, n}, {1, 4, 0}, [n](int x, int, int z) {
        for (int px : {n / 4, 3 * n / 4 - 2}) {
            for (int pz : {n / 4, 3 * n / 4 - 2}) {
                if (x >= px && x < px + 3 && z >= pz && z < pz + 3) return false;
            }
        }
        return true;
    });
}

// A flat maze of 3-voxel corridors: an outer loop split by a cross corridor (two loops), plus
// a dead end.
inline Volume corridor_maze(int n) {
    const int w = std::max(3, n / 16);
    return make_volume("corridor maze", {n, 2 + w + 2, n}, {1, 2, 0}, [=](int x, int y, int z) {
        if (y < 2 || y >= 2 + w) return false;
        const int lo = 2, hi = n - 3 - w;
        const bool ring_x = (z >= lo && z < lo + w) || (z > hi && z <= hi + w);
        const bool ring_z = (x >= lo && x < lo + w) || (x > hi && x <= hi + w);
        const bool in_ring = x >= lo && x <= hi + w && z >= lo && z <= hi + w && (ring_x || ring_z);
        const int mid = n / 2 - 1;
        const bool cross = x >= lo && x <= hi + w && z >= mid && z < mid + w;
        const bool dead_end = z >= lo && z < mid && x >= n / 3 && x < n / 3 + w && z > lo + w + 1;
        return in_ring || cross || dead_end;
    });
}

// A straight tube of circular section along x.
inline Volume tube(int length, float radius) {
    const int side = static_cast<int>(2 * radius) + 4;
    const float c = 0.5f * side;
    return make_volume("tube", {length, side, side}, {1, 0, 0}, [=](int, int y, int z) {
        const float dy = y + 0.5f - c, dz = z + 0.5f - c;
        return dy * dy + dz * dz <= radius * radius;
    });
}

// A flat slab: wide in x and z, thin in y.
inline Volume slab(int n, int thickness) {
    return make_volume("slab", {n, thickness + 2, n}, {1, 0, 0},
                       [](int, int, int) { return true; });
}

// A ball.
inline Volume ball(int n) {
    const float c = 0.5f * n, r = 0.5f * n - 1.5f;
    return make_volume("ball", {n, n, n}, {1, 0, 0}, [=](int x, int y, int z) {
        const glm::vec3 d(x + 0.5f - c, y + 0.5f - c, z + 0.5f - c);
        return glm::dot(d, d) <= r * r;
    });
}

// A union of random balls (Betti numbers unknown: compared between void and skeleton).
inline Volume random_blobs(int n, unsigned seed, int count = 12) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> position(2.0f, n - 2.0f), size(1.2f, n / 5.0f);
    std::vector<glm::vec4> balls;
    for (int b = 0; b < count; ++b)
        balls.push_back({position(random), position(random), position(random), size(random)});
    return make_volume(
        "random blobs " + std::to_string(seed), {n, n, n}, {-1, -1, -1}, [=](int x, int y, int z) {
            for (const glm::vec4& b : balls) {
                const glm::vec3 d = glm::vec3(x + 0.5f, y + 0.5f, z + 0.5f) - glm::vec3(b);
                if (glm::dot(d, d) <= b.w * b.w) return true;
            }
            return false;
        });
}

// Random voxels (each void with probability p): small, irregular complexes.
inline Volume random_voxels(glm::ivec3 dims, unsigned seed, float p) {
    std::mt19937 random(seed);
    std::bernoulli_distribution coin(p);
    std::vector<uint8_t> bits(static_cast<size_t>(dims.x) * dims.y * dims.z);
    for (uint8_t& b : bits) b = coin(random);
    return make_volume(
        "random voxels " + std::to_string(seed), dims, {-1, -1, -1}, [=](int x, int y, int z) {
            return bits[static_cast<size_t>(x) +
                        static_cast<size_t>(dims.x) *
                            (static_cast<size_t>(y) +
                             static_cast<size_t>(dims.y) * static_cast<size_t>(z))] != 0;
        });
}

}  // namespace vkskel::skeleton::testing
