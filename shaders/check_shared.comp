// Compiles the shared RNG, sampling, BRDF and direction headers as GLSL: every function is
// called once, so a construct that only C++ accepts fails the build. Never dispatched.
#version 460
#extension GL_GOOGLE_include_directive : require
#include "shared/direction.h"
#include "shared/rng.h"

layout(local_size_x = 1) in;

layout(std430, set = 0, binding = 0) buffer CheckOut { vec4 values[]; };

// The RNG: both entry points and the key helpers.
vec4 check_rng() {
    RngKey key = rng_key(1u, 2u, 3u, 4u);
    float a = rng_next(key);
    vec2 b = rng_next2(key);
    vec3 c = rng_next3(key);
    vec2 d = rng_float2(1u, 2u, 3u, 4u, 5u);
    float e = rng_float(1u, 2u, 3u, 4u, 5u);
    return vec4(a + b.x + c.x, d, e + float(rng_hash(1u, 2u, 3u, 4u, 5u) & 1u));
}

// Every warp and its pdf.
vec4 check_sampling(vec2 u) {
    Frame f = frame_from_normal(normalize(vec3(0.3f, -0.2f, 0.9f)));
    vec3 w = frame_to_local(f, frame_to_world(f, sample_uniform_sphere(u)));
    float s = uniform_sphere_pdf();
    s += uniform_hemisphere_pdf(sample_uniform_hemisphere(u));
    s += cosine_hemisphere_pdf(sample_cosine_hemisphere(u));
    s += uniform_cone_pdf(sample_uniform_cone(u, 0.5f), 0.5f);
    s += power_cosine_pdf(sample_power_cosine(u, 8.0f).z, 8.0f);
    s += power_cosine_around_pdf(f.n, sample_power_cosine_around(f.n, 8.0f, u), 8.0f);
    vec3 p = sample_triangle_point(vec3(0.0f), vec3(1.0f, 0.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f), u);
    s += uniform_triangle_pdf(vec3(0.0f), vec3(1.0f, 0.0f, 0.0f), vec3(0.0f, 1.0f, 0.0f));
    s += sample_uniform_triangle(u).x + pdf_area_to_solid_angle(2.0f, 4.0f, 0.5f);
    vec3 wo = normalize(vec3(0.5f, 0.0f, 0.5f));
    vec3 h = sample_ggx_vndf(wo, 0.2f, u);
    s += ggx_vndf_pdf(wo, h, 0.2f) + ggx_reflection_pdf(wo, reflect_about(wo, h), 0.2f);
    s += power_heuristic(1.0f, 2.0f);
    return vec4(w + p, s);
}

// The BRDF and the direction mixture.
vec4 check_brdf(vec3 u) {
    Material m;
    m.base_color = vec4(0.8f, 0.5f, 0.2f, 1.0f);
    m.emission = vec4(0.0f);
    m.specular = vec4(1.0f, 1.0f, 1.0f, 1.0f);
    m.params = vec4(0.5f, 0.3f, 1.5f, 0.0f);
    vec3 wo = normalize(vec3(0.2f, 0.1f, 0.9f));
    BrdfSample b = brdf_sample(m, wo, u);
    vec3 f = brdf_eval(m, wo, b.wi) * brdf_pdf(m, wo, b.wi);
    GuideLobe g = guide_lobe(vec3(0.0f, 0.0f, 1.0f), 4.0f, 0.5f);
    DirectionSample d = sample_direction(m, wo, g, u);
    float p = direction_pdf(m, wo, d.wi, guide_lobe_none()) + (d.is_delta || b.is_delta ? 1.0f : 0.0f);
    return vec4(f + b.weight + d.weight, p + d.pdf + b.pdf);
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    vec3 u = vec3(rng_float(0u, i, 0u, 0u, 0u), rng_float2(0u, i, 0u, 0u, 1u));
    values[4u * i + 0u] = check_rng();
    values[4u * i + 1u] = check_sampling(vec2(u.x, u.y));
    values[4u * i + 2u] = check_brdf(u);
}
