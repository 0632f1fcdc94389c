#version 460
#extension GL_GOOGLE_include_directive : require
// Emitter hits: the emitted radiance reached by the traced ray, weighted by MIS against the
// light sampling done at the previous vertex.
#include "wf_common.glsl"

// Solid-angle pdf with which next-event estimation would have chosen this point.
float light_pdf(SurfaceHit hit, float distance, vec3 direction) {
    Light light = load_light(hit.light);
    float cos_light = abs(dot(hit.geometric_normal, direction));
    return pdf_area_to_solid_angle(light.p1.w / light.p0.w, distance * distance, cos_light);
}

// Emitted radiance (emission times the emissive texture at the hit's uv), MIS-weighted; the
// hit's triangle is a light (wf_hits queued it for that).
vec3 emitted(SurfaceHit hit, Material m, PathState state) {
    bool two_sided = (floatBitsToUint(m.params.w) & MATERIAL_DOUBLE_SIDED) != 0u;
    if (!hit.front_face && !two_sided) return vec3(0.0f);
    vec3 le = textured_emission(m, hit.uv0, hit.uv1);
    bool specular = (floatBitsToUint(state.direction.w) & PATH_SPECULAR_BOUNCE) != 0u;
    if (specular || (params.image.w & RENDER_NEE) == 0u) return le;
    float weight = power_heuristic(state.origin.w, light_pdf(hit, state.hit.x, state.direction.xyz));
    return weight * le;
}

void main() {
    uint entry = queue_entry(QUEUE_EMITTER);
    if (entry == INVALID_INDEX) return;
    uint path = queued_path(QUEUE_EMITTER, entry);
    PathState state = load_path(path);
    Material m;
    SurfaceHit hit = surface_hit(state, m);
    vec3 throughput = state.throughput.rgb * segment_transmittance(hit, m, state.hit.x);
    add_radiance(path, throughput * emitted(hit, m, state));
}
