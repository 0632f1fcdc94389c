// Warps from [0, 1)^2 to directions and points, each with the density it produces.
// Directions are in a local frame with the axis of symmetry along +z; solid-angle pdfs take the
// direction and return 0 outside the warp's support, so they hold for any direction.
#ifndef VKSKEL_SHARED_SAMPLING_H
#define VKSKEL_SHARED_SAMPLING_H

#include "shared/prelude.h"

SHARED_BEGIN

// ---------------------------------------------------------------------------------------------
// Orthonormal frames

// A right-handed orthonormal basis (t, b, n).
struct Frame {
    vec3 t;
    vec3 b;
    vec3 n;
};

// The frame around a unit normal, branch-free (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited"); continuous everywhere but across the plane n.z = 0.
SHARED_INLINE Frame frame_from_normal(vec3 n) {
    float s = n.z >= 0.0f ? 1.0f : -1.0f;
    float a = -1.0f / (s + n.z);
    float b = n.x * n.y * a;
    Frame f;
    f.t = vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x);
    f.b = vec3(b, s + n.y * n.y * a, -n.y);
    f.n = n;
    return f;
}

// World to local: z along the frame's normal.
SHARED_INLINE vec3 frame_to_local(Frame f, vec3 v) {
    return vec3(dot(v, f.t), dot(v, f.b), dot(v, f.n));
}

// Local to world.
SHARED_INLINE vec3 frame_to_world(Frame f, vec3 v) {
    return v.x * f.t + v.y * f.b + v.z * f.n;
}

// ---------------------------------------------------------------------------------------------
// Spheres, hemispheres, cones

// A unit vector from its polar cosine and azimuth.
SHARED_INLINE vec3 spherical_direction(float cos_theta, float phi) {
    float sin_theta = sqrt(max(0.0f, 1.0f - cos_theta * cos_theta));
    return vec3(sin_theta * cos(phi), sin_theta * sin(phi), cos_theta);
}

// Uniform over the whole sphere.
SHARED_INLINE vec3 sample_uniform_sphere(vec2 u) {
    return spherical_direction(1.0f - 2.0f * u.x, 2.0f * PI * u.y);
}

SHARED_INLINE float uniform_sphere_pdf() {
    return 0.25f * INV_PI;
}

// Uniform over the hemisphere z > 0 (z = 1 - u.x lies in (0, 1]).
SHARED_INLINE vec3 sample_uniform_hemisphere(vec2 u) {
    return spherical_direction(1.0f - u.x, 2.0f * PI * u.y);
}

SHARED_INLINE float uniform_hemisphere_pdf(vec3 w) {
    return w.z > 0.0f ? INV_2PI : 0.0f;
}

// Cosine-weighted over z > 0 (Malley: uniform on the disk, projected up).
SHARED_INLINE vec3 sample_cosine_hemisphere(vec2 u) {
    return spherical_direction(sqrt(1.0f - u.x), 2.0f * PI * u.y);
}

SHARED_INLINE float cosine_hemisphere_pdf(vec3 w) {
    return max(w.z, 0.0f) * INV_PI;
}

// Uniform over the cone of directions with cos(theta) >= cos_theta_max (< 1) around +z.
SHARED_INLINE vec3 sample_uniform_cone(vec2 u, float cos_theta_max) {
    return spherical_direction(1.0f - u.x * (1.0f - cos_theta_max), 2.0f * PI * u.y);
}

SHARED_INLINE float uniform_cone_pdf(vec3 w, float cos_theta_max) {
    return w.z >= cos_theta_max ? 1.0f / (2.0f * PI * (1.0f - cos_theta_max)) : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// The power-cosine lobe p(w) = (s + 1) / (2 pi) cos^s(alpha) around +z, zero past 90 degrees;
// cos(alpha) = u^(1 / (s + 1)) inverts its cdf. The skeleton guidance aims it at a point.

SHARED_INLINE vec3 sample_power_cosine(vec2 u, float exponent) {
    // 1 - u.x lies in (0, 1], so pow never sees 0 with a non-positive exponent.
    return spherical_direction(pow(1.0f - u.x, 1.0f / (exponent + 1.0f)), 2.0f * PI * u.y);
}

// The density at a direction whose cosine to the axis is cos_alpha.
SHARED_INLINE float power_cosine_pdf(float cos_alpha, float exponent) {
    return cos_alpha > 0.0f ? (exponent + 1.0f) * INV_2PI * pow(cos_alpha, exponent) : 0.0f;
}

// The same lobe around any unit axis.
SHARED_INLINE vec3 sample_power_cosine_around(vec3 axis, float exponent, vec2 u) {
    return frame_to_world(frame_from_normal(axis), sample_power_cosine(u, exponent));
}

SHARED_INLINE float power_cosine_around_pdf(vec3 axis, vec3 w, float exponent) {
    return power_cosine_pdf(dot(axis, w), exponent);
}

// ---------------------------------------------------------------------------------------------
// Triangles

// Barycentrics (b0, b1, b2) uniform over the triangle's area.
SHARED_INLINE vec3 sample_uniform_triangle(vec2 u) {
    float r = sqrt(u.x);
    float b0 = 1.0f - r;
    float b1 = u.y * r;
    return vec3(b0, b1, 1.0f - b0 - b1);
}

// A point uniform over the triangle (p0, p1, p2); its area density is 1 / area.
SHARED_INLINE vec3 sample_triangle_point(vec3 p0, vec3 p1, vec3 p2, vec2 u) {
    vec3 b = sample_uniform_triangle(u);
    return b.x * p0 + b.y * p1 + b.z * p2;
}

SHARED_INLINE float triangle_area(vec3 p0, vec3 p1, vec3 p2) {
    return 0.5f * length(cross(p1 - p0, p2 - p0));
}

SHARED_INLINE float uniform_triangle_pdf(vec3 p0, vec3 p1, vec3 p2) {
    return 1.0f / triangle_area(p0, p1, p2);
}

// An area density seen from a point at squared distance d2, hit at cosine cos_light: solid angle.
SHARED_INLINE float pdf_area_to_solid_angle(float pdf_area, float distance_sq, float cos_light) {
    float c = abs(cos_light);
    return c > 0.0f ? pdf_area * distance_sq / c : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// GGX (Trowbridge-Reitz), isotropic, in the shading frame (normal +z)

// The normal distribution D(h) of a unit h; zero below the surface. 1 + cos^2 (a^2 - 1) is
// written as sin^2 + cos^2 a^2, which keeps its precision at the peak of a smooth lobe.
SHARED_INLINE float ggx_d(vec3 h, float alpha) {
    if (h.z <= 0.0f) return 0.0f;
    float a2 = alpha * alpha;
    float t = h.x * h.x + h.y * h.y + h.z * h.z * a2;
    return a2 / (PI * t * t);
}

// Smith masking G1(w) = 1 / (1 + Lambda(w)) = 2 cos / (cos + sqrt(a^2 + (1 - a^2) cos^2)).
SHARED_INLINE float ggx_g1(vec3 w, float alpha) {
    if (w.z <= 0.0f) return 0.0f;
    float a2 = alpha * alpha;
    return 2.0f * w.z / (w.z + sqrt(a2 + (1.0f - a2) * w.z * w.z));
}

// A microfacet normal from the normals visible from wo (wo.z > 0), by the spherical-cap form
// of Dupuy & Benyoub 2023: stretch wo, sample the cap of the unit sphere it sees, unstretch.
SHARED_INLINE vec3 sample_ggx_vndf(vec3 wo, float alpha, vec2 u) {
    vec3 wo_std = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
    float z = (1.0f - u.y) * (1.0f + wo_std.z) - wo_std.z;
    vec3 h_std = spherical_direction(z, 2.0f * PI * u.x) + wo_std;
    return normalize(vec3(alpha * h_std.x, alpha * h_std.y, h_std.z));
}

// The density of those normals: G1(wo) max(0, wo.h) D(h) / wo.z.
SHARED_INLINE float ggx_vndf_pdf(vec3 wo, vec3 h, float alpha) {
    if (wo.z <= 0.0f) return 0.0f;
    return ggx_g1(wo, alpha) * max(dot(wo, h), 0.0f) * ggx_d(h, alpha) / wo.z;
}

// The density of wi = reflect(-wo, h) for h from sample_ggx_vndf, over the whole sphere
// (wi may point below the surface): D_wo(h) / (4 wo.h) = G1(wo) D(h) / (4 wo.z).
SHARED_INLINE float ggx_reflection_pdf(vec3 wo, vec3 wi, float alpha) {
    vec3 h = wo + wi;
    if (wo.z <= 0.0f || dot(h, h) <= 0.0f) return 0.0f;
    h = normalize(h);
    if (dot(wo, h) <= 0.0f) return 0.0f;
    return ggx_g1(wo, alpha) * ggx_d(h, alpha) / (4.0f * wo.z);
}

// The mirror of wo about the microfacet normal h.
SHARED_INLINE vec3 reflect_about(vec3 wo, vec3 h) {
    return 2.0f * dot(wo, h) * h - wo;
}

// The mirror image of w through the surface plane (z negated).
SHARED_INLINE vec3 mirror_z(vec3 w) {
    return vec3(w.x, w.y, -w.z);
}

// The density of wi = mirror_z(reflect_about(wo, h)) for h from sample_ggx_vndf, restricted to
// wi.z < 0: the reflection's density at the mirror image (a mirror keeps solid angle).
SHARED_INLINE float ggx_mirrored_reflection_pdf(vec3 wo, vec3 wi, float alpha) {
    return wi.z < 0.0f ? ggx_reflection_pdf(wo, mirror_z(wi), alpha) : 0.0f;
}

// ---------------------------------------------------------------------------------------------
// Refraction. eta = n_i / n_o is the index of refraction on wi's side over that on wo's side;
// both directions point away from the surface, on opposite sides of the (micro)surface.

// wo refracted through a surface of unit normal h (wo.h > 0) into wi, on the far side of h
// (Snell: sin_o = eta sin_i, wi in wo's plane of incidence); false under total internal
// reflection, where wi is left zero.
SHARED_INLINE bool refract_about(vec3 wo, vec3 h, float eta, OUT(vec3) wi) {
    wi = vec3(0.0f);
    float cos_o = dot(wo, h);
    float sin2_i = max(0.0f, 1.0f - cos_o * cos_o) / (eta * eta);
    if (sin2_i >= 1.0f) return false;
    float cos_i = sqrt(1.0f - sin2_i);
    wi = (cos_o / eta - cos_i) * h - wo / eta;
    return true;
}

// The microfacet normal that refracts wo into wi (Walter et al. 2007, the generalized half
// vector): wo + eta wi normalized and turned to +z; zero where it is undefined (eta = 1, wi = -wo).
// It refracts them only where wo.h > 0 > wi.h; the caller checks.
SHARED_INLINE vec3 refraction_half_vector(vec3 wo, vec3 wi, float eta) {
    vec3 h = wo + eta * wi;
    float length2 = dot(h, h);
    if (length2 <= 0.0f) return vec3(0.0f);
    h *= inversesqrt(length2);
    return h.z < 0.0f ? -h : h;
}

// A refraction pair wo (above) -> wi (below) seen through its microfacet normal h: the cosines
// wo.h and wi.h and the Jacobian's denominator wo.h + eta wi.h. valid is false where the pair
// is not a refraction about h (wo.h > 0 > wi.h fails, or either lies on the wrong side).
struct RefractionPair {
    vec3 h;
    float cos_o;
    float cos_i;
    float denominator;
    bool valid;
};

SHARED_INLINE RefractionPair refraction_pair(vec3 wo, vec3 wi, float eta) {
    RefractionPair r;
    r.h = refraction_half_vector(wo, wi, eta);
    r.cos_o = dot(wo, r.h);
    r.cos_i = dot(wi, r.h);
    r.denominator = r.cos_o + eta * r.cos_i;
    r.valid = wo.z > 0.0f && wi.z < 0.0f && r.cos_o > 0.0f && r.cos_i < 0.0f;
    return r;
}

// The density of wi = refract_about(wo, h, eta) for h from sample_ggx_vndf, restricted to
// wi.z < 0 (the refracted directions that stay above are rejected by the sampler):
// D_wo(h) |dh/dwi| with the Jacobian of refraction eta^2 |wi.h| / (wo.h + eta wi.h)^2.
SHARED_INLINE float ggx_refraction_pdf(vec3 wo, vec3 wi, float alpha, float eta) {
    RefractionPair r = refraction_pair(wo, wi, eta);
    if (!r.valid) return 0.0f;
    return ggx_vndf_pdf(wo, r.h, alpha) * eta * eta * -r.cos_i / (r.denominator * r.denominator);
}

// ---------------------------------------------------------------------------------------------
// Multiple importance sampling

// Veach's power heuristic (beta = 2) for one sample of strategy a against strategy b, written
// with the ratio of the two pdfs so that neither square overflows.
SHARED_INLINE float power_heuristic(float pdf_a, float pdf_b) {
    if (pdf_a <= 0.0f) return 0.0f;
    if (pdf_b <= 0.0f) return 1.0f;
    if (pdf_a >= pdf_b) {
        float r = pdf_b / pdf_a;
        return 1.0f / (1.0f + r * r);
    }
    float r = pdf_a / pdf_b;
    return r * r / (1.0f + r * r);
}

SHARED_END

#endif
