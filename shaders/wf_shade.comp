#version 460
#extension GL_GOOGLE_include_directive : require
// Material evaluation at each path vertex: next-event estimation (a light sample, its shadow ray
// carrying the MIS-weighted contribution), then the next direction from the direction sampler,
// Russian roulette, and the continuing path back into the ray queue.
#include "wf_common.glsl"

// The skeleton lobes at a vertex: toward each guided light's importance point of the node,
// weighted by the light's choice probability; a light is left out where its point lies below
// the surface or (optionally) is not visible. No lobe at all: the BRDF alone (c = 0).
GuideLobe guide_at(SurfaceHit hit, vec3 side_normal, Frame frame) {
    GuideLobe g = guide_lobe_none();
    if ((params.image.w & RENDER_GUIDE) == 0u) return g;
    int node = guide_node(hit.position, side_normal);
    if (node < 0) return g;
    uint lights = params.guide_dims.w;
    for (uint l = 0u; l < lights; ++l) {
        vec4 point = importance[uint(node) * lights + l];
        vec3 to = point.xyz - hit.position;
        if (point.w == 0.0f || dot(to, side_normal) <= 0.0f) continue;
        vec3 origin = offset_origin(hit.position, hit.geometric_normal, to);
        bool test = (params.image.w & RENDER_GUIDE_VISIBILITY) != 0u;
        if (test && trace_occluded(origin, point.xyz - origin, 0.999f)) continue;
        guide_add_lobe(g, frame_to_local(frame, normalize(to)), params.guide_weights[l]);
    }
    g.exponent = params.guide_settings.y;
    g.probability = params.guide_settings.x;
    return g;
}

// Chooses an emissive triangle with probability proportional to its power (binary search of
// the CDF held in radiance.w).
uint choose_light(float u) {
    uint lo = 0u, hi = params.limits.y - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (u < lights[mid].radiance.w) hi = mid; else lo = mid + 1u;
    }
    return lo;
}

// One light sample: a shadow ray toward a point on a power-chosen emissive triangle.
void sample_light(uint path, SurfaceHit hit, Frame frame, vec3 wo_local, Material m,
                  GuideLobe guide, vec3 side_normal, vec3 throughput) {
    EmissiveTriangle light = lights[choose_light(path_random(path, DIM_LIGHT_CHOICE))];
    vec3 point = sample_triangle_point(light.p0.xyz, light.p1.xyz, light.p2.xyz,
                                       path_random2(path, DIM_LIGHT_POINT));
    vec3 to_light = point - hit.position;
    float distance_sq = dot(to_light, to_light);
    vec3 wi = to_light * inversesqrt(distance_sq);
    vec3 light_normal = normalize(cross(light.p1.xyz - light.p0.xyz, light.p2.xyz - light.p0.xyz));
    float cos_light = -dot(wi, light_normal);
    bool two_sided = (floatBitsToUint(light.p2.w) & MATERIAL_DOUBLE_SIDED) != 0u;
    if (cos_light <= 0.0f && !two_sided) return;
    if (dot(wi, side_normal) <= 0.0f) return;  // below the geometric surface
    vec3 wi_local = frame_to_local(frame, wi);
    vec3 f = brdf_eval(m, wo_local, wi_local) * max(wi_local.z, 0.0f);
    if (max3(f) <= 0.0f) return;
    float pdf_light = pdf_area_to_solid_angle(light.p1.w / light.p0.w, distance_sq, abs(cos_light));
    float weight = power_heuristic(pdf_light, direction_pdf(m, wo_local, wi_local, guide));
    ShadowRay ray;
    ray.origin = vec4(offset_origin(hit.position, hit.geometric_normal, wi), 0.0f);
    ray.origin.w = length(point - ray.origin.xyz) * (1.0f - 1e-4f);
    ray.direction = vec4(normalize(point - ray.origin.xyz), uintBitsToFloat(path));
    ray.contribution = vec4(throughput * f * light.radiance.rgb * (weight / pdf_light), 0.0f);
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
    uint path = material_queue[entry];
    PathState state = paths[path];
    SurfaceHit hit = surface_hit(state);
    Material m = materials[hit.material];
    vec3 wo = -state.direction.xyz;
    vec3 side_normal = hit.front_face ? hit.geometric_normal : -hit.geometric_normal;
    vec3 shading_normal = hit.front_face ? hit.shading_normal : -hit.shading_normal;
    Frame frame = frame_from_normal(shading_normal);
    vec3 wo_local = frame_to_local(frame, wo);
    vec3 throughput = state.throughput.rgb;
    GuideLobe guide = guide_at(hit, side_normal, frame);

    if ((params.image.w & RENDER_NEE) != 0u && params.limits.y > 0u)
        sample_light(path, hit, frame, wo_local, m, guide, side_normal, throughput);

    vec3 u = vec3(path_random(path, DIM_DIRECTION), path_random2(path, DIM_DIRECTION + 1u));
    DirectionSample s = sample_direction(m, wo_local, guide, u);
    vec3 wi = frame_to_world(frame, s.wi);
    if (s.pdf <= 0.0f || max3(s.weight) <= 0.0f || dot(wi, side_normal) <= 0.0f) return;
    throughput *= s.weight;
    if (!survives_roulette(path, throughput)) return;

    uint flags = s.is_delta ? PATH_SPECULAR_BOUNCE : 0u;
    paths[path].origin = vec4(offset_origin(hit.position, hit.geometric_normal, wi), s.pdf);
    paths[path].direction = vec4(wi, uintBitsToFloat(flags));
    paths[path].throughput = vec4(throughput, 0.0f);
    push_ray(path);
}
