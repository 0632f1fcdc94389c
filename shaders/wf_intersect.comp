#version 460
#extension GL_GOOGLE_include_directive : require
// Closest hit for every ray in the ray queue; the hit (or a miss, t < 0) goes to the path.
#include "wf_common.glsl"

void main() {
    uint entry = queue_entry(QUEUE_RAY);
    if (entry == INVALID_INDEX) return;
    uint path = queued_path(QUEUE_RAY, entry);
    PathState state = load_path(path);
    paths[path].hit = trace_closest(path, state.origin.xyz, state.direction.xyz, FLOAT_MAX);
}
