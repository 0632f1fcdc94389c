// The body of the bvh_trace kernels: traces a buffer of rays through the BVH and writes each
// closest hit (t, triangle in BVH order, barycentrics; triangle = INVALID_INDEX on a miss).
// Bindings (set 0): the BVH at 0 and 1 (see shared/bvh.h), rays at 2 (a texel buffer too with
// BVH_TEXEL_BUFFERS), hits at 3; the push constant is a BvhTracePush. Used by the GPU-vs-CPU
// hit test and the traversal benchmark.
#include "shared/bvh.h"

layout(local_size_x = BVH_TRACE_WORKGROUP_SIZE) in;

#ifdef BVH_TEXEL_BUFFERS
// The rays through a texel view too, as the wavefront reads its paths.
layout(set = 0, binding = BVH_TRACE_BINDING_RAYS) uniform usamplerBuffer ray_texels;

BvhRay load_ray(uint index) {
    int texel = int(BVH_RAY_TEXELS * index);
    vec4 origin = uintBitsToFloat(texelFetch(ray_texels, texel));
    vec4 direction = uintBitsToFloat(texelFetch(ray_texels, texel + 1));
    BvhRay ray;
    ray.origin = origin.xyz;
    ray.tmin = origin.w;
    ray.direction = direction.xyz;
    ray.tmax = direction.w;
    return ray;
}
#else
layout(set = 0, binding = BVH_TRACE_BINDING_RAYS, std430) readonly restrict buffer Rays {
    BvhRay rays[];
};

BvhRay load_ray(uint index) {
    return rays[index];
}
#endif

layout(set = 0, binding = BVH_TRACE_BINDING_HITS, std430) writeonly restrict buffer Hits {
    BvhHit hits[];
};
layout(push_constant) uniform Push {
    BvhTracePush push;
};

void main() {
    uint index = gl_GlobalInvocationID.x;
    if (index >= push.ray_count) return;
    BvhHit hit;
    bvh_intersect_closest(load_ray(index), hit);
    hits[index] = hit;
}
