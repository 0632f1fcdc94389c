// The BVH as both the host and the kernels see it: the flattened layout (std430), its binding
// numbers, and the traversal, written once in the common subset of GLSL and C++ (prelude.h).
//
// Layout. A 4-wide BVH with quantised child bounds: one 48-byte node (three 16-byte fetches)
// tests four boxes, where a binary node with float bounds reads 8 words a box; on lavapipe
// each fetch is a call, and fetches are the main cost. Node 0 is the root. A node stores, for
// each of its (up to) four children c:
//   - its bounds, quantised to 8 bits per plane on a grid of the node: the min corner is
//     origin + q * 2^e per axis, q = byte c of lo.x / lo.y / lo.z (max corner: hi), and the
//     exponent fields e + 127 are the bytes 0..2 of `exponents`. Quantisation rounds outwards
//     from bounds already padded by 2^-20 of each coordinate (bvh.cpp), so rays lying in a
//     face still enter;
//   - what it is: an interior node where bit c of lo.w >> 28 is set, else a leaf of n =
//     bits 24 + 2c.. of `exponents` triangles, else (n = 0) an unused slot.
// A node's interior children are consecutive nodes from lo.w & BVH_NODE_FIRST_MASK on, and its
// leaves' triangles consecutive from hi.w on, both in slot order; bvh_child_refs turns them
// into references: a node index, or BVH_LEAF_BIT | count << BVH_LEAF_COUNT_SHIFT | first
// triangle for a leaf (count 0 for an unused slot). Leaves hold at most kBvhMaxLeafSize
// (host/bvh.h, at most 3) triangles.
//
// Buffer access. The traversal reads nodes and triangles through BVH_NODE(i) / BVH_TRIANGLE(i)
// (use these, not the arrays, in kernels too) and takes the BVH as its first parameter through
// BVH_PARAM, passed on with BVH_ARG:
//   - C++:  BVH_PARAM is `const BvhView& bvh,`; BVH_NODE(i) is bvh.nodes[i].
//   - GLSL: BVH_PARAM is empty; this header declares the two buffers itself, in set BVH_SET
//           (default 0; define it before the include to move them) at BVH_BINDING_NODES and
//           BVH_BINDING_TRIANGLES: storage buffers bvh_nodes[] / bvh_triangles[] by default, or,
//           with BVH_TEXEL_BUFFERS defined, uniform texel buffers (R32G32B32A32_UINT views of
//           the same bytes), about 1.6x faster on lavapipe. Check maxTexelBufferElements
//           (BVH_NODE_TEXELS a node, BVH_TRIANGLE_TEXELS a triangle; the spec only
//           guarantees 65536).
//
// Alpha. A triangle whose v0.w holds the bits of BVH_TRIANGLE_ALPHA (alpha MASK or BLEND) is
// asked, at each geometric hit, whether the ray stops there; a refusal lets the ray go on as if
// the triangle were not there, in closest-hit and any-hit traversal alike. Other triangles pay
// one bit test:
//   - C++:  BvhView::alpha (may be null: every triangle is opaque), called with alpha_context.
//   - GLSL: with BVH_ALPHA defined before the include, the includer defines
//           `bool bvh_alpha_accept(uint triangle, vec2 barycentrics)` (declared here); without
//           it the flag is ignored.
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

// The traversal stack: a node pushes at most three children, so a ray at depth d holds at most
// 3d + 3 entries; the builder keeps nodes at most (BVH_STACK_SIZE - 3) / 3 deep (the root is
// at depth 0), so it never overflows.
const uint BVH_STACK_SIZE = 64u;
const uint BVH_WIDTH = 4u;
// Child references: leaves have the top bit set, a 4-bit triangle count, a 27-bit first index.
const uint BVH_LEAF_BIT = 0x80000000u;
const uint BVH_LEAF_COUNT_SHIFT = 27u;
const uint BVH_LEAF_FIRST_MASK = 0x07ffffffu;
// BvhNode.lo.w: the first interior child's index below bit 28, the interior slots above.
const uint BVH_NODE_FIRST_MASK = 0x0fffffffu;
const uint BVH_INTERIOR_SHIFT = 28u;
// BvhNode.exponents: the leaf children's triangle counts, 2 bits a slot from bit 24 on.
const uint BVH_LEAF_COUNTS_SHIFT = 24u;
// Direction components smaller than this are replaced by it (keeping the sign) for the slab
// test, so that 1/d stays finite and no 0 * inf appears.
const float BVH_MIN_DIRECTION = 1e-37f;
// Ize's conservative slab test: the far distance is scaled by 1 + 2 gamma(3).
const float BVH_SLAB_SLACK = 1.0000004f;
// BvhTriangle.v0.w bits: the triangle takes the alpha test (see above).
const uint BVH_TRIANGLE_ALPHA = 1u;

// A node, a triangle and a ray in 16-byte texels, for the texel-buffer views of them.
const uint BVH_NODE_TEXELS = 3u;
const uint BVH_TRIANGLE_TEXELS = 3u;
const uint BVH_RAY_TEXELS = 2u;

// Four children: quantised bounds and what they are (see "Layout" above).
struct BvhNode {
    vec3 origin;     // the quantisation grid's origin (the children's min corner)
    uint exponents;  // bytes 0..2: float exponent fields of the x, y, z grid spacing; byte 3:
                     // the leaf children's triangle counts
    uvec4 lo;        // xyz: byte c = child c's min corner on the grid; w: first interior
                     // child, interior slots
    uvec4 hi;        // xyz: byte c = child c's max corner on the grid; w: first triangle
};

// One triangle in BVH order, world space.
struct BvhTriangle {
    vec4 v0;  // xyz vertex 0, w = bits(BVH_TRIANGLE_ALPHA or 0)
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
    uint triangle;      // in BVH order
    vec2 barycentrics;  // weights of vertices 1 and 2
};

// The push constants of the bvh_trace kernel.
struct BvhTracePush {
    uint ray_count;
};

// A node's grid and its children's planes in the order a ray meets them: per axis, byte c of
// near (far) is child c's plane that the ray crosses first (last): the min corner's where the
// direction is positive, the max corner's where it is negative.
struct BvhNodePlanes {
    vec3 origin;
    vec3 scale;
    uvec3 near;
    uvec3 far;
};

// A ray prepared for traversal: slab-test reciprocals and the watertight test's shear.
struct BvhRayState {
    vec3 origin;
    vec3 inv_direction;
    vec3 shear;  // (dx / dz, dy / dz, 1 / dz) in the permuted axes
    uint kx;
    uint ky;
    uint kz;  // the axis along which the direction is largest
    float tmin;
};

SHARED_END

// Buffer access, per language.
#ifdef __cplusplus
namespace vkskel::shared {
// Whether a ray stops at a hit of an alpha-tested triangle (see "Alpha" above).
using BvhAlphaTest = bool (*)(const void* context, uint triangle, vec2 barycentrics);

struct BvhView {
    const BvhNode* nodes;
    const BvhTriangle* triangles;
    BvhAlphaTest alpha = nullptr;  // null: every triangle is opaque
    const void* alpha_context = nullptr;
};
}  // namespace vkskel::shared
#define BVH_PARAM const BvhView &bvh,
#define BVH_ARG bvh,
#define BVH_NODE(i) bvh.nodes[i]
#define BVH_TRIANGLE(i) bvh.triangles[i]
#define BVH_PRECISE
// The traversal's helpers take structs by value, as GLSL must; inlined, the copies vanish.
#define BVH_INLINE [[gnu::always_inline]] inline
#define BVH_ALPHA_ACCEPT(triangle, barycentrics) \
    (bvh.alpha == nullptr || bvh.alpha(bvh.alpha_context, triangle, barycentrics))
#else
#ifndef BVH_SET
#define BVH_SET 0
#endif
#ifdef BVH_TEXEL_BUFFERS
// The same bytes through uniform texel buffers (VK_FORMAT_R32G32B32A32_UINT views), which
// lavapipe fetches with vector gathers; its storage buffer loads run one lane at a time.
layout(set = BVH_SET, binding = BVH_BINDING_NODES) uniform usamplerBuffer bvh_node_texels;
layout(set = BVH_SET, binding = BVH_BINDING_TRIANGLES) uniform usamplerBuffer bvh_triangle_texels;

BvhNode bvh_load_node(uint i) {
    int texel = int(BVH_NODE_TEXELS * i);
    uvec4 head = texelFetch(bvh_node_texels, texel);
    BvhNode node;
    node.origin = uintBitsToFloat(head.xyz);
    node.exponents = head.w;
    node.lo = texelFetch(bvh_node_texels, texel + 1);
    node.hi = texelFetch(bvh_node_texels, texel + 2);
    return node;
}

BvhTriangle bvh_load_triangle(uint i) {
    int texel = int(BVH_TRIANGLE_TEXELS * i);
    BvhTriangle triangle;
    triangle.v0 = uintBitsToFloat(texelFetch(bvh_triangle_texels, texel));
    triangle.v1 = uintBitsToFloat(texelFetch(bvh_triangle_texels, texel + 1));
    triangle.v2 = uintBitsToFloat(texelFetch(bvh_triangle_texels, texel + 2));
    return triangle;
}

#define BVH_NODE(i) bvh_load_node(i)
#define BVH_TRIANGLE(i) bvh_load_triangle(i)
#else
layout(set = BVH_SET, binding = BVH_BINDING_NODES, std430) readonly restrict buffer BvhNodes {
    BvhNode bvh_nodes[];
};
layout(set = BVH_SET, binding = BVH_BINDING_TRIANGLES, std430) readonly
    restrict buffer BvhTriangles {
    BvhTriangle bvh_triangles[];
};
#define BVH_NODE(i) bvh_nodes[i]
#define BVH_TRIANGLE(i) bvh_triangles[i]
#endif
#define BVH_PARAM
#define BVH_ARG
#define BVH_PRECISE precise
#define BVH_INLINE
#ifdef BVH_ALPHA
bool bvh_alpha_accept(uint triangle, vec2 barycentrics);
#define BVH_ALPHA_ACCEPT(triangle, barycentrics) bvh_alpha_accept(triangle, barycentrics)
#endif
#endif

SHARED_BEGIN

// x, or +-BVH_MIN_DIRECTION when x is smaller than that.
BVH_INLINE float bvh_nonzero(float x) {
    return abs(x) >= BVH_MIN_DIRECTION ? x : (x >= 0.0f ? BVH_MIN_DIRECTION : -BVH_MIN_DIRECTION);
}

BVH_INLINE BvhRayState bvh_ray_state(BvhRay ray) {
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
    r.inv_direction =
        vec3(1.0f / bvh_nonzero(d.x), 1.0f / bvh_nonzero(d.y), 1.0f / bvh_nonzero(d.z));
    r.shear = vec3(d[kx] / d[kz], d[ky] / d[kz], 1.0f / d[kz]);
    r.kx = kx;
    r.ky = ky;
    r.kz = kz;
    r.tmin = ray.tmin;
    return r;
}

// The grid spacing of a node's quantised bounds, per axis.
BVH_INLINE vec3 bvh_node_scale(uint exponents) {
    return vec3(uintBitsToFloat((exponents & 0xffu) << 23),
                uintBitsToFloat(((exponents >> 8) & 0xffu) << 23),
                uintBitsToFloat(((exponents >> 16) & 0xffu) << 23));
}

// The point on a node's grid whose coordinates are bytes c of `bytes` (one word per axis).
BVH_INLINE vec3 bvh_grid_point(vec3 origin, vec3 scale, uvec3 bytes, uint c) {
    return origin + vec3((bytes >> (8u * c)) & 0xffu) * scale;
}

// Child c's bounds, decoded from the node's grid (scale = bvh_node_scale(node.exponents)).
BVH_INLINE void bvh_child_bounds(BvhNode node, vec3 scale, uint c, OUT(vec3) lo, OUT(vec3) hi) {
    lo = bvh_grid_point(node.origin, scale, uvec3(node.lo), c);
    hi = bvh_grid_point(node.origin, scale, uvec3(node.hi), c);
}

// The node's planes ordered for the ray: one select per axis serves all four children, and the
// slab test needs no min/max to order each child's two distances.
BVH_INLINE BvhNodePlanes bvh_node_planes(BvhNode node, BvhRayState r) {
    BvhNodePlanes p;
    p.origin = node.origin;
    p.scale = bvh_node_scale(node.exponents);
    bvec3 positive = greaterThanEqual(r.inv_direction, vec3(0.0f));
    p.near = uvec3(positive.x ? node.lo.x : node.hi.x, positive.y ? node.lo.y : node.hi.y,
                   positive.z ? node.lo.z : node.hi.z);
    p.far = uvec3(positive.x ? node.hi.x : node.lo.x, positive.y ? node.hi.y : node.lo.y,
                  positive.z ? node.hi.z : node.lo.z);
    return p;
}

BVH_INLINE bool bvh_is_leaf(uint ref) {
    return (ref & BVH_LEAF_BIT) != 0u;
}

// The references of a node's four children (see "Layout" above), decoded from the first
// interior child, the first triangle and what each slot holds.
BVH_INLINE uvec4 bvh_child_refs(BvhNode node) {
    uint next_node = node.lo.w & BVH_NODE_FIRST_MASK;
    uint next_triangle = node.hi.w;
    uvec4 refs;
    for (uint c = 0u; c < BVH_WIDTH; ++c) {
        bool interior = ((node.lo.w >> (BVH_INTERIOR_SHIFT + c)) & 1u) != 0u;
        uint count = interior ? 0u : (node.exponents >> (BVH_LEAF_COUNTS_SHIFT + 2u * c)) & 3u;
        uint leaf = count > 0u ? BVH_LEAF_BIT | (count << BVH_LEAF_COUNT_SHIFT) | next_triangle
                               : BVH_LEAF_BIT;
        refs[c] = interior ? next_node : leaf;
        next_node += interior ? 1u : 0u;
        next_triangle += count;
    }
    return refs;
}

// Watertight ray-triangle test; on a hit in (r.tmin, tmax) sets t and the barycentrics.
BVH_INLINE bool bvh_triangle_hit(BvhTriangle tri, BvhRayState r, float tmax, OUT(float) t,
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
    // The distance from the normalised barycentrics (no overflow for far-away triangles);
    // written so that a NaN anywhere rejects the hit.
    vec3 weights = vec3(u, v, w) * (1.0f / det);
    float t_hit = dot(weights, vec3(a[r.kz], b[r.kz], c[r.kz])) * r.shear.z;
    if (!(t_hit > r.tmin && t_hit < tmax)) return false;
    t = t_hit;
    barycentrics = vec2(weights.y, weights.z);
    return true;
}

// Intersects the triangles [first, first + count), count >= 1; any_hit stops at the first one
// found. The test comes before the loop condition: on SIMD machines that run loops under a
// mask, a loop that tests first runs one more (masked-off) iteration.
BVH_INLINE bool bvh_leaf_hit(BVH_PARAM uint first, uint count, BvhRayState r, bool any_hit,
                             INOUT(BvhHit) hit) {
    bool found = false;
    uint i = first;
    do {
        BvhTriangle triangle = BVH_TRIANGLE(i);
        float t;
        vec2 barycentrics;
        bool accept = bvh_triangle_hit(triangle, r, hit.t, t, barycentrics);
#ifdef BVH_ALPHA_ACCEPT
        // An alpha-tested triangle may let the ray through.
        bool alpha_tested = (floatBitsToUint(triangle.v0.w) & BVH_TRIANGLE_ALPHA) != 0u;
        if (accept && alpha_tested) accept = BVH_ALPHA_ACCEPT(i, barycentrics);
#endif
        if (accept) {
            hit.t = t;
            hit.triangle = i;
            hit.barycentrics = barycentrics;
            found = true;
            if (any_hit) break;
        }
    } while (++i < first + count);
    return found;
}

// Puts the child with the smaller entry distance first.
BVH_INLINE void bvh_order(INOUT(float) entry_a, INOUT(uint) ref_a, INOUT(float) entry_b,
                          INOUT(uint) ref_b) {
    if (entry_b < entry_a) {
        float entry = entry_a;
        uint ref = ref_a;
        entry_a = entry_b;
        ref_a = ref_b;
        entry_b = entry;
        ref_b = ref;
    }
}

// The larger and the smaller of two distances, as a compare and a select: no distance in the
// slab test is NaN, and SIMD compilers wrap min/max in code that handles NaN.
BVH_INLINE float bvh_max(float a, float b) {
    return a >= b ? a : b;
}
BVH_INLINE float bvh_min(float a, float b) {
    return a <= b ? a : b;
}

// Child c's entry distance, or FLOAT_MAX when the ray misses it: the slab test within
// [r.tmin, tmax], its far distance scaled by 1 + 2 gamma(3) (Ize's conservative test). An
// unused slot (reference BVH_LEAF_BIT) is not told apart: the traversal takes that reference
// for "nothing".
BVH_INLINE float bvh_child_entry(BvhNodePlanes p, uint c, BvhRayState r, float tmax) {
    vec3 near = bvh_grid_point(p.origin, p.scale, p.near, c);
    vec3 far = bvh_grid_point(p.origin, p.scale, p.far, c);
    vec3 t_near = (near - r.origin) * r.inv_direction;
    vec3 t_far = (far - r.origin) * r.inv_direction;
    float t_enter = bvh_max(bvh_max(t_near.x, t_near.y), bvh_max(t_near.z, r.tmin));
    float t_exit = bvh_min(bvh_min(t_far.x, t_far.y), t_far.z) * BVH_SLAB_SLACK;
    return t_enter <= bvh_min(t_exit, tmax) ? t_enter : FLOAT_MAX;
}

// The children of a node that the ray enters, nearest first: entry distances (FLOAT_MAX for
// the children it misses, which sort last) and references.
struct BvhEntered {
    vec4 entry;
    uvec4 ref;
};

// Tests the four children of a node and sorts them by entry distance (a sorting network).
BVH_INLINE BvhEntered bvh_enter_children(BvhNode node, BvhRayState r, float tmax) {
    BvhNodePlanes planes = bvh_node_planes(node, r);
    float e0 = bvh_child_entry(planes, 0u, r, tmax);
    float e1 = bvh_child_entry(planes, 1u, r, tmax);
    float e2 = bvh_child_entry(planes, 2u, r, tmax);
    float e3 = bvh_child_entry(planes, 3u, r, tmax);
    uvec4 refs = bvh_child_refs(node);
    uint c0 = refs.x;
    uint c1 = refs.y;
    uint c2 = refs.z;
    uint c3 = refs.w;
    bvh_order(e0, c0, e1, c1);
    bvh_order(e2, c2, e3, c3);
    bvh_order(e0, c0, e2, c2);
    bvh_order(e1, c1, e3, c3);
    bvh_order(e1, c1, e2, c2);
    BvhEntered entered;
    entered.entry = vec4(e0, e1, e2, e3);
    entered.ref = uvec4(c0, c1, c2, c3);
    return entered;
}

// Pops into `ref` the nearest pushed child that the ray still reaches before its closest hit so
// far, leaving it BVH_LEAF_BIT when none is left; ref must be BVH_LEAF_BIT before. A macro, as
// GLSL would copy arrays passed to a function.
#define BVH_POP(ref, stack_ref, stack_entry, stack_size, hit_t)                        \
    if ((stack_size) > 0u) {                                                           \
        do {                                                                           \
            --(stack_size);                                                            \
            if ((stack_entry)[stack_size] <= (hit_t)) (ref) = (stack_ref)[stack_size]; \
        } while ((ref) == BVH_LEAF_BIT && (stack_size) > 0u);                          \
    }

// Stack-based traversal, nearer children first; hit.t shrinks as hits are found. Written for
// SIMD machines that run every branch under a mask and every loop until no lane is left in it,
// each loop's body at least once (lavapipe): lanes descend through interior nodes together
// until each has reached a leaf (or run out of nodes), then all test their leaves together
// (while-while, Aila and Laine 2009), so a triangle test is rarely run for few lanes; every
// loop tests its condition at the end, since a test at the start costs one more masked-off
// pass of its body.
SHARED_INLINE bool bvh_traverse(BVH_PARAM BvhRay ray, bool any_hit, OUT(BvhHit) hit) {
    BvhRayState r = bvh_ray_state(ray);
    hit.t = ray.tmax;
    hit.triangle = INVALID_INDEX;
    hit.barycentrics = vec2(0.0f);
    uint stack_ref[BVH_STACK_SIZE];
    float stack_entry[BVH_STACK_SIZE];
    uint stack_size = 0u;
    uint ref = 0u;  // the root node; BVH_LEAF_BIT: nothing left to visit
    while (true) {
        // Descend to the next leaf: go on with the nearest child entered, push the others
        // (farthest first), pop when the node's children are all missed.
        if (!bvh_is_leaf(ref)) {
            do {
                BvhEntered entered = bvh_enter_children(BVH_NODE(ref), r, hit.t);
                for (int c = 3; c >= 1; --c) {
                    if (entered.entry[c] < FLOAT_MAX && stack_size < BVH_STACK_SIZE) {
                        stack_ref[stack_size] = entered.ref[c];
                        stack_entry[stack_size] = entered.entry[c];
                        ++stack_size;
                    }
                }
                ref = entered.entry.x < FLOAT_MAX ? entered.ref.x : BVH_LEAF_BIT;
                if (ref == BVH_LEAF_BIT) BVH_POP(ref, stack_ref, stack_entry, stack_size, hit.t);
            } while (!bvh_is_leaf(ref));
        }
        if (ref == BVH_LEAF_BIT) break;
        // Test the leaf's triangles, then pop the next child to visit.
        uint count = (ref >> BVH_LEAF_COUNT_SHIFT) & 0xfu;
        if (bvh_leaf_hit(BVH_ARG ref & BVH_LEAF_FIRST_MASK, count, r, any_hit, hit) && any_hit)
            break;
        ref = BVH_LEAF_BIT;
        BVH_POP(ref, stack_ref, stack_entry, stack_size, hit.t);
        if (ref == BVH_LEAF_BIT) break;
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
static_assert(sizeof(BvhNode) == 16 * BVH_NODE_TEXELS);
static_assert(offsetof(BvhNode, exponents) == 12 && offsetof(BvhNode, lo) == 16);
static_assert(offsetof(BvhNode, hi) == 32);
static_assert(sizeof(BvhTriangle) == 16 * BVH_TRIANGLE_TEXELS);
static_assert(offsetof(BvhTriangle, v1) == 16 && offsetof(BvhTriangle, v2) == 32);
static_assert(sizeof(BvhRay) == 16 * BVH_RAY_TEXELS);
static_assert(offsetof(BvhRay, tmin) == 12 && offsetof(BvhRay, direction) == 16);
static_assert(offsetof(BvhRay, tmax) == 28);
static_assert(sizeof(BvhHit) == 16);
static_assert(offsetof(BvhHit, triangle) == 4 && offsetof(BvhHit, barycentrics) == 8);
static_assert(sizeof(BvhTracePush) == 4);
}  // namespace vkskel::shared
#endif

#endif
