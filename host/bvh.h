#pragma once
// The scene's triangles in a binned-SAH BVH, flattened into the layout of shaders/shared/bvh.h
// (uploaded as is), and the CPU traversal: the same code as the kernels run.
#include <cfloat>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "shared/bvh.h"

namespace vkskel {

// The most triangles in one leaf; the SAH makes most leaves smaller. Three, not more: a SIMD
// machine that runs loops under a mask (lavapipe) tests as many triangles as the largest leaf
// among its lanes, and the long quads of walls made leaves of four that most rays test in full.
inline constexpr uint32_t kBvhMaxLeafSize = 3;
static_assert(kBvhMaxLeafSize <= 3, "a node stores leaf sizes in 2 bits (shared/bvh.h)");

struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, 1.0f};  // need not be unit; t is in units of it
    float tmin = 0.0f;
    float tmax = FLT_MAX;
};

struct Hit {
    float t = FLT_MAX;
    uint32_t triangle = shared::INVALID_INDEX;  // in BVH order
    glm::vec2 barycentrics{0.0f};               // weights of vertices 1 and 2
};

struct Bvh {
    std::vector<shared::BvhNode> nodes;          // GPU-ready; never empty
    std::vector<shared::BvhTriangle> triangles;  // reordered geometry, GPU-ready
    std::vector<uint32_t> triangle_order;        // BVH triangle i = input triangle order[i]

    shared::BvhView view() const { return {nodes.data(), triangles.data()}; }
};

// Builds the BVH of a triangle soup: 3 world-space positions per triangle. Every triangle is
// kept, degenerate and duplicate ones included; one with a non-finite vertex is stored
// collapsed to the origin, so it is never hit.
// Throws std::invalid_argument when positions.size() is not a multiple of 3.
Bvh build_bvh(std::span<const glm::vec3> positions);

// The closest hit in (ray.tmin, ray.tmax).
bool intersect_closest(const Bvh& bvh, const Ray& ray, Hit& hit);

// Whether any triangle is hit in (ray.tmin, ray.tmax).
bool occluded(const Bvh& bvh, const Ray& ray);

// The ray in the layout of the bvh_trace kernel.
shared::BvhRay to_shared(const Ray& ray);

}  // namespace vkskel
