#version 460
#extension GL_GOOGLE_include_directive : require
// Material evaluation at each path vertex: next-event estimation (a light sample, its shadow ray
// carrying the MIS-weighted contribution), then the next direction from the direction sampler,
// Russian roulette, and the continuing path back into the ray queue.
#include "wf_common.glsl"

// The skeleton lobes at a vertex: toward each guided light's importance point of the node,
// weighted by the light's choice probability; a light is left out where its point lies below
// the surface or (optionally) is not visible. No lobe at all: the BRDF alone (c = 0).
GuideLobe guide_at(uint path, SurfaceHit hit, vec3 side_normal, Frame frame) {
    GuideLobe g = guide_lobe_none();
    if (!RENDER_GUIDED) return g;
    int node = guide_node(hit.position, side_normal);
    if (node < 0) return g;
    uint lights = params.guide_dims.w;
    for (uint l = 0u; l < lights; ++l) {
        vec4 point = texel_vec4(importance_texels, uint(node) * lights + l);
        vec3 to = point.xyz - hit.position;
        if (point.w == 0.0f || dot(to, side_normal) <= 0.0f) continue;
        vec3 origin = offset_origin(hit.position, hit.geometric_normal, to);
        bool test = (params.image.w & RENDER_GUIDE_VISIBILITY) != 0u;
        if (test && trace_occluded(path, ALPHA_RAY_GUIDE, origin, point.xyz - origin, 0.999f)) continue;
        guide_add_lobe(g, frame_to_local(frame, normalize(to)), params.guide_weights[l]);
    }
    g.exponent = params.guide_settings.y;
    g.probability = params.guide_settings.x;
    return g;
}

// Chooses a light with probability proportional to its power (binary search of the CDF held
// in p2.w).
uint choose_light(float u) {
    uint lo = 0u, hi = params.limits.y - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (u < light_cdf(mid)) hi = mid; else lo = mid + 1u;
    }
    return lo;
}

// A light sample seen from a surface point: the direction towards it, the point (unless it is
// at infinity), the arriving radiance divided by the sample's probability (choice included),
// and its solid-angle density for MIS (0 for the delta lights: BRDF sampling never hits them).
struct LightSample {
    vec3 wi;
    vec3 point;
    bool at_infinity;
    vec3 value;
    float pdf;
};

LightSample no_light_sample() {
    LightSample ls;
    ls.wi = vec3(0.0f, 0.0f, 1.0f);
    ls.point = vec3(0.0f);
    ls.at_infinity = false;
    ls.value = vec3(0.0f);
    ls.pdf = 0.0f;
    return ls;
}

// A uniform point on an emissive triangle; its radiance is the emission times the emissive
// texture at the point's uv, times the expected opacity of an alpha-tested emitter (what the
// rays that hit it see on average).
LightSample sample_emissive_triangle(Light light, vec3 position, vec2 u) {
    LightSample ls = no_light_sample();
    vec3 b = sample_uniform_triangle(u);
    ls.point = b.x * light.p0.xyz + b.y * light.p1.xyz + b.z * light.p2.xyz;
    vec3 to_light = ls.point - position;
    float distance_sq = dot(to_light, to_light);
    if (!(distance_sq > 0.0f)) return ls;
    ls.wi = to_light * inversesqrt(distance_sq);
    vec3 light_normal = normalize(cross(light.p1.xyz - light.p0.xyz, light.p2.xyz - light.p0.xyz));
    float cos_light = -dot(ls.wi, light_normal);
    bool two_sided = (light.info.y & MATERIAL_DOUBLE_SIDED) != 0u;
    if (cos_light <= 0.0f && !two_sided) return ls;
    Material m = load_material(light.info.w);
    vec2 uv0 = triangle_uv0(light.info.z, b.yz);
    vec2 uv1 = material_uv1(m, light.info.z, b.yz);
    vec3 le = textured_emission(m, uv0, uv1);
    if (SCENE_ALPHA_TESTED && (light.info.y & (MATERIAL_ALPHA_MASK | MATERIAL_ALPHA_BLEND)) != 0u)
        le *= material_coverage(m, material_alpha(m, uv0, uv1));
    ls.pdf = pdf_area_to_solid_angle(light.p1.w / light.p0.w, distance_sq, abs(cos_light));
    if (ls.pdf > 0.0f) ls.value = le / ls.pdf;
    return ls;
}

// KHR_lights_punctual: a point or spot light of radiant intensity I gives I / r^2 (a spot
// times its smooth angular attenuation); a directional light gives its irradiance.
LightSample sample_punctual_light(Light light, vec3 position) {
    LightSample ls = no_light_sample();
    float probability = light.p1.w;
    if (!(probability > 0.0f)) return ls;  // a light of no power, picked by the CDF's rounding
    if (light.info.x == LIGHT_DIRECTIONAL) {
        ls.wi = -light.p1.xyz;
        ls.at_infinity = true;
        ls.value = light.radiance.rgb / probability;
        return ls;
    }
    vec3 to_light = light.p0.xyz - position;
    float distance_sq = dot(to_light, to_light);
    if (!(distance_sq > 0.0f)) return ls;
    ls.point = light.p0.xyz;
    ls.wi = to_light * inversesqrt(distance_sq);
    float attenuation = 1.0f;
    if (light.info.x == LIGHT_SPOT)
        attenuation = sqr(clamp(dot(light.p1.xyz, -ls.wi) * light.p2.x + light.p2.y, 0.0f, 1.0f));
    ls.value = light.radiance.rgb * (attenuation / (distance_sq * probability));
    return ls;
}

// Whether a direction lies on the same side of the geometric surface as of the shading one:
// reflection above both, transmission below both; anything else would leak light.
bool same_side(vec3 wi, vec3 side_normal, vec3 wi_local) {
    return (dot(wi, side_normal) > 0.0f) == (wi_local.z > 0.0f);
}

// The material at a hit, textured; a volume seen from inside has the inverse relative index of
// refraction (the convention of shared/btdf.h).
Material material_at(SurfaceHit hit, Material untextured) {
    Material m = textured_material(untextured, hit.uv0, hit.uv1);
    if (!hit.front_face && !material_thin_walled(m)) m.params.z = 1.0f / m.params.z;
    return m;
}

// One light sample: a shadow ray toward a power-chosen light, carrying the MIS-weighted
// contribution (weight 1 for delta lights).
void sample_light(uint path, SurfaceHit hit, Frame frame, vec3 wo_local, Material m,
                  GuideLobe guide, vec3 side_normal, vec3 throughput) {
    Light light = load_light(choose_light(path_random(path, DIM_LIGHT_CHOICE)));
    bool triangle = SCENE_TRIANGLE_LIGHTS && (!SCENE_PUNCTUAL_LIGHTS || light.info.x == LIGHT_TRIANGLE);
    LightSample ls = triangle ? sample_emissive_triangle(light, hit.position, path_random2(path, DIM_LIGHT_POINT))
                              : sample_punctual_light(light, hit.position);
    if (max3(ls.value) <= 0.0f) return;
    vec3 wi_local = frame_to_local(frame, ls.wi);
    if (!same_side(ls.wi, side_normal, wi_local)) return;
    vec3 f = brdf_eval(m, wo_local, wi_local) * abs(wi_local.z);
    if (max3(f) <= 0.0f) return;
    float weight = ls.pdf > 0.0f ? power_heuristic(ls.pdf, direction_pdf(m, wo_local, wi_local, guide)) : 1.0f;
    ShadowRay ray;
    ray.origin = vec4(offset_origin(hit.position, hit.geometric_normal, ls.wi), FLOAT_MAX);
    ray.direction = vec4(ls.wi, uintBitsToFloat(path));
    if (!ls.at_infinity) {
        ray.origin.w = length(ls.point - ray.origin.xyz) * (1.0f - 1e-4f);
        ray.direction.xyz = normalize(ls.point - ray.origin.xyz);
    }
    ray.contribution = vec4(throughput * f * ls.value * weight, 0.0f);
    push_shadow(ray);
}

// Russian roulette from bounce limits.z on: survive with probability min(max throughput, 0.95)
// and divide by it, which keeps the estimate unbiased.
bool survives_roulette(uint path, INOUT(vec3) throughput) {
    if (pc.bounce < params.limits.z) return true;
    float q = min(max3(throughput), 0.95f);
    if (path_random(path, DIM_ROULETTE) >= q) return false;
    throughput /= q;
    return true;
}

void main() {
    uint entry = queue_entry(QUEUE_MATERIAL);
    if (entry == INVALID_INDEX) return;
    uint path = queued_path(QUEUE_MATERIAL, entry);
    PathState state = load_path(path);
    Material untextured;
    SurfaceHit hit = surface_hit(state, untextured);
    Material m = material_at(hit, untextured);
    vec3 wo = -state.direction.xyz;
    vec3 side_normal = hit.front_face ? hit.geometric_normal : -hit.geometric_normal;
    vec3 interpolated = shading_normal_at(hit, untextured);
    vec3 shading_normal = hit.front_face ? interpolated : -interpolated;
    Frame frame = frame_from_normal(shading_normal);
    vec3 wo_local = frame_to_local(frame, wo);
    vec3 throughput = state.throughput.rgb * segment_transmittance(hit, untextured, state.hit.x);
    GuideLobe guide = guide_at(path, hit, side_normal, frame);

    if ((params.image.w & RENDER_NEE) != 0u && params.limits.y > 0u)
        sample_light(path, hit, frame, wo_local, m, guide, side_normal, throughput);

    vec3 u = vec3(path_random(path, DIM_DIRECTION), path_random2(path, DIM_DIRECTION + 1u));
    DirectionSample s = sample_direction(m, wo_local, guide, u);
    vec3 wi = frame_to_world(frame, s.wi);
    if (s.pdf <= 0.0f || max3(s.weight) <= 0.0f || !same_side(wi, side_normal, s.wi)) return;
    throughput *= s.weight;
    if (!survives_roulette(path, throughput)) return;

    uint flags = s.is_delta ? PATH_SPECULAR_BOUNCE : 0u;
    paths[path].origin = vec4(offset_origin(hit.position, hit.geometric_normal, wi), s.pdf);
    paths[path].direction = vec4(wi, uintBitsToFloat(flags));
    paths[path].throughput = vec4(throughput, 0.0f);
    push_ray(path);
}
