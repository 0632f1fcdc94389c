#version 460
#extension GL_GOOGLE_include_directive : require
// Misses and emitter hits: the background reached by an escaping ray, emitted radiance reached
// by the traced ray, weighted by MIS against the light sampling done at the previous vertex; the
// first hit's albedo, normal and depth; the paths that go on enter the material queue.
#include "wf_common.glsl"

// Solid-angle pdf with which next-event estimation would have chosen this point.
float light_pdf(SurfaceHit hit, float distance, vec3 direction) {
    Light light = load_light(hit.light);
    float cos_light = abs(dot(hit.geometric_normal, direction));
    return pdf_area_to_solid_angle(light.p1.w / light.p0.w, distance * distance, cos_light);
}

// Emitted radiance (emission times the emissive texture at the hit's uv), MIS-weighted.
vec3 emitted(SurfaceHit hit, Material m, PathState state) {
    bool two_sided = (floatBitsToUint(m.params.w) & MATERIAL_DOUBLE_SIDED) != 0u;
    if (hit.light == INVALID_INDEX || (!hit.front_face && !two_sided)) return vec3(0.0f);
    vec3 le = textured_emission(m, hit.uv0, hit.uv1);
    bool specular = (floatBitsToUint(state.direction.w) & PATH_SPECULAR_BOUNCE) != 0u;
    if (specular || (params.image.w & RENDER_NEE) == 0u) return le;
    float weight = power_heuristic(state.origin.w, light_pdf(hit, state.hit.x, state.direction.xyz));
    return weight * le;
}

// The first hit's features: albedo, depth, normal, and the skeleton node it maps to (+1, 0 for
// none) for the EXR's skeleton layer.
void record_first_hit(uint path, SurfaceHit hit, Material m, float distance) {
    vec3 albedo = m.base_color.rgb * texture_or_white(m.textures.x, hit.uv0, hit.uv1).rgb;
    paths[path].albedo = vec4(albedo, distance);
    vec3 side = hit.front_face ? hit.geometric_normal : -hit.geometric_normal;
    float node = float(guide_node(hit.position, side) + 1);
    paths[path].normal = vec4(shading_normal_at(hit, m), node);
}

// Absorption inside a volume (KHR_materials_volume) along the segment that ends on its surface
// from inside, by Beer's law.
vec3 segment_transmittance(SurfaceHit hit, Material m, float distance) {
    if (hit.front_face || material_thin_walled(m)) return vec3(1.0f);
    return exp(-m.attenuation.rgb * distance);
}

void main() {
    uint entry = queue_entry(QUEUE_RAY);
    if (entry == INVALID_INDEX) return;
    uint path = ray_queue[entry];
    PathState state = load_path(path);
    // Escaped: the constant background (not light-sampled, so no MIS weight).
    if (state.hit.x < 0.0f) {
        paths[path].radiance.rgb += state.throughput.rgb * params.background.rgb;
        return;
    }
    Material m;
    SurfaceHit hit = surface_hit(state, m);
    if (pc.bounce == 0u) record_first_hit(path, hit, m, state.hit.x);
    state.throughput.rgb *= segment_transmittance(hit, m, state.hit.x);
    paths[path].throughput = state.throughput;
    paths[path].radiance.rgb += state.throughput.rgb * emitted(hit, m, state);
    if (pc.bounce < params.limits.x) push_material(path);
}
