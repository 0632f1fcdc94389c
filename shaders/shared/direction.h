// The one direction-sampling interface of a path vertex (DESIGN.md §4): a one-sample mixture
// that picks the guide lobe (the skeleton's power-cosine lobe towards a point) with probability
// c and the BRDF otherwise, and divides by the mixture pdf c p_guide + (1 - c) p_brdf. The same
// direction_pdf enters the MIS weight against light sampling. With c = 0 it is the BRDF alone.
//
// Frame and directions as in brdf.h: local shading frame (normal +z on wo's side), wo towards
// the viewer, wi away from the surface, below it for transmission. The guide axis is a unit
// vector in the same frame. The guide lives in the upper hemisphere: its density is zero below
// the surface, where the BRDF alone samples the transmission.
#ifndef VKSKEL_SHARED_DIRECTION_H
#define VKSKEL_SHARED_DIRECTION_H

#include "shared/brdf.h"
#include "shared/prelude.h"
#include "shared/sampling.h"

SHARED_BEGIN

// The second strategy: a mixture of power-cosine lobes (one per guiding light, weighted by
// the light's choice probability), chosen as a whole with `probability` (c). The caller sets
// c = 0 where it does not apply and keeps c < 1, so that the BRDF covers every direction where
// f > 0.
const uint GUIDE_MAX_LOBES = 4u;

struct GuideLobe {
    vec3 axis[GUIDE_MAX_LOBES];     // unit, local frame
    float weight[GUIDE_MAX_LOBES];  // relative; the lobes' mixture weights are weight / total
    uint count;
    float total;
    float exponent;
    float probability;
};

// No guidance: the BRDF alone.
SHARED_INLINE GuideLobe guide_lobe_none() {
    GuideLobe g;
    for (uint i = 0u; i < GUIDE_MAX_LOBES; ++i) {
        g.axis[i] = vec3(0.0f, 0.0f, 1.0f);
        g.weight[i] = 0.0f;
    }
    g.count = 0u;
    g.total = 0.0f;
    g.exponent = 1.0f;
    g.probability = 0.0f;
    return g;
}

// Adds a lobe around a unit axis with a relative weight (ignored once the mixture is full).
SHARED_INLINE void guide_add_lobe(INOUT(GuideLobe) g, vec3 axis, float weight) {
    if (g.count >= GUIDE_MAX_LOBES || weight <= 0.0f) return;
    g.axis[g.count] = axis;
    g.weight[g.count] = weight;
    g.total += weight;
    g.count += 1u;
}

// One lobe of the given exponent around a unit axis, chosen with probability c.
SHARED_INLINE GuideLobe guide_lobe(vec3 axis, float exponent, float c) {
    GuideLobe g = guide_lobe_none();
    guide_add_lobe(g, axis, 1.0f);
    g.exponent = exponent;
    g.probability = c;
    return g;
}

// One sampled direction: weight = f |cos| / pdf, pdf = direction_pdf(wo, wi); pdf = 0: none.
// A delta lobe's sample (is_delta): pdf = (1 - c) times the lobe's probability (brdf.h), the
// weight divided by the same; never to be weighted against light sampling.
struct DirectionSample {
    vec3 wi;
    vec3 weight;
    float pdf;
    bool is_delta;
};

// The probability of sampling the guide: c, or 0 when it has no lobe.
SHARED_INLINE float guide_probability(GuideLobe g) {
    return g.count > 0u ? g.probability : 0.0f;
}

// The guide mixture's own density at wi (0 when unused), restricted to the upper hemisphere.
SHARED_INLINE float guide_pdf(GuideLobe g, vec3 wi) {
    if (guide_probability(g) <= 0.0f || wi.z <= 0.0f) return 0.0f;
    float pdf = 0.0f;
    for (uint i = 0u; i < g.count; ++i)
        pdf += g.weight[i] * power_cosine_around_pdf(g.axis[i], wi, g.exponent);
    return pdf / g.total;
}

// The lobe that u in [0, 1) picks in proportion to the weights.
SHARED_INLINE uint guide_choose_lobe(GuideLobe g, float u) {
    float target = u * g.total;
    float running = 0.0f;
    for (uint i = 0u; i + 1u < g.count; ++i) {
        running += g.weight[i];
        if (target < running) return i;
    }
    return g.count - 1u;
}

// The mixture pdf c p_guide(wi) + (1 - c) p_brdf(wo, wi), solid angle, for any wi.
SHARED_INLINE float direction_pdf(Material m, vec3 wo, vec3 wi, GuideLobe g) {
    float c = guide_probability(g);
    return c * guide_pdf(g, wi) + (1.0f - c) * brdf_pdf(m, wo, wi);
}

// A direction from the guide lobe that `lobe_u` picks, (v.x, v.y) on it, weighted by the
// mixture pdf; one below the surface is no sample (pdf 0), as the guide's density is zero there.
SHARED_INLINE DirectionSample sample_guide_direction(Material m, vec3 wo, GuideLobe g, float lobe_u,
                                                     vec2 v) {
    DirectionSample s;
    s.wi = sample_power_cosine_around(g.axis[guide_choose_lobe(g, lobe_u)], g.exponent, v);
    s.pdf = s.wi.z > 0.0f ? direction_pdf(m, wo, s.wi, g) : 0.0f;
    s.weight = s.pdf > 0.0f ? brdf_eval(m, wo, s.wi) * (s.wi.z / s.pdf) : vec3(0.0f);
    s.is_delta = false;
    return s;
}

// A direction from the BRDF, reweighted from the BRDF's pdf to the mixture pdf
// (f cos = weight_brdf pdf_brdf). A delta lobe is reached through the BRDF only, chosen with
// probability (1 - c) times its own.
SHARED_INLINE DirectionSample sample_brdf_direction(Material m, vec3 wo, GuideLobe g, vec3 u) {
    BrdfSample b = brdf_sample(m, wo, u);
    DirectionSample s;
    s.wi = b.wi;
    s.weight = b.weight;
    s.pdf = b.pdf;
    s.is_delta = b.is_delta;
    float c = guide_probability(g);
    if (c > 0.0f && b.pdf > 0.0f) {
        s.pdf = b.is_delta ? (1.0f - c) * b.pdf : c * guide_pdf(g, b.wi) + (1.0f - c) * b.pdf;
        s.weight = b.weight * (b.pdf / s.pdf);
    }
    return s;
}

// Sample the mixture: u.x < c picks the guide, u.x / c then picks its lobe; else u.x is
// rescaled to [0, 1) and reused by the BRDF for its lobe choice; (u.y, u.z) give the direction.
SHARED_INLINE DirectionSample sample_direction(Material m, vec3 wo, GuideLobe g, vec3 u) {
    float c = guide_probability(g);
    if (u.x < c) return sample_guide_direction(m, wo, g, u.x / c, vec2(u.y, u.z));
    float ux = c > 0.0f ? min((u.x - c) / (1.0f - c), 0.99999994f) : u.x;
    return sample_brdf_direction(m, wo, g, vec3(ux, u.y, u.z));
}

SHARED_END

#endif
