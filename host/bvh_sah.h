#pragma once
// The binned-SAH binary tree (Wald 2007: centroids binned per axis, the cheapest plane by the
// surface area heuristic) that host/bvh.cpp collapses into the GPU layout.
#include <array>
#include <cfloat>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel::sah {

// Axis-aligned bounds; empty when lo > hi.
struct Box {
    glm::vec3 lo{FLT_MAX};
    glm::vec3 hi{-FLT_MAX};

    void grow(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void grow(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x; }
    float half_area() const {
        if (empty()) return 0.0f;
        glm::vec3 d = hi - lo;
        return d.x * d.y + d.y * d.z + d.z * d.x;
    }
};

// A node of the binary tree: a leaf (count > 0) with triangles [first, first + count), or an
// interior node with children left and right.
struct Node {
    Box box;
    uint32_t first_or_left = 0;
    uint32_t right = 0;
    uint32_t count = 0;

    bool leaf() const { return count > 0; }
};

// The tree over triangles reordered so that every leaf owns a contiguous run.
struct Tree {
    std::vector<Node> nodes;
    uint32_t root = 0;
    std::vector<uint32_t> order;  // position i of the runs = input triangle order[i]
};

// Builds the tree of a triangle soup (3 positions per triangle), with at most max_leaf
// triangles per leaf and interior nodes at most max_depth deep (the root is at depth 0).
Tree build_tree(std::span<const glm::vec3> positions, uint32_t max_leaf, uint32_t max_depth);

// The triangle's corners, collapsed to the origin when any is not finite.
std::array<glm::vec3, 3> corners(std::span<const glm::vec3> positions, size_t triangle);

}  // namespace vkskel::sah
