// The glTF 2.0 metallic-roughness BSDF (specification, appendix B) with KHR_materials_specular,
// KHR_materials_ior, KHR_materials_transmission and KHR_materials_volume:
//   f = mix(dielectric, metal, metallic)
//   dielectric = F_d specular_brdf + (1 - max(F_d)) mix(diffuse_brdf, specular_btdf base,
//   transmission) metal = F_m specular_brdf
// specular_brdf: GGX (alpha = roughness^2) with Smith height-correlated visibility;
// diffuse_brdf: Lambert base / pi; specular_btdf (btdf.h): on a thin wall the reflection lobe
// mirrored through the surface, at a volume's boundary the refracting microfacet BTDF;
// F_d = mix(f0, f90, w), F_m = mix(base, 1, w), Schlick's w at the microfacet normal of each
// pair of directions (from the denser side of a volume: btdf.h's dielectric_schlick_weight).
//
// Conventions: everything is in the local shading frame, +z the shading normal turned to the side
// the ray arrived from, so wo.z > 0 (else f = 0, pdf = 0, no sample). wo points from the surface
// towards the viewer (the previous vertex), wi towards the light (the next vertex); both unit.
// wi.z > 0 is reflection, wi.z < 0 transmission. f(wo, wi) is returned without the cosine.
// Whether wi is on the side of the geometric normal that it should be is the caller's check.
//
// Material.params.z is eta, the relative index of refraction n_i / n_o seen from wo's side:
// the caller passes ior where wo lies outside a volume (front face) and 1 / ior inside (back
// face). A thin wall (MATERIAL_THIN_WALLED, or thickness factor transmission.z = 0) does not
// refract; only its f0 depends on the ior, the same for ior and 1 / ior.
//
// Radiance transport: refraction into a volume includes the radiance factor 1 / eta^2 (btdf.h),
// as paths from the camera need; a thin wall has the same medium on both sides and none.
//
// Delta lobes: a transmissive material (transmission > 0) with roughness^2 below BRDF_MIN_ALPHA
// is smooth: its specular reflection (metal included) and its transmission are delta lobes.
// Transmission through a volume with |eta - 1| < BTDF_STRAIGHT_ETA is a delta lobe at any
// roughness (no microfacet bends it). brdf_eval and brdf_pdf leave delta lobes out; brdf_sample
// returns them with is_delta, pdf = the discrete probability of choosing the lobe and
// weight = (f cos integrated over the lobe) / that probability. Opaque materials keep the
// clamped GGX lobe at roughness 0 (no delta lobe), as before transmission existed.
#ifndef VKSKEL_SHARED_BRDF_H
#define VKSKEL_SHARED_BRDF_H

#include "shared/btdf.h"
#include "shared/prelude.h"
#include "shared/sampling.h"
#include "shared/scene_types.h"

// The includer may define TRANSMISSION_ENABLED as a constant (a specialization constant in the
// kernels) that is false for a scene without transmissive materials: the transmission lobe then
// folds away.
#ifndef TRANSMISSION_ENABLED
#define TRANSMISSION_ENABLED true
#endif

SHARED_BEGIN

// The smallest GGX alpha: below it the lobe is a mirror that float cannot resolve. Eval, pdf
// and sampling all use the clamped value, so they stay consistent. Transmissive materials below
// it are smooth (delta lobes).
const float BRDF_MIN_ALPHA = 1e-3f;

// The probabilities of each choice between lobes (specular or base; transmission or diffuse)
// stay in [min, 1 - min] when both are present, which bounds the sample weights.
const float BRDF_MIN_LOBE_PROBABILITY = 0.1f;

// A volume boundary with |eta - 1| below this transmits straight through (a delta lobe): the
// refracted lobe is narrower than float resolves, and at eta = 1 it is a delta.
const float BTDF_STRAIGHT_ETA = 1e-3f;

// One sampled direction: weight = f(wo, wi) |cos(wi)| / pdf, pdf = brdf_pdf(wo, wi) (solid
// angle); for a delta lobe (is_delta) pdf is the probability of having chosen it and weight the
// lobe's f |cos| integral over it. pdf = 0 means no direction (the sample failed: the path ends).
struct BrdfSample {
    vec3 wi;
    vec3 weight;
    float pdf;
    bool is_delta;
};

// The material resolved into what the lobes need.
struct BrdfParams {
    vec3 base_color;
    float metallic;
    float alpha;
    vec3 dielectric_f0;       // min(((ior - 1) / (ior + 1))^2 specularColor, 1) specular
    float dielectric_f90;     // specular
    float transmission;       // KHR_materials_transmission factor in [0, 1]
    float eta;                // n_i / n_o seen from wo (params.z)
    bool thin_walled;         // no refraction: the transmission lobe is the mirrored reflection
    bool refracts;            // a volume boundary with eta away from 1: directions bend
    bool delta_reflection;    // smooth and transmissive: the specular reflection is a mirror
    bool delta_transmission;  // smooth and transmissive, or a volume with eta ~ 1
};

// Whether a material is a thin wall: flagged, without a volume's thickness, or with an ior
// that cannot refract (0, as KHR_materials_ior allows, or its reciprocal).
SHARED_INLINE bool material_thin_walled(Material m) {
    bool flagged = (floatBitsToUint(m.params.w) & MATERIAL_THIN_WALLED) != 0u;
    float eta = m.params.z;
    return flagged || m.transmission.z <= 0.0f || !(eta > 0.0f) || eta >= FLOAT_MAX;
}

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
    p.transmission = TRANSMISSION_ENABLED ? clamp(m.transmission.x, 0.0f, 1.0f) : 0.0f;
    p.eta = ior;
    p.thin_walled = material_thin_walled(m);
    p.refracts = !p.thin_walled && abs(ior - 1.0f) >= BTDF_STRAIGHT_ETA;
    bool is_smooth = p.transmission > 0.0f && roughness * roughness < BRDF_MIN_ALPHA;
    p.delta_reflection = is_smooth;
    p.delta_transmission = p.transmission > 0.0f && (is_smooth || (!p.thin_walled && !p.refracts));
    return p;
}

// The Schlick weight of the dielectric at a microfacet that wo meets at cosine cos_o.
SHARED_INLINE float dielectric_weight(BrdfParams p, float cos_o) {
    return p.refracts ? dielectric_schlick_weight(cos_o, p.eta) : schlick_weight(cos_o);
}

SHARED_INLINE vec3 dielectric_fresnel(BrdfParams p, float cos_o) {
    return mix(p.dielectric_f0, vec3(p.dielectric_f90), dielectric_weight(p, cos_o));
}

// F_d of a pair refracted into each other by a microfacet, from their cosines to it: Schlick's
// weight at the thinner side's, which one of them has (no Snell's law, whose cosine loses
// precision at grazing angles, and the same value from either side).
SHARED_INLINE vec3 dielectric_fresnel_refracted(BrdfParams p, float cos_o, float cos_i) {
    float cos_thin = p.eta >= 1.0f ? cos_o : cos_i;
    return mix(p.dielectric_f0, vec3(p.dielectric_f90), schlick_weight(cos_thin));
}

SHARED_INLINE vec3 metal_fresnel(BrdfParams p, float cos_o) {
    return mix(p.base_color, vec3(1.0f), schlick_weight(cos_o));
}

// Smith height-correlated visibility V = G2 / (4 cos_o cos_i) for GGX.
SHARED_INLINE float ggx_visibility(float cos_o, float cos_i, float alpha) {
    float a2 = alpha * alpha;
    float lo = cos_i * sqrt(a2 + (1.0f - a2) * cos_o * cos_o);
    float li = cos_o * sqrt(a2 + (1.0f - a2) * cos_i * cos_i);
    float s = lo + li;
    return s > 0.0f ? 0.5f / s : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// Evaluation

// f for wi.z > 0: F_d specular + (1 - max(F_d)) (1 - transmission) base / pi mixed with
// F_m specular by metallic; h = normalize(wo + wi). A delta reflection is left out.
SHARED_INLINE vec3 brdf_reflection_eval(BrdfParams p, vec3 wo, vec3 wi) {
    vec3 h = normalize(wo + wi);
    float cos_h = dot(wo, h);
    float specular =
        p.delta_reflection ? 0.0f : ggx_d(h, p.alpha) * ggx_visibility(wo.z, wi.z, p.alpha);
    vec3 f_dielectric = dielectric_fresnel(p, cos_h);
    vec3 dielectric = f_dielectric * specular +
                      (1.0f - max3(f_dielectric)) * (1.0f - p.transmission) * INV_PI * p.base_color;
    vec3 metal = metal_fresnel(p, cos_h) * specular;
    return mix(dielectric, metal, p.metallic);
}

// f for wi.z < 0: (1 - metallic) (1 - max(F_d)) transmission base specular_btdf, F_d at the
// microfacet normal that takes wo into wi. A delta transmission is left out.
SHARED_INLINE vec3 brdf_transmission_eval(BrdfParams p, vec3 wo, vec3 wi) {
    if (p.transmission <= 0.0f || p.delta_transmission) return vec3(0.0f);
    vec3 f_dielectric;
    float lobe;
    if (p.thin_walled) {
        f_dielectric = dielectric_fresnel(p, dot(wo, normalize(wo + mirror_z(wi))));
        lobe = ggx_thin_btdf(wo, wi, p.alpha);
    } else {
        vec3 h = refraction_half_vector(wo, wi, p.eta);
        f_dielectric = dielectric_fresnel_refracted(p, dot(wo, h), dot(wi, h));
        lobe = ggx_refraction_btdf(wo, wi, p.alpha, p.eta);
    }
    float weight = (1.0f - max3(f_dielectric)) * p.transmission * lobe;
    return (1.0f - p.metallic) * weight * p.base_color;
}

// f(wo, wi) from resolved parameters, for wi in either hemisphere.
SHARED_INLINE vec3 brdf_eval_params(BrdfParams p, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z == 0.0f) return vec3(0.0f);
    return wi.z > 0.0f ? brdf_reflection_eval(p, wo, wi) : brdf_transmission_eval(p, wo, wi);
}

// ---------------------------------------------------------------------------------------------
// Delta lobes: their f cos integrated over the lobe, and their direction

// The mirror reflection: F_d and F_m at wo.z, mixed by metallic.
SHARED_INLINE vec3 brdf_delta_reflection_value(BrdfParams p, vec3 wo) {
    return mix(dielectric_fresnel(p, wo.z), metal_fresnel(p, wo.z), p.metallic);
}

// The smooth transmission: (1 - metallic) (1 - max(F_d(wo.z))) transmission base, with the
// radiance factor 1 / eta^2 through a volume's boundary.
SHARED_INLINE vec3 brdf_delta_transmission_value(BrdfParams p, vec3 wo) {
    float radiance = p.thin_walled ? 1.0f : 1.0f / (p.eta * p.eta);
    float weight = (1.0f - max3(dielectric_fresnel(p, wo.z))) * p.transmission * radiance;
    return (1.0f - p.metallic) * weight * p.base_color;
}

// The smooth transmission's direction: straight through (-wo) where nothing refracts, else by
// Snell's law at the shading normal; false under total internal reflection.
SHARED_INLINE bool brdf_delta_transmission_direction(BrdfParams p, vec3 wo, OUT(vec3) wi) {
    if (!p.refracts) {
        wi = -wo;
        return true;
    }
    return refract_about(wo, vec3(0.0f, 0.0f, 1.0f), p.eta, wi);
}

// ---------------------------------------------------------------------------------------------
// Lobe choice and pdf

// Whether any light goes through: transmissive, not all metal, a base colour, and (for a smooth
// volume) wo inside the critical angle. A rough surface always has microfacets that transmit.
SHARED_INLINE bool brdf_transmits(BrdfParams p, vec3 wo) {
    if (p.transmission <= 0.0f || p.metallic >= 1.0f || max3(p.base_color) <= 0.0f) return false;
    if (!p.delta_transmission || !p.refracts) return true;
    return 1.0f - wo.z * wo.z < p.eta * p.eta;
}

// The probability of sampling the specular reflection lobe rather than the base (diffuse and
// transmission): the Fresnel-weighted luminance of each one's albedo, estimated with the
// Fresnel weight at wo.z.
SHARED_INLINE float brdf_specular_probability(BrdfParams p, vec3 wo) {
    float m = p.metallic;
    bool has_specular = m > 0.0f || p.dielectric_f90 > 0.0f;
    bool has_base =
        m < 1.0f && max3(p.base_color) > 0.0f && (p.transmission < 1.0f || brdf_transmits(p, wo));
    if (!has_specular) return 0.0f;
    if (!has_base) return 1.0f;
    vec3 f_dielectric = dielectric_fresnel(p, wo.z);
    vec3 f_metal = metal_fresnel(p, wo.z);
    float specular = (1.0f - m) * luminance(f_dielectric) + m * luminance(f_metal);
    float base = (1.0f - m) * (1.0f - max3(f_dielectric)) * luminance(p.base_color);
    float total = specular + base;
    float ps = total > 0.0f ? specular / total : 0.5f;
    return clamp(ps, BRDF_MIN_LOBE_PROBABILITY, 1.0f - BRDF_MIN_LOBE_PROBABILITY);
}

// The probability of sampling the transmission rather than the diffuse lobe, given the base:
// their weights' ratio, the transmission factor.
SHARED_INLINE float brdf_transmission_probability(BrdfParams p, vec3 wo) {
    if (!brdf_transmits(p, wo)) return 0.0f;
    if (p.transmission >= 1.0f) return 1.0f;
    return clamp(p.transmission, BRDF_MIN_LOBE_PROBABILITY, 1.0f - BRDF_MIN_LOBE_PROBABILITY);
}

// The probabilities of the three lobes, summing to 1.
struct BrdfLobes {
    float specular;
    float transmission;
    float diffuse;
};

SHARED_INLINE BrdfLobes brdf_lobes(BrdfParams p, vec3 wo) {
    float ps = brdf_specular_probability(p, wo);
    float pt = brdf_transmission_probability(p, wo);
    BrdfLobes l;
    l.specular = ps;
    l.transmission = (1.0f - ps) * pt;
    l.diffuse = (1.0f - ps) * (1.0f - pt);
    return l;
}

// The density of the transmission lobe's samples, restricted to wi.z < 0.
SHARED_INLINE float brdf_transmission_pdf(BrdfParams p, vec3 wo, vec3 wi) {
    if (p.thin_walled) return ggx_mirrored_reflection_pdf(wo, wi, p.alpha);
    return ggx_refraction_pdf(wo, wi, p.alpha, p.eta);
}

// The mixture pdf of the lobes that are not delta, for any wi: each lobe's density lives in
// its own hemisphere (the sampler rejects what leaves it).
SHARED_INLINE float brdf_pdf_params(BrdfParams p, BrdfLobes l, vec3 wo, vec3 wi) {
    if (wo.z <= 0.0f || wi.z == 0.0f) return 0.0f;
    if (wi.z > 0.0f) {
        float specular = p.delta_reflection ? 0.0f : ggx_reflection_pdf(wo, wi, p.alpha);
        return l.specular * specular + l.diffuse * cosine_hemisphere_pdf(wi);
    }
    if (p.delta_transmission || l.transmission <= 0.0f) return 0.0f;
    return l.transmission * brdf_transmission_pdf(p, wo, wi);
}

// f(wo, wi), without the cosine.
SHARED_INLINE vec3 brdf_eval(Material m, vec3 wo, vec3 wi) {
    return brdf_eval_params(brdf_params(m), wo, wi);
}

// The density with which brdf_sample produces wi (solid angle, the lobes that are not delta).
SHARED_INLINE float brdf_pdf(Material m, vec3 wo, vec3 wi) {
    BrdfParams p = brdf_params(m);
    return brdf_pdf_params(p, brdf_lobes(p, wo), wo, wi);
}

// ---------------------------------------------------------------------------------------------
// Sampling

SHARED_INLINE BrdfSample brdf_no_sample() {
    BrdfSample s;
    s.wi = vec3(0.0f, 0.0f, 1.0f);
    s.weight = vec3(0.0f);
    s.pdf = 0.0f;
    s.is_delta = false;
    return s;
}

// A delta lobe's sample: its integral divided by the probability of choosing it.
SHARED_INLINE BrdfSample brdf_delta_sample(vec3 wi, vec3 value, float probability) {
    BrdfSample s = brdf_no_sample();
    s.wi = wi;
    s.pdf = probability;
    s.weight = value / probability;
    s.is_delta = true;
    return s;
}

// A sample of a lobe that is not delta: the mixture pdf makes the estimate exact for any wi;
// a direction out of the chosen lobe's hemisphere (`above`: reflection) is no sample.
SHARED_INLINE BrdfSample brdf_mixture_sample(BrdfParams p, BrdfLobes l, vec3 wo, vec3 wi,
                                             bool above) {
    BrdfSample s = brdf_no_sample();
    if (above ? wi.z <= 0.0f : wi.z >= 0.0f) return s;
    float pdf = brdf_pdf_params(p, l, wo, wi);
    if (pdf <= 0.0f) return s;
    s.wi = wi;
    s.pdf = pdf;
    s.weight = brdf_eval_params(p, wo, wi) * (abs(wi.z) / pdf);
    return s;
}

// The transmission lobe: the mirrored reflection of a visible normal on a thin wall, else wo
// refracted through it (none under total internal reflection at that microfacet).
SHARED_INLINE BrdfSample brdf_sample_transmission(BrdfParams p, BrdfLobes l, vec3 wo, vec2 v) {
    vec3 wi;
    bool ok = true;
    if (p.delta_transmission) {
        ok = brdf_delta_transmission_direction(p, wo, wi);
        return ok ? brdf_delta_sample(wi, brdf_delta_transmission_value(p, wo), l.transmission)
                  : brdf_no_sample();
    }
    vec3 h = sample_ggx_vndf(wo, p.alpha, v);
    if (p.thin_walled) {
        wi = mirror_z(reflect_about(wo, h));
    } else {
        ok = refract_about(wo, h, p.eta, wi);
    }
    return ok ? brdf_mixture_sample(p, l, wo, wi, false) : brdf_no_sample();
}

// The specular reflection lobe: a mirror when smooth, else GGX visible normals reflected.
SHARED_INLINE BrdfSample brdf_sample_reflection(BrdfParams p, BrdfLobes l, vec3 wo, vec2 v) {
    if (p.delta_reflection) {
        vec3 wi = vec3(-wo.x, -wo.y, wo.z);
        return brdf_delta_sample(wi, brdf_delta_reflection_value(p, wo), l.specular);
    }
    vec3 wi = reflect_about(wo, sample_ggx_vndf(wo, p.alpha, v));
    return brdf_mixture_sample(p, l, wo, wi, true);
}

// Sample wi: u.x chooses the lobe (specular, transmission, diffuse with brdf_lobes' probabilities),
// (u.y, u.z) the direction.
SHARED_INLINE BrdfSample brdf_sample(Material m, vec3 wo, vec3 u) {
    if (wo.z <= 0.0f) return brdf_no_sample();
    BrdfParams p = brdf_params(m);
    BrdfLobes l = brdf_lobes(p, wo);
    vec2 v = vec2(u.y, u.z);
    if (u.x < l.specular) return brdf_sample_reflection(p, l, wo, v);
    if (TRANSMISSION_ENABLED && u.x < l.specular + l.transmission)
        return brdf_sample_transmission(p, l, wo, v);
    return brdf_mixture_sample(p, l, wo, sample_cosine_hemisphere(v), true);
}

SHARED_END

#endif
