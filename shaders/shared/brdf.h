// The glTF 2.0 metallic-roughness BRDF (specification, appendix B) with KHR_materials_specular
// and KHR_materials_ior: Lambert diffuse under a GGX specular layer with Smith height-correlated
// visibility and Schlick Fresnel, alpha = roughness^2.
//
// Conventions: everything is in the local shading frame, normal +z. wo points from the surface
// towards the viewer (the previous vertex), wi from the surface towards the light (the next
// vertex); both unit. f(wo, wi) is returned without the cosine. A direction on or below the
// surface (z <= 0) gives f = 0 and pdf = 0. Whether wi is on the same side of the geometric
// normal as of the shading normal is the caller's check.
#ifndef VKSKEL_SHARED_BRDF_H
#define VKSKEL_SHARED_BRDF_H

#include "shared/prelude.h"
#include "shared/sampling.h"
#include "shared/scene_types.h"

SHARED_BEGIN

// The smallest GGX alpha: below it the lobe is a mirror that float cannot resolve. Eval, pdf
// and sampling all use the clamped value, so they stay consistent.
const float BRDF_MIN_ALPHA = 1e-3f;

// The lobe probabilities stay in [min, 1 - min] when both lobes are present, which bounds the
// sample weight of either lobe by 1 / BRDF_MIN_LOBE_PROBABILITY.
const float BRDF_MIN_LOBE_PROBABILITY = 0.1f;

// One sampled direction: weight = f(wo, wi) cos(wi) / pdf, pdf = brdf_pdf(wo, wi) (solid angle).
// pdf = 0 means no direction (the sample failed: the path ends).
struct BrdfSample {
    vec3 wi;
    vec3 weight;
    float pdf;
    bool is_delta;  // false for this BRDF (alpha is clamped); kept for delta lobes to come
};

// The material resolved into what the lobes need.
struct BrdfParams {
    vec3 base_color;
    float metallic;
    float alpha;
    vec3 dielectric_f0;    // min(((ior - 1) / (ior + 1))^2 specularColor, 1) specular
    float dielectric_f90;  // specular
};

// Material (scene_types.h) -> BrdfParams, following KHR_materials_specular's definitions.
SHARED_INLINE BrdfParams brdf_params(Material m) {
    BrdfParams p;
    p.base_color = vec3(m.base_color.x, m.base_color.y, m.base_color.z);
    p.metallic = clamp(m.params.x, 0.0f, 1.0f);
    float roughness = clamp(m.params.y, 0.0f, 1.0f);
    p.alpha = max(roughness * roughness, BRDF_MIN_ALPHA);
    float ior = m.params.z;
    float f0_ior = sqr((ior - 1.0f) / (ior + 1.0f));
    vec3 specular_color = vec3(m.specular.x, m.specular.y, m.specular.z);
    p.dielectric_f0 = min(f0_ior * specular_color, vec3(1.0f)) * m.specular.w;
    p.dielectric_f90 = m.specular.w;
    return p;
}

// Schlick's weight (1 - |cos|)^5.
SHARED_INLINE float schlick_weight(float cos_theta) {
    float m = clamp(1.0f - abs(cos_theta), 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

// Smith height-correlated visibility V = G2 / (4 cos_o cos_i) for GGX.
SHARED_INLINE float ggx_visibility(float cos_o, float cos_i, float alpha) {
    float a2 = alpha * alpha;
    float lo = cos_i * sqrt(a2 + (1.0f - a2) * cos_o * cos_o);
    float li = cos_o * sqrt(a2 + (1.0f - a2) * cos_i * cos_i);
    float s = lo + li;
    return s > 0.0f ? 0.5f / s : 0.0f;
}

// f(wo, wi) from resolved parameters: mix(dielectric, metal, metallic) where
// dielectric = F_d specular + (1 - max(F_d)) base / pi, F_d = mix(f0, f90, w);
// metal = F_m specular, F_m = mix(base, 1, w); w = (1 - |wo.h|)^5.
SHARED_INLINE vec3 brdf_eval_params(BrdfParams p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return vec3(0.0f);
    vec3 h = normalize(wo + wi);
    float w = schlick_weight(dot(wo, h));
    float specular = ggx_d(h, p.alpha) * ggx_visibility(wo.z, wi.z, p.alpha);
    vec3 f_dielectric = mix(p.dielectric_f0, vec3(p.dielectric_f90), w);
    vec3 dielectric = f_dielectric * specular + (1.0f - max3(f_dielectric)) * INV_PI * p.base_color;
    vec3 metal = mix(p.base_color, vec3(1.0f), w) * specular;
    return mix(dielectric, metal, p.metallic);
}

// The probability of sampling the specular lobe: the Fresnel-weighted luminance of each
// lobe's albedo, estimated with the Fresnel weight at wo.z.
SHARED_INLINE float brdf_specular_probability(BrdfParams p, vec3 wo) {
    float m = p.metallic;
    bool has_specular = m > 0.0f || p.dielectric_f90 > 0.0f;
    bool has_diffuse = m < 1.0f && max3(p.base_color) > 0.0f;
    if (!has_specular) return 0.0f;
    if (!has_diffuse) return 1.0f;
    float w = schlick_weight(wo.z);
    vec3 f_dielectric = mix(p.dielectric_f0, vec3(p.dielectric_f90), w);
    vec3 f_metal = mix(p.base_color, vec3(1.0f), w);
    float specular = (1.0f - m) * luminance(f_dielectric) + m * luminance(f_metal);
    float diffuse = (1.0f - m) * (1.0f - max3(f_dielectric)) * luminance(p.base_color);
    float total = specular + diffuse;
    float ps = total > 0.0f ? specular / total : 0.5f;
    return clamp(ps, BRDF_MIN_LOBE_PROBABILITY, 1.0f - BRDF_MIN_LOBE_PROBABILITY);
}

// The mixture pdf of the two lobes, for any wi.
SHARED_INLINE float brdf_pdf_params(BrdfParams p, float specular_probability, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    float ps = specular_probability;
    return ps * ggx_reflection_pdf(wo, wi, p.alpha) + (1.0f - ps) * cosine_hemisphere_pdf(wi);
}

// f(wo, wi), without the cosine.
SHARED_INLINE vec3 brdf_eval(Material m, vec3 wo, vec3 wi) {
    return brdf_eval_params(brdf_params(m), wo, wi);
}

// The density with which brdf_sample produces wi (solid angle).
SHARED_INLINE float brdf_pdf(Material m, vec3 wo, vec3 wi) {
    BrdfParams p = brdf_params(m);
    return brdf_pdf_params(p, brdf_specular_probability(p, wo), wo, wi);
}

// Sample wi: u.x chooses the lobe (specular with brdf_specular_probability), (u.y, u.z) the
// direction: GGX visible normals reflected, or cosine-weighted for the diffuse lobe.
SHARED_INLINE BrdfSample brdf_sample(Material m, vec3 wo, vec3 u) {
    BrdfSample s;
    s.wi = vec3(0.0f, 0.0f, 1.0f);
    s.weight = vec3(0.0f);
    s.pdf = 0.0f;
    s.is_delta = false;
    if (wo.z <= 0.0f) return s;
    BrdfParams p = brdf_params(m);
    float ps = brdf_specular_probability(p, wo);
    vec2 v = vec2(u.y, u.z);
    // The chosen lobe gives the direction; the mixture pdf makes the estimate exact for any wi.
    vec3 wi =
        u.x < ps ? reflect_about(wo, sample_ggx_vndf(wo, p.alpha, v)) : sample_cosine_hemisphere(v);
    float pdf = brdf_pdf_params(p, ps, wo, wi);
    if (pdf <= 0.0f) return s;
    s.wi = wi;
    s.pdf = pdf;
    s.weight = brdf_eval_params(p, wo, wi) * (wi.z / pdf);
    return s;
}

SHARED_END

#endif
