// The microfacet transmission of the glTF BSDF (brdf.h): specular_btdf of
// KHR_materials_transmission for thin walls and its refracting form at the boundary of a
// KHR_materials_volume (Walter et al. 2007, "Microfacet Models for Refraction through Rough
// Surfaces"), GGX with alpha = roughness^2, and the dielectric Fresnel weight from either side.
// The lobes here carry neither Fresnel nor colour; brdf.h weights them.
//
// Frame and directions as in brdf.h: wo.z > 0, wi.z < 0 (transmission); eta = n_i / n_o is the
// index of refraction on wi's side over that on wo's side.
//
// Radiance transport: the refracting BTDF includes the factor 1 / eta^2 by which radiance
// changes crossing into the other medium (pbrt's TransportMode::Radiance, Veach 1997 §5.2).
// It is right for paths traced from the camera, which is all vkskel traces; light tracing would
// need the BTDF without it. In this form f(wo, wi; eta) eta^2 = f(wi, wo; 1 / eta).
#ifndef VKSKEL_SHARED_BTDF_H
#define VKSKEL_SHARED_BTDF_H

#include "shared/prelude.h"
#include "shared/sampling.h"

SHARED_BEGIN

// Schlick's weight (1 - |cos|)^5.
SHARED_INLINE float schlick_weight(float cos_theta) {
    float m = clamp(1.0f - abs(cos_theta), 0.0f, 1.0f);
    float m2 = m * m;
    return m2 * m2 * m;
}

// The Schlick weight (1 - cos)^5 of a dielectric interface at a microfacet that wo meets at
// cosine cos_o. Schlick's form holds with the angle on the optically thinner side, so from the
// denser side (eta < 1) it takes the cosine of the refracted direction, and it is 1 past the
// critical angle (total internal reflection). For where only wo is known (reflection, the
// smooth lobes); a refracted pair has the thinner side's cosine at hand (brdf.h).
SHARED_INLINE float dielectric_schlick_weight(float cos_o, float eta) {
    if (eta >= 1.0f) return schlick_weight(cos_o);
    float sin2_i = max(0.0f, 1.0f - cos_o * cos_o) / (eta * eta);
    if (sin2_i >= 1.0f) return 1.0f;
    return schlick_weight(sqrt(1.0f - sin2_i));
}

// specular_btdf of a thin wall: no refraction, the reflection lobe mirrored through the
// surface (KHR_materials_transmission: H_T = normalize(V + 2 |N.L| N + L)), with the separable
// Smith masking of the extension's implementation notes:
// D(h) G1(wo) G1(wi) / (4 |wo.z| |wi.z|), h the half vector of wo and wi's mirror image.
SHARED_INLINE float ggx_thin_btdf(vec3 wo, vec3 wi, float alpha) {
    vec3 wr = mirror_z(wi);
    if (wo.z <= 0.0f || wr.z <= 0.0f) return 0.0f;
    vec3 h = normalize(wo + wr);
    return ggx_d(h, alpha) * ggx_g1(wo, alpha) * ggx_g1(wr, alpha) / (4.0f * wo.z * wr.z);
}

// The refracting BTDF (Walter et al. 2007, eq. 21, separable Smith masking), with the radiance
// factor 1 / eta^2:
// D(h) G1(wo) G1(wi) |wo.h| |wi.h| / (|wo.z| |wi.z| (wo.h + eta wi.h)^2),
// h the generalized half vector; zero where h does not refract wo into wi.
SHARED_INLINE float ggx_refraction_btdf(vec3 wo, vec3 wi, float alpha, float eta) {
    RefractionPair r = refraction_pair(wo, wi, eta);
    if (!r.valid) return 0.0f;
    float masking = ggx_g1(wo, alpha) * ggx_g1(-wi, alpha);
    return ggx_d(r.h, alpha) * masking * r.cos_o * -r.cos_i /
           (wo.z * -wi.z * r.denominator * r.denominator);
}

SHARED_END

#endif
