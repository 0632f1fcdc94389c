#version 460
#extension GL_GOOGLE_include_directive : require
// Between stages: snapshot the counts of the queues in pc.queue_mask for their consumers,
// reset them for the producers, write their indirect dispatch sizes and add to the ray totals.
#include "wf_common.glsl"

// Adds n to the 64-bit (lo, hi) counter held in a uvec2.
uvec2 add64(uvec2 total, uint n) {
    uint lo = total.x + n;
    return uvec2(lo, total.y + (lo < n ? 1u : 0u));
}

void main() {
    if (gl_GlobalInvocationID.x != 0u) return;
    for (uint q = 0u; q < QUEUE_COUNT; ++q) {
        if ((pc.queue_mask & (1u << q)) == 0u) continue;
        uint n = queues.count[q];
        queues.snapshot[q] = n;
        queues.count[q] = 0u;
        queues.dispatch[q] = uvec4((n + WORKGROUP_SIZE - 1u) / WORKGROUP_SIZE, 1u, 1u, 0u);
        if (q == QUEUE_RAY) queues.totals.xy = add64(queues.totals.xy, n);
        if (q == QUEUE_SHADOW) queues.totals.zw = add64(queues.totals.zw, n);
    }
}
