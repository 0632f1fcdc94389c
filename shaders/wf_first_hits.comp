#version 460
#extension GL_GOOGLE_include_directive : require
// The camera rays' hits, for the EXR's feature layers: albedo, depth, shading normal and the
// skeleton node the hit maps to (+1, 0 for none). Dispatched at bounce 0 only.
#include "wf_common.glsl"

void main() {
    uint entry = queue_entry(QUEUE_RAY);
    if (entry == INVALID_INDEX) return;
    uint path = queued_path(QUEUE_RAY, entry);
    PathState state = load_path(path);
    if (state.hit.x < 0.0f) return;
    Material m;
    SurfaceHit hit = surface_hit(state, m);
    vec3 albedo = m.base_color.rgb * texture_or_white(m.textures.x, hit.uv0, hit.uv1).rgb;
    paths[path].albedo = vec4(albedo, state.hit.x);
    vec3 side = hit.front_face ? hit.geometric_normal : -hit.geometric_normal;
    float node = float(guide_node(hit.position, side) + 1);
    paths[path].normal = vec4(shading_normal_at(hit, m), node);
}
