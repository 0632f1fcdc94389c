// The body of the bvh_trace kernels: traces a buffer of rays through the BVH and writes each
// closest hit (t, triangle in BVH order, barycentrics; triangle = INVALID_INDEX on a miss).
// Bindings (set 0): the BVH at 0 and 1 (see shared/bvh.h), rays at 2, hits at 3; the push
// constant is a BvhTracePush. Used by the GPU-vs-CPU hit test and the traversal benchmark.
#include "shared/bvh.h"

layout(local_size_x = BVH_TRACE_WORKGROUP_SIZE) in;

layout(set = 0, binding = BVH_TRACE_BINDING_RAYS, std430) readonly restrict buffer Rays {
    BvhRay rays[];
};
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
    bvh_intersect_closest(rays[index], hit);
    hits[index] = hit;
}
