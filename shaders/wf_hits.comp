#version 460
#extension GL_GOOGLE_include_directive : require
// Where each traced ray goes: an escaping ray adds the background; a hit goes to the emitter
// queue when its triangle emits, and to the material queue while the path may bounce. Only the
// triangle's light index is read here: lavapipe runs every branch for every lane, so the work
// of the rare emitter hits has a kernel of its own (wf_emitters).
#include "wf_common.glsl"

bool hits_emitter(PathState state) {
    uint triangle = floatBitsToUint(state.hit.y);
    return SCENE_TRIANGLE_LIGHTS && floatBitsToUint(shading_uv2_ids(triangle).w) != INVALID_INDEX;
}

void main() {
    uint entry = queue_entry(QUEUE_RAY);
    if (entry == INVALID_INDEX) return;
    uint path = queued_path(QUEUE_RAY, entry);
    PathState state = load_path(path);
    // Escaped: the constant background (not light-sampled, so no MIS weight).
    if (state.hit.x < 0.0f) {
        add_radiance(path, state.throughput.rgb * params.background.rgb);
        return;
    }
    if (hits_emitter(state)) push_emitter(path);
    if (pc.bounce < params.limits.x) push_material(path);
}
