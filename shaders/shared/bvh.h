// The BVH as both the host and the kernels see it: the flattened layout (std430), its binding
// numbers, and the traversal, written once in the common subset of GLSL and C++ (prelude.h).
//
// Layout. A binary BVH stored as child pairs: each BvhNode holds the bounds and references of
// the two children of one interior node, so one 64-byte load tests two boxes. Node 0 holds the
// root's children (a tree that is a single leaf gets an empty second child). A child is either
//   - interior: count == BVH_INTERIOR, ref = index of the BvhNode that holds its own children;
//   - a leaf:   count = number of triangles (0 for an empty slot), ref = first triangle.
// Leaves own contiguous runs of BvhTriangle. Child bounds are padded outwards by a few ulps
// (see bvh.cpp) so that rays lying in a box face still enter the box.
//
// Buffer access. The traversal reads nodes and triangles through BVH_NODE(i) / BVH_TRIANGLE(i)
// and takes the BVH as its first parameter through BVH_PARAM, passed on with BVH_ARG:
//   - C++:  BVH_PARAM is `const BvhView& bvh,`; BVH_NODE(i) is bvh.nodes[i].
//   - GLSL: BVH_PARAM is empty; this header declares the two storage buffers itself
//           (set BVH_SET, default 0; bindings BVH_BINDING_NODES / BVH_BINDING_TRIANGLES)
//           as bvh_nodes[] and bvh_triangles[]. Define BVH_SET before the include to move them.
//
// Ray-triangle test: watertight (Woop, Benthin and Wald, JCGT 2013), without the double-
// precision fallback: a ray through a shared edge or vertex hits at least one of the triangles
// (edge functions equal to zero are accepted on both sides; `precise` forbids the FMA
// contraction that would break the symmetry). Triangles with coincident vertices are never
// hit, nor are triangles seen exactly edge-on. Barycentrics (u, v) weight vertices 1 and 2:
// p = (1 - u - v) v0 + u v1 + v v2. Hits are accepted for t in the open interval (tmin, tmax).
#ifndef VKSKEL_SHARED_BVH_H
#define VKSKEL_SHARED_BVH_H

#include "shared/prelude.h"

SHARED_BEGIN

// Descriptor bindings (set 0): the BVH, and the rays and hits of the bvh_trace kernel.
const uint BVH_BINDING_NODES = 0u;
const uint BVH_BINDING_TRIANGLES = 1u;
const uint BVH_TRACE_BINDING_RAYS = 2u;
const uint BVH_TRACE_BINDING_HITS = 3u;
const uint BVH_TRACE_WORKGROUP_SIZE = 64u;

// The builder keeps the tree at most this many child pairs deep, so the stack never overflows.
const uint BVH_STACK_SIZE = 32u;
// BvhNode count value of an interior child.
const uint BVH_INTERIOR = 0xffffffffu;
// Direction components smaller than this are replaced by it (keeping the sign) for the slab
// test, so that 1/d stays finite and no 0 * inf appears.
const float BVH_MIN_DIRECTION = 1e-37f;
// Ize's conservative slab test: the far distance is scaled by 1 + 2 gamma(3).
const float BVH_SLAB_SLACK = 1.0000004f;

// The two children of one interior node.
struct BvhNode {
    vec3 lo0;      // child 0 bounds min
    uint ref0;     // child 0: BvhNode index (interior) or first triangle (leaf)
    vec3 hi0;      // child 0 bounds max
    uint count0;   // child 0: triangle count, or BVH_INTERIOR
    vec3 lo1;
    uint ref1;
    vec3 hi1;
    uint count1;
};

// One triangle in BVH order, world space.
struct BvhTriangle {
    vec4 v0;       // xyz vertex 0, w unused
    vec4 v1;
    vec4 v2;
};

// A ray of the bvh_trace kernel.
struct BvhRay {
    vec3 origin;
    float tmin;
    vec3 direction;  // need not be unit; t is in units of it
    float tmax;
};

// A closest hit; triangle is INVALID_INDEX for a miss.
struct BvhHit {
    float t;
    uint triangle;       // in BVH order
    vec2 barycentrics;   // weights of vertices 1 and 2
};

// The push constants of the bvh_trace kernel.
struct BvhTracePush {
    uint ray_count;
};

// A ray prepared for traversal: slab-test reciprocals and the watertight test's shear.
struct BvhRayState {
    vec3 origin;
    vec3 inv_direction;
    vec3 shear;          // (dx / dz, dy / dz, 1 / dz) in the permuted axes
    uint kx;
    uint ky;
    uint kz;             // the axis along which the direction is largest
    float tmin;
};

SHARED_END

// Buffer access, per language.
#ifdef __cplusplus
namespace vkskel::shared {
struct BvhView {
    const BvhNode* nodes;
    const BvhTriangle* triangles;
};
}  // namespace vkskel::shared
#define BVH_PARAM const BvhView &bvh,
#define BVH_ARG bvh,
#define BVH_NODE(i) bvh.nodes[i]
#define BVH_TRIANGLE(i) bvh.triangles[i]
#define BVH_PRECISE
#else
#ifndef BVH_SET
#define BVH_SET 0
#endif
layout(set = BVH_SET, binding = BVH_BINDING_NODES, std430) readonly restrict buffer BvhNodes {
    BvhNode bvh_nodes[];
};
layout(set = BVH_SET, binding = BVH_BINDING_TRIANGLES, std430) readonly restrict
    buffer BvhTriangles {
    BvhTriangle bvh_triangles[];
};
#define BVH_PARAM
#define BVH_ARG
#define BVH_NODE(i) bvh_nodes[i]
#define BVH_TRIANGLE(i) bvh_triangles[i]
#define BVH_PRECISE precise
#endif

SHARED_BEGIN

// x, or +-BVH_MIN_DIRECTION when x is smaller than that.
SHARED_INLINE float bvh_nonzero(float x) {
    return abs(x) >= BVH_MIN_DIRECTION ? x : (x >= 0.0f ? BVH_MIN_DIRECTION : -BVH_MIN_DIRECTION);
}

SHARED_INLINE BvhRayState bvh_ray_state(BvhRay ray) {
    vec3 d = ray.direction;
    vec3 ad = abs(d);
    // The dominant axis becomes z; x and y follow it cyclically, swapped to keep the winding.
    uint kz = ad.x >= ad.y ? (ad.x >= ad.z ? 0u : 2u) : (ad.y >= ad.z ? 1u : 2u);
    uint kx = kz == 2u ? 0u : kz + 1u;
    uint ky = kx == 2u ? 0u : kx + 1u;
    if (d[kz] < 0.0f) {
        uint swap = kx;
        kx = ky;
        ky = swap;
    }
    BvhRayState r;
    r.origin = ray.origin;
    r.inv_direction = vec3(1.0f / bvh_nonzero(d.x), 1.0f / bvh_nonzero(d.y),
                           1.0f / bvh_nonzero(d.z));
    r.shear = vec3(d[kx] / d[kz], d[ky] / d[kz], 1.0f / d[kz]);
    r.kx = kx;
    r.ky = ky;
    r.kz = kz;
    r.tmin = ray.tmin;
    return r;
}

// Slab test against [lo, hi] within [r.tmin, tmax]; entry is where the ray enters the box.
SHARED_INLINE bool bvh_box_hit(vec3 lo, vec3 hi, BvhRayState r, float tmax, OUT(float) entry) {
    vec3 t0 = (lo - r.origin) * r.inv_direction;
    vec3 t1 = (hi - r.origin) * r.inv_direction;
    vec3 tn = min(t0, t1);
    vec3 tf = max(t0, t1);
    float t_enter = max(max(tn.x, tn.y), max(tn.z, r.tmin));
    float t_exit = min(min(tf.x, tf.y), tf.z) * BVH_SLAB_SLACK;
    entry = t_enter;
    return t_enter <= min(t_exit, tmax);
}

// Watertight ray-triangle test; on a hit in (r.tmin, tmax) sets t and the barycentrics.
SHARED_INLINE bool bvh_triangle_hit(BvhTriangle tri, BvhRayState r, float tmax, OUT(float) t,
                                    OUT(vec2) barycentrics) {
    // The vertices relative to the origin, sheared so that the ray runs along +z.
    vec3 a = vec3(tri.v0) - r.origin;
    vec3 b = vec3(tri.v1) - r.origin;
    vec3 c = vec3(tri.v2) - r.origin;
    float ax = a[r.kx] - r.shear.x * a[r.kz];
    float ay = a[r.ky] - r.shear.y * a[r.kz];
    float bx = b[r.kx] - r.shear.x * b[r.kz];
    float by = b[r.ky] - r.shear.y * b[r.kz];
    float cx = c[r.kx] - r.shear.x * c[r.kz];
    float cy = c[r.ky] - r.shear.y * c[r.kz];
    // Edge functions: the ray passes inside when none has a sign opposite to another.
    BVH_PRECISE float u = cx * by - cy * bx;
    BVH_PRECISE float v = ax * cy - ay * cx;
    BVH_PRECISE float w = bx * ay - by * ax;
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    float det = u + v + w;
    if (det == 0.0f) return false;
    // Scaled distance; written so that a NaN anywhere rejects the hit.
    float inv_det = 1.0f / det;
    float t_hit = (u * a[r.kz] + v * b[r.kz] + w * c[r.kz]) * r.shear.z * inv_det;
    if (!(t_hit > r.tmin && t_hit < tmax)) return false;
    t = t_hit;
    barycentrics = vec2(v * inv_det, w * inv_det);
    return true;
}

// Intersects the triangles [first, first + count); any_hit stops at the first one found.
SHARED_INLINE bool bvh_leaf_hit(BVH_PARAM uint first, uint count, BvhRayState r, bool any_hit,
                                INOUT(BvhHit) hit) {
    bool found = false;
    for (uint i = first; i < first + count; ++i) {
        float t;
        vec2 barycentrics;
        if (bvh_triangle_hit(BVH_TRIANGLE(i), r, hit.t, t, barycentrics)) {
            hit.t = t;
            hit.triangle = i;
            hit.barycentrics = barycentrics;
            found = true;
            if (any_hit) break;
        }
    }
    return found;
}

// Stack-based traversal, nearer child first; hit.t shrinks as hits are found.
SHARED_INLINE bool bvh_traverse(BVH_PARAM BvhRay ray, bool any_hit, OUT(BvhHit) hit) {
    BvhRayState r = bvh_ray_state(ray);
    hit.t = ray.tmax;
    hit.triangle = INVALID_INDEX;
    hit.barycentrics = vec2(0.0f);
    uint stack_node[BVH_STACK_SIZE];
    float stack_entry[BVH_STACK_SIZE];
    uint stack_size = 0u;
    uint node_index = 0u;
    while (true) {
        BvhNode node = BVH_NODE(node_index);
        float entry0;
        float entry1;
        bool visit0 = bvh_box_hit(node.lo0, node.hi0, r, hit.t, entry0);
        bool visit1 = bvh_box_hit(node.lo1, node.hi1, r, hit.t, entry1);
        // Leaves are intersected at once; only interior children are left to visit.
        if (visit0 && node.count0 != BVH_INTERIOR) {
            if (bvh_leaf_hit(BVH_ARG node.ref0, node.count0, r, any_hit, hit) && any_hit) break;
            visit0 = false;
        }
        if (visit1 && node.count1 != BVH_INTERIOR) {
            if (bvh_leaf_hit(BVH_ARG node.ref1, node.count1, r, any_hit, hit) && any_hit) break;
            visit1 = false;
        }
        // Descend into the nearer child, pushing the farther one.
        if (visit0 && visit1) {
            bool swap = entry1 < entry0;
            node_index = swap ? node.ref1 : node.ref0;
            if (stack_size < BVH_STACK_SIZE) {
                stack_node[stack_size] = swap ? node.ref0 : node.ref1;
                stack_entry[stack_size] = swap ? entry0 : entry1;
                ++stack_size;
            }
            continue;
        }
        if (visit0 || visit1) {
            node_index = visit0 ? node.ref0 : node.ref1;
            continue;
        }
        // Pop the next node that the ray still reaches before its closest hit so far.
        bool found = false;
        while (stack_size > 0u && !found) {
            --stack_size;
            node_index = stack_node[stack_size];
            found = stack_entry[stack_size] <= hit.t;
        }
        if (!found) break;
    }
    return hit.triangle != INVALID_INDEX;
}

// The closest hit in (ray.tmin, ray.tmax); hit.triangle is INVALID_INDEX on a miss.
SHARED_INLINE bool bvh_intersect_closest(BVH_PARAM BvhRay ray, OUT(BvhHit) hit) {
    return bvh_traverse(BVH_ARG ray, false, hit);
}

// Whether any triangle is hit in (ray.tmin, ray.tmax).
SHARED_INLINE bool bvh_occluded(BVH_PARAM BvhRay ray) {
    BvhHit hit;
    return bvh_traverse(BVH_ARG ray, true, hit);
}

SHARED_END

// Layout checks: C++ must place every field where std430 does.
#ifdef __cplusplus
#include <cstddef>
namespace vkskel::shared {
static_assert(sizeof(BvhNode) == 64);
static_assert(offsetof(BvhNode, lo0) == 0 && offsetof(BvhNode, ref0) == 12);
static_assert(offsetof(BvhNode, hi0) == 16 && offsetof(BvhNode, count0) == 28);
static_assert(offsetof(BvhNode, lo1) == 32 && offsetof(BvhNode, ref1) == 44);
static_assert(offsetof(BvhNode, hi1) == 48 && offsetof(BvhNode, count1) == 60);
static_assert(sizeof(BvhTriangle) == 48);
static_assert(offsetof(BvhTriangle, v1) == 16 && offsetof(BvhTriangle, v2) == 32);
static_assert(sizeof(BvhRay) == 32);
static_assert(offsetof(BvhRay, tmin) == 12 && offsetof(BvhRay, direction) == 16);
static_assert(offsetof(BvhRay, tmax) == 28);
static_assert(sizeof(BvhHit) == 16);
static_assert(offsetof(BvhHit, triangle) == 4 && offsetof(BvhHit, barycentrics) == 8);
static_assert(sizeof(BvhTracePush) == 4);
}  // namespace vkskel::shared
#endif

#endif
