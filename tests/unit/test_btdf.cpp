// The transmission of the glTF BSDF (shaders/shared/brdf.h, btdf.h, the refraction warps of
// sampling.h): KHR_materials_transmission on thin walls, KHR_materials_volume's refraction with
// KHR_materials_ior's eta from either side. Sampling against the pdf over the whole sphere
// (chi-square), pdf mass, weight = f |cos| / pdf, energy, the radiance factor 1 / eta^2,
// reciprocity, an independent evaluation from the extensions' formulas, the delta lobes, and the
// direction mixture with a transmissive material.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "shared/direction.h"
#include "stats/chi2.h"

namespace {

using namespace vkskel::shared;
using vkskel::stats::Chi2Options;
using vkskel::stats::Chi2Result;
using vkskel::stats::UniformSource;

// Every chi-square test of this executable shares the family-wise significance.
constexpr int kChi2Tests = 32;

const float kGlass = 1.5f;

// A glTF material with KHR_materials_transmission, _ior (eta as seen from wo) and _volume
// (thin: no volume, thickness 0; else thickness 1).
Material make_material(vec3 base, float metallic, float roughness, float transmission, float eta,
                       bool thin, float specular = 1.0f, vec3 specular_color = vec3(1.0f)) {
    Material m;
    m.base_color = vec4(base, 1.0f);
    m.emission = vec4(0.0f);
    m.specular = vec4(specular_color, specular);
    m.params = vec4(metallic, roughness, eta, uintBitsToFloat(thin ? MATERIAL_THIN_WALLED : 0u));
    m.transmission = vec4(transmission, 0.5f, thin ? 0.0f : 1.0f, 0.0f);
    m.attenuation = vec4(0.0f);
    m.textures = uvec4(INVALID_INDEX);
    m.textures2 = uvec4(INVALID_INDEX);
    return m;
}

bool is_thin(const Material& m) {
    return (floatBitsToUint(m.params.w) & MATERIAL_THIN_WALLED) != 0u || m.transmission.z <= 0.0f;
}

vec3 view_direction(float cos_theta) {
    return spherical_direction(cos_theta, 1.1f);
}

// A material and the viewing cosines it is tested at.
struct Case {
    std::string name;
    Material material;
    std::vector<float> cosines;
};

// Rough and near-smooth, eta above and below 1 (total internal reflection), thin and volume,
// transmission 1 and 0.5, metallic 0 and mixed; and smooth ones whose delta lobes leave the
// continuous part (diffuse, or the reflection) to the chi-square.
std::vector<Case> transmissive_cases() {
    const std::vector<float> all = {1.0f, 0.6f, 0.15f};
    vec3 white(1.0f), tint(0.9f, 0.6f, 0.3f), warm(0.8f, 0.5f, 0.3f);
    return {
        {"rough glass", make_material(white, 0.0f, 0.5f, 1.0f, kGlass, false), all},
        {"rough glass from inside", make_material(white, 0.0f, 0.5f, 1.0f, 1.0f / kGlass, false),
         all},
        {"near-smooth glass", make_material(white, 0.0f, 0.05f, 1.0f, kGlass, false), {0.6f, 0.3f}},
        {"near-smooth glass from inside",
         make_material(white, 0.0f, 0.05f, 1.0f, 1.0f / kGlass, false),
         {0.8f, 0.6f}},
        {"rough thin wall", make_material(tint, 0.0f, 0.4f, 1.0f, kGlass, true), all},
        {"near-smooth thin wall, transmission 0.5",
         make_material(tint, 0.0f, 0.05f, 0.5f, kGlass, true),
         {0.6f, 0.3f}},
        {"half transmissive, metallic 0.3", make_material(warm, 0.3f, 0.35f, 0.5f, kGlass, false),
         all},
        {"half transmissive from inside, metallic 0.5, specular 0.7",
         make_material(warm, 0.5f, 0.6f, 0.5f, 1.0f / 1.33f, false, 0.7f, vec3(1.0f, 0.8f, 0.6f)),
         all},
        {"smooth thin wall, transmission 0.5",
         make_material(tint, 0.0f, 0.0f, 0.5f, kGlass, true),
         {0.6f}},
        {"smooth glass, transmission 0.5, metallic 0.2",
         make_material(warm, 0.2f, 0.0f, 0.5f, kGlass, false),
         {0.6f}},
        {"rough volume of ior 1 (straight delta)",
         make_material(white, 0.0f, 0.5f, 1.0f, 1.0f, false),
         {0.6f}},
    };
}

// The quadrature: two intervals per cell, refined to 64 where the lobes are narrow (where a
// cell's integral moves by more than 1e-6 with four).
Chi2Options quadrature_options() {
    Chi2Options options;
    options.quadrature_intervals = 2;
    options.refine_intervals = 64;
    options.refine_tolerance = 1e-6;
    return options;
}

Chi2Options chi2_options(std::uint64_t seed) {
    Chi2Options options = quadrature_options();
    options.samples = 400'000;
    options.seed = seed;
    options.test_count = kChi2Tests;
    return options;
}

vkskel::stats::Grid2D sphere_grid() {
    return vkskel::stats::sphere_grid(40, 80);
}

// The grid sees the sphere through a cyclic permutation of the axes: its poles, where the
// (cos theta, phi) cells are slivers, lie on the shading frame's x axis, 63 degrees off the
// plane of incidence of every view direction here (azimuth 1.1), and the lobes at normal
// incidence lie on its equator. The surface z = 0 falls on grid lines (phi = 0 and pi).
glm::vec3 to_grid(vec3 v) {
    return {v.y, v.z, v.x};
}

vec3 from_grid(glm::vec3 w) {
    return vec3(w.z, w.x, w.y);
}

// The chi-square test of a direction sampler (nothing when pdf = 0) against its pdf.
Chi2Result chi2_sampler(const std::function<std::optional<glm::vec3>(vec3)>& sample,
                        const std::function<float(vec3)>& pdf, std::uint64_t seed,
                        const std::string& label) {
    auto sampler = [&](UniformSource& source) -> std::optional<glm::vec3> {
        std::optional<glm::vec3> w = sample(source.next3());
        if (!w) return std::nullopt;
        return to_grid(*w);
    };
    auto density = [&](glm::vec3 w) { return double(pdf(from_grid(w))); };
    Chi2Result r =
        vkskel::stats::chi2_test_sphere(sampler, density, sphere_grid(), chi2_options(seed));
    vkskel::stats::print_if_verbose(r, label);
    return r;
}

// The integral over the sphere of a function of wi.
double integrate(const std::function<double(vec3)>& f) {
    return vkskel::stats::integrate_sphere([&](glm::vec3 w) { return f(from_grid(w)); },
                                           sphere_grid(), quadrature_options());
}

// The BSDF's continuous part as a direction sampler: nothing when it fails or takes a delta lobe.
std::optional<glm::vec3> continuous_direction(const Material& m, vec3 wo, vec3 u) {
    BrdfSample s = brdf_sample(m, wo, u);
    if (s.pdf <= 0.0f || s.is_delta) return std::nullopt;
    return s.wi;
}

// ---------------------------------------------------------------------------------------------
// An independent evaluation in double from the extensions' formulas: the glTF BRDF (appendix B
// with KHR_materials_specular), KHR_materials_transmission's thin specular_btdf with
// H_T = normalize(V + 2 |N.L| N + L), KHR_materials_volume's microfacet_btdf with
// H = -normalize(ior_i V + ior_o L), times the radiance factor (ior_i / ior_o)^2.

struct Reference {
    double metallic, alpha, transmission, eta;
    bool thin;
    dvec3 base, f0;
    double f90;
};

Reference reference_of(const Material& m) {
    Reference r;
    r.metallic = m.params.x;
    r.alpha = std::max(double(m.params.y) * m.params.y, 1e-3);
    r.transmission = m.transmission.x;
    r.eta = m.params.z;
    r.thin = is_thin(m);
    r.base = dvec3(m.base_color.x, m.base_color.y, m.base_color.z);
    dvec3 color(m.specular.x, m.specular.y, m.specular.z);
    r.f90 = m.specular.w;
    r.f0 = glm::min(std::pow((r.eta - 1.0) / (r.eta + 1.0), 2.0) * color, dvec3(1.0)) * r.f90;
    return r;
}

double reference_d(const Reference& r, dvec3 h) {
    double a2 = r.alpha * r.alpha;
    return a2 / (std::numbers::pi * std::pow(h.z * h.z * (a2 - 1.0) + 1.0, 2.0));
}

double reference_lambda(const Reference& r, dvec3 w) {
    double c2 = w.z * w.z;
    return 0.5 * (std::sqrt(1.0 + r.alpha * r.alpha * (1.0 - c2) / c2) - 1.0);
}

// The separable Smith term of the extension: 2 |N.w| / (|N.w| + sqrt(a^2 + (1 - a^2) (N.w)^2)).
double reference_g1(const Reference& r, dvec3 w) {
    double c = std::abs(w.z), a2 = r.alpha * r.alpha;
    return 2.0 * c / (c + std::sqrt(a2 + (1.0 - a2) * c * c));
}

double schlick(double c) {
    return std::pow(1.0 - c, 5.0);
}

// F_d from the Schlick weight of the cosine on the optically thinner side.
dvec3 reference_fresnel(const Reference& r, double weight) {
    return r.f0 + (dvec3(r.f90) - r.f0) * weight;
}

double max3(dvec3 v) {
    return std::max(v.x, std::max(v.y, v.z));
}

// Reflection: from inside a volume the thinner side's cosine comes from Snell's law.
dvec3 reference_reflection(const Reference& r, dvec3 wo, dvec3 wi) {
    dvec3 h = glm::normalize(wo + wi);
    double c = glm::dot(wo, h), weight = schlick(c);
    if (!r.thin && r.eta < 1.0) {
        double s2 = (1.0 - c * c) / (r.eta * r.eta);
        weight = s2 >= 1.0 ? 1.0 : schlick(std::sqrt(1.0 - s2));
    }
    double spec = reference_d(r, h) / (1.0 + reference_lambda(r, wo) + reference_lambda(r, wi)) /
                  (4.0 * wo.z * wi.z);
    dvec3 fd = reference_fresnel(r, weight);
    dvec3 dielectric =
        fd * spec + (1.0 - max3(fd)) * (1.0 - r.transmission) * r.base / std::numbers::pi;
    dvec3 metal = (r.base + (dvec3(1.0) - r.base) * schlick(c)) * spec;
    return (1.0 - r.metallic) * dielectric + r.metallic * metal;
}

// The thin wall's specular_btdf: H_T = normalize(V + 2 |N.L| N + L).
dvec3 reference_thin_transmission(const Reference& r, dvec3 v, dvec3 l) {
    dvec3 n(0.0, 0.0, 1.0);
    dvec3 h = glm::normalize(v + 2.0 * std::abs(l.z) * n + l);
    double btdf = reference_g1(r, v) * reference_g1(r, l) * reference_d(r, h) /
                  (4.0 * std::abs(l.z) * std::abs(v.z));
    dvec3 fd = reference_fresnel(r, schlick(glm::dot(v, h)));
    return (1.0 - r.metallic) * r.transmission * (1.0 - max3(fd)) * btdf * r.base;
}

// The volume's microfacet_btdf, V on the side of ior_i = 1, L on the side of ior_o = eta; the
// thinner side's cosine is V's going in (eta > 1) and L's coming out.
dvec3 reference_volume_transmission(const Reference& r, dvec3 v, dvec3 l) {
    double ior_i = 1.0, ior_o = r.eta;
    dvec3 h = -glm::normalize(ior_i * v + ior_o * l);
    if (h.z < 0.0) h = -h;
    double vh = glm::dot(v, h), lh = glm::dot(l, h);
    if (vh <= 0.0 || lh >= 0.0) return dvec3(0.0);
    double btdf = std::abs(lh) * std::abs(vh) / (std::abs(l.z) * std::abs(v.z)) * ior_o * ior_o *
                  reference_g1(r, v) * reference_g1(r, l) * reference_d(r, h) /
                  std::pow(ior_i * vh + ior_o * lh, 2.0);
    double radiance = (ior_i / ior_o) * (ior_i / ior_o);
    dvec3 fd = reference_fresnel(r, schlick(r.eta >= 1.0 ? vh : -lh));
    return (1.0 - r.metallic) * r.transmission * (1.0 - max3(fd)) * btdf * radiance * r.base;
}

dvec3 reference_bsdf(const Material& m, vec3 wo_f, vec3 wi_f) {
    dvec3 wo(wo_f), wi(wi_f);
    Reference r = reference_of(m);
    if (wo.z <= 0.0 || wi.z == 0.0) return dvec3(0.0);
    if (wi.z > 0.0) return reference_reflection(r, wo, wi);
    return r.thin ? reference_thin_transmission(r, wo, wi)
                  : reference_volume_transmission(r, wo, wi);
}

// The delta lobes' f |cos| integrals: the mirror F_d mixed with F_m at wo.z; the smooth
// transmission (1 - metallic) transmission (1 - max F_d) base, / eta^2 through a volume.
dvec3 reference_delta_reflection(const Material& m, vec3 wo) {
    Reference r = reference_of(m);
    double c = wo.z, weight = schlick(c);
    if (!r.thin && r.eta < 1.0) {
        double s2 = (1.0 - c * c) / (r.eta * r.eta);
        weight = s2 >= 1.0 ? 1.0 : schlick(std::sqrt(1.0 - s2));
    }
    dvec3 metal = r.base + (dvec3(1.0) - r.base) * schlick(c);
    return (1.0 - r.metallic) * reference_fresnel(r, weight) + r.metallic * metal;
}

dvec3 reference_delta_transmission(const Material& m, vec3 wo) {
    Reference r = reference_of(m);
    double c = wo.z, weight = schlick(c);
    if (!r.thin && r.eta < 1.0) weight = schlick(std::sqrt(1.0 - (1.0 - c * c) / (r.eta * r.eta)));
    double radiance = r.thin ? 1.0 : 1.0 / (r.eta * r.eta);
    return (1.0 - r.metallic) * r.transmission * (1.0 - max3(reference_fresnel(r, weight))) *
           radiance * r.base;
}

// ---------------------------------------------------------------------------------------------
// The refraction warps (sampling.h)

struct RefractionCase {
    float alpha;
    float cos_o;
    float eta;
};

const RefractionCase kRefractionCases[] = {
    {0.5f, 1.0f, 1.5f}, {0.3f, 0.7f, 1.0f / 1.5f}, {0.6f, 0.15f, 1.33f}, {0.15f, 0.5f, 2.4f}};

// Snell's law, the plane of incidence, and refraction_half_vector inverting refract_about.
TEST(Refraction, SnellsLawAndTheHalfVector) {
    UniformSource source(1);
    for (float eta : {1.5f, 1.0f / 1.5f, 2.4f}) {
        for (int k = 0; k < 2000; ++k) {
            vec3 wo = sample_uniform_hemisphere(source.next2());
            vec3 h = sample_ggx_vndf(wo, 0.4f, source.next2());
            vec3 wi;
            if (!refract_about(wo, h, eta, wi)) {
                // Total internal reflection: only from the denser side, past the critical angle.
                float cos_o = dot(wo, h);
                ASSERT_LT(eta, 1.0f);
                ASSERT_GE(1.0f - cos_o * cos_o, eta * eta * (1.0f - 1e-5f));
                continue;
            }
            ASSERT_NEAR(length(wi), 1.0f, 1e-5f);
            ASSERT_LT(dot(wi, h), 0.0f);
            vec3 n_o = cross(wo, h), n_i = cross(wi, h);
            ASSERT_NEAR(length(n_o), eta * length(n_i), 1e-4f) << "Snell";
            ASSERT_LE(dot(n_o, n_i), 0.0f) << "opposite sides of the normal";
            ASSERT_NEAR(dot(cross(wo, h), wi), 0.0f, 1e-4f) << "the plane of incidence";
            vec3 back = refraction_half_vector(wo, wi, eta);
            ASSERT_NEAR(dot(back, h), 1.0f, 1e-4f);
        }
    }
    vec3 wi;
    EXPECT_FALSE(refract_about(normalize(vec3(0.8f, 0.0f, 0.3f)), vec3(0, 0, 1), 1.0f / 1.5f, wi));
    EXPECT_EQ(refraction_half_vector(vec3(0, 0, 1), vec3(0, 0, -1), 1.0f), vec3(0.0f));
}

// Refracted visible normals against ggx_refraction_pdf, which integrates to the fraction that
// neither reflects totally nor stays above the surface.
TEST(Refraction, RefractedVisibleNormalSampling) {
    std::uint64_t seed = 10;
    for (const RefractionCase& c : kRefractionCases) {
        vec3 wo = view_direction(c.cos_o);
        auto sample = [&](vec3 u) -> std::optional<glm::vec3> {
            vec3 wi;
            if (!refract_about(wo, sample_ggx_vndf(wo, c.alpha, vec2(u.y, u.z)), c.eta, wi) ||
                wi.z >= 0.0f)
                return std::nullopt;
            return wi;
        };
        auto pdf = [&](vec3 wi) { return ggx_refraction_pdf(wo, wi, c.alpha, c.eta); };
        std::string label = "alpha " + std::to_string(c.alpha) + " cos_o " +
                            std::to_string(c.cos_o) + " eta " + std::to_string(c.eta);
        Chi2Result r = chi2_sampler(sample, pdf, seed++, label);
        EXPECT_TRUE(r.passed) << label << ": " << r.message;
        EXPECT_LE(r.mass, 1.0 + 1e-3) << label;
    }
}

// The thin wall's mirrored reflection against its pdf.
TEST(Refraction, MirroredReflectionSampling) {
    std::uint64_t seed = 20;
    for (const RefractionCase& c : {kRefractionCases[0], kRefractionCases[2]}) {
        vec3 wo = view_direction(c.cos_o);
        auto sample = [&](vec3 u) -> std::optional<glm::vec3> {
            vec3 wi = mirror_z(reflect_about(wo, sample_ggx_vndf(wo, c.alpha, vec2(u.y, u.z))));
            if (wi.z >= 0.0f) return std::nullopt;
            return wi;
        };
        auto pdf = [&](vec3 wi) { return ggx_mirrored_reflection_pdf(wo, wi, c.alpha); };
        Chi2Result r = chi2_sampler(sample, pdf, seed++, "mirrored");
        EXPECT_TRUE(r.passed) << c.alpha << " " << c.cos_o << ": " << r.message;
    }
}

// ---------------------------------------------------------------------------------------------
// Sampling the BSDF

TEST(BtdfSampling, ChiSquareAgainstThePdfOverTheSphere) {
    std::uint64_t seed = 100;
    for (const Case& tc : transmissive_cases()) {
        for (float cos_o : tc.cosines) {
            vec3 wo = view_direction(cos_o);
            std::string label = tc.name + " cos_o " + std::to_string(cos_o);
            Chi2Result r =
                chi2_sampler([&](vec3 u) { return continuous_direction(tc.material, wo, u); },
                             [&](vec3 wi) { return brdf_pdf(tc.material, wo, wi); }, seed++, label);
            EXPECT_TRUE(r.passed) << label << ": " << r.message;
        }
    }
}

// The pdf integrates to at most 1: to the fraction of samples that succeed without a delta lobe
// (the rest: delta lobes, total internal reflection, directions out of their lobe's hemisphere).
TEST(BtdfSampling, PdfIntegratesToTheSampledMass) {
    for (const Case& tc : transmissive_cases()) {
        for (float cos_o : tc.cosines) {
            vec3 wo = view_direction(cos_o);
            double mass = integrate([&](vec3 wi) { return double(brdf_pdf(tc.material, wo, wi)); });
            UniformSource source(7);
            int continuous = 0, n = 100000;
            for (int k = 0; k < n; ++k) {
                BrdfSample s = brdf_sample(tc.material, wo, source.next3());
                continuous += s.pdf > 0.0f && !s.is_delta;
            }
            double sampled = double(continuous) / n;
            double error = std::sqrt(sampled * (1.0 - sampled) / n);
            EXPECT_LE(mass, 1.0 + 2e-3) << tc.name << " " << cos_o;
            EXPECT_NEAR(mass, sampled, 4.0 * error + 2e-3) << tc.name << " " << cos_o;
        }
    }
}

// Every continuous sample's weight is f |cos| / pdf with the pdf that brdf_pdf reports; every
// delta sample's weight times its probability is the lobe's integral.
TEST(BtdfSampling, WeightIsEvalTimesCosineOverPdf) {
    UniformSource source(8);
    for (const Case& tc : transmissive_cases()) {
        for (float cos_o : {1.0f, 0.6f, 0.15f, 0.01f}) {
            vec3 wo = view_direction(cos_o);
            BrdfLobes lobes = brdf_lobes(brdf_params(tc.material), wo);
            for (int k = 0; k < 2000; ++k) {
                BrdfSample s = brdf_sample(tc.material, wo, source.next3());
                if (s.pdf <= 0.0f) continue;
                ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
                ASSERT_TRUE(std::isfinite(s.weight.x) && std::isfinite(s.weight.y) &&
                            std::isfinite(s.weight.z));
                if (s.is_delta) {
                    bool reflected = s.wi.z > 0.0f;
                    float p = reflected ? lobes.specular : lobes.transmission;
                    dvec3 value = reflected ? reference_delta_reflection(tc.material, wo)
                                            : reference_delta_transmission(tc.material, wo);
                    ASSERT_EQ(s.pdf, p) << tc.name;
                    for (int c = 0; c < 3; ++c)
                        ASSERT_NEAR(s.weight[c] * p, value[c], 1e-5 * value[c] + 1e-7) << tc.name;
                    continue;
                }
                float pdf = brdf_pdf(tc.material, wo, s.wi);
                vec3 expected = brdf_eval(tc.material, wo, s.wi) * std::abs(s.wi.z) / pdf;
                ASSERT_NEAR(s.pdf, pdf, 1e-5f * pdf) << tc.name;
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(s.weight[c], expected[c], 1e-5f * expected[c] + 1e-9f) << tc.name;
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Evaluation

// Rough materials (no delta lobe) against the extensions' formulas, over the whole sphere.
TEST(Btdf, MatchesTheExtensionsFormulas) {
    UniformSource source(2);
    for (const Case& tc : transmissive_cases()) {
        if (tc.material.params.y == 0.0f || tc.material.params.z == 1.0f) continue;
        for (int k = 0; k < 4000; ++k) {
            vec3 wo = sample_uniform_hemisphere(source.next2());
            vec3 wi = sample_uniform_sphere(source.next2());
            if (wo.z < 0.01f || std::abs(wi.z) < 0.01f) continue;
            dvec3 expected = reference_bsdf(tc.material, wo, wi);
            vec3 f = brdf_eval(tc.material, wo, wi);
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(f[c], expected[c], 2e-4 * expected[c] + 1e-6)
                    << tc.name << " channel " << c << " wi.z " << wi.z;
            }
        }
    }
}

// Generalized reciprocity: seen from the other side (the frame mirrored, eta inverted),
// f(wo, wi; eta) eta^2 = f(wi, wo; 1 / eta) through a volume, the plain symmetry through a thin
// wall and in reflection.
TEST(Btdf, Reciprocal) {
    UniformSource source(3);
    for (const Case& tc : transmissive_cases()) {
        const Material& m = tc.material;
        Material other = m;
        bool thin = is_thin(m);
        float eta = m.params.z;
        if (!thin) other.params.z = 1.0f / eta;
        float factor = thin ? 1.0f : eta * eta;
        for (int k = 0; k < 4000; ++k) {
            vec3 wo = sample_uniform_hemisphere(source.next2());
            vec3 wi = sample_uniform_sphere(source.next2());
            if (wi.z > 0.0f) {
                vec3 a = brdf_eval(m, wo, wi), b = brdf_eval(m, wi, wo);
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(a[c], b[c], 1e-4f * a[c] + 1e-8f) << tc.name;
                continue;
            }
            vec3 a = brdf_eval(m, wo, wi) * factor;
            vec3 b = brdf_eval(other, mirror_z(wi), mirror_z(wo));
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(a[c], b[c], 1e-3f * a[c] + 1e-7f) << tc.name << " channel " << c;
        }
    }
}

// Transmission 0 is the opaque BRDF, with or without a volume: nothing below the surface.
TEST(Btdf, TransmissionZeroIsOpaque) {
    Material opaque = make_material(vec3(0.6f), 0.2f, 0.4f, 0.0f, kGlass, true);
    Material volume = make_material(vec3(0.6f), 0.2f, 0.4f, 0.0f, kGlass, false);
    UniformSource source(4);
    for (int k = 0; k < 1000; ++k) {
        vec3 wo = sample_uniform_hemisphere(source.next2());
        vec3 wi = sample_uniform_sphere(source.next2());
        ASSERT_EQ(brdf_eval(opaque, wo, wi), brdf_eval(volume, wo, wi));
        ASSERT_EQ(brdf_pdf(opaque, wo, wi), brdf_pdf(volume, wo, wi));
        if (wi.z < 0.0f) {
            ASSERT_EQ(brdf_eval(volume, wo, wi), vec3(0.0f));
        }
        BrdfSample s = brdf_sample(volume, wo, source.next3());
        ASSERT_TRUE(s.pdf == 0.0f || (s.wi.z > 0.0f && !s.is_delta));
    }
}

// The base's share of transmission is the transmission factor, kept in [0.1, 0.9] while both
// lobes are present; the three probabilities sum to 1; a smooth volume past the critical angle
// transmits nothing, a rough one does (some microfacets face wo).
TEST(Btdf, LobeProbabilities) {
    vec3 wo = view_direction(0.6f);
    auto lobes = [&](float transmission, float roughness, float eta) {
        Material m = make_material(vec3(0.8f), 0.0f, roughness, transmission, eta, false);
        return brdf_lobes(brdf_params(m), wo);
    };
    for (float t : {0.0f, 0.05f, 0.3f, 0.5f, 0.8f, 1.0f}) {
        BrdfLobes l = lobes(t, 0.4f, kGlass);
        float base = l.transmission + l.diffuse;
        float expected = t == 0.0f || t == 1.0f ? t : std::clamp(t, 0.1f, 0.9f);
        EXPECT_NEAR(l.specular + base, 1.0f, 1e-6f) << t;
        EXPECT_NEAR(l.transmission / base, expected, 1e-6f) << t;
        EXPECT_NEAR(
            l.specular,
            brdf_specular_probability(
                brdf_params(make_material(vec3(0.8f), 0.0f, 0.4f, 0.0f, kGlass, false)), wo),
            1e-6f)
            << "the base's weight does not depend on the transmission";
    }
    // sin 0.8 > 1 / 1.5: past the critical angle.
    EXPECT_EQ(lobes(1.0f, 0.0f, 1.0f / kGlass).transmission, 0.0f);
    EXPECT_EQ(lobes(1.0f, 0.0f, 1.0f / kGlass).specular, 1.0f);
    EXPECT_EQ(lobes(0.5f, 0.0f, 1.0f / kGlass).transmission, 0.0f);
    EXPECT_GT(lobes(1.0f, 0.3f, 1.0f / kGlass).transmission, 0.0f);
    EXPECT_GT(lobes(1.0f, 0.0f, kGlass).transmission, 0.5f);
}

// ---------------------------------------------------------------------------------------------
// Energy

// The integral of f |cos| of a rough lobe (roughness 0.3 or more), where a fixed rule does.
double integrate_albedo(const std::function<double(vec3)>& f) {
    Chi2Options options;
    options.quadrature_intervals = 3;
    return vkskel::stats::integrate_sphere([&](glm::vec3 w) { return f(from_grid(w)); },
                                           sphere_grid(), options);
}

// The energy albedo: the integral of f |cos| with the transmission's radiance factor taken out
// (times eta^2 through a volume), which is what a white material may not exceed.
double energy_albedo(const Material& m, vec3 wo) {
    float factor = is_thin(m) ? 1.0f : m.params.z * m.params.z;
    auto f = [&](vec3 wi) {
        double f = brdf_eval(m, wo, wi).x * std::abs(wi.z);
        return wi.z < 0.0f ? factor * f : f;
    };
    return integrate_albedo(f);
}

// The radiance albedo, the mean sample weight: mean and standard error.
std::pair<double, double> sampled_albedo(const Material& m, vec3 wo, int samples,
                                         std::uint64_t seed) {
    UniformSource source(seed);
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < samples; ++k) {
        double w = brdf_sample(m, wo, source.next3()).weight.x;
        sum += w;
        sum2 += w * w;
    }
    double mean = sum / samples;
    return {mean, std::sqrt(std::max(sum2 / samples - mean * mean, 0.0) / samples)};
}

// White rough dielectrics, transmission 1: reflection and transmission together lose energy
// but never gain it, from either side; the mean sample weight agrees with the quadrature of the
// radiance albedo. The lower bounds are the single-scattering loss of GGX with margin: light
// that the microfacets send below the surface (19% at normal incidence for roughness 0.7), and
// from inside, the totally reflected and grazing refracted light that masking takes.
TEST(BtdfEnergy, RoughWhiteDielectricsConserveEnergy) {
    struct White {
        std::string name;
        Material material;
        double at_least;
    };
    std::vector<White> white = {
        {"glass 0.3", make_material(vec3(1.0f), 0.0f, 0.3f, 1.0f, kGlass, false), 0.95},
        {"glass 0.7", make_material(vec3(1.0f), 0.0f, 0.7f, 1.0f, kGlass, false), 0.8},
        {"glass 0.3 inside", make_material(vec3(1.0f), 0.0f, 0.3f, 1.0f, 1.0f / kGlass, false),
         0.9},
        {"glass 0.7 inside", make_material(vec3(1.0f), 0.0f, 0.7f, 1.0f, 1.0f / kGlass, false),
         0.6},
        {"thin 0.3", make_material(vec3(1.0f), 0.0f, 0.3f, 1.0f, kGlass, true), 0.93},
        {"thin 0.7", make_material(vec3(1.0f), 0.0f, 0.7f, 1.0f, kGlass, true), 0.65},
    };
    std::uint64_t seed = 200;
    for (const White& w : white) {
        for (float cos_o : {1.0f, 0.6f, 0.3f}) {
            vec3 wo = view_direction(cos_o);
            double energy = energy_albedo(w.material, wo);
            EXPECT_LE(energy, 1.0 + 2e-3) << w.name << " " << cos_o;
            EXPECT_GE(energy, w.at_least) << w.name << " " << cos_o;
            auto f_cos = [&](vec3 wi) { return brdf_eval(w.material, wo, wi).x * std::abs(wi.z); };
            double radiance = integrate_albedo(f_cos);
            auto [mean, error] = sampled_albedo(w.material, wo, 100000, seed++);
            EXPECT_NEAR(mean, radiance, 5.0 * error + 2e-3) << w.name << " " << cos_o;
        }
    }
}

// Smooth white dielectrics reflect and transmit all: R + eta^2 T = 1 through a volume (the
// transmitted radiance is T = (1 - F) / eta^2), R + T = 1 exactly through a thin wall, R = 1
// past the critical angle.
TEST(BtdfEnergy, SmoothWhiteDielectricsConserveEnergyExactly) {
    for (float eta : {kGlass, 1.0f / kGlass, 1.0f}) {
        for (bool thin : {false, true}) {
            Material m = make_material(vec3(1.0f), 0.0f, 0.0f, 1.0f, eta, thin);
            float factor = thin ? 1.0f : eta * eta;
            for (float cos_o : {1.0f, 0.8f, 0.6f, 0.3f, 0.05f}) {
                vec3 wo = view_direction(cos_o);
                BrdfLobes l = brdf_lobes(brdf_params(m), wo);
                BrdfSample r = brdf_sample(m, wo, vec3(0.0f, 0.5f, 0.5f));
                BrdfSample t = brdf_sample(m, wo, vec3(0.99999f, 0.5f, 0.5f));
                ASSERT_TRUE(r.is_delta && r.wi.z > 0.0f);
                double reflected = r.weight.x * r.pdf;
                double transmitted = 0.0;
                if (l.transmission > 0.0f) {
                    ASSERT_TRUE(t.is_delta && t.wi.z < 0.0f) << eta << " " << cos_o;
                    transmitted = t.weight.x * t.pdf;
                }
                EXPECT_NEAR(l.specular + l.transmission, 1.0f, 1e-6f);
                EXPECT_NEAR(reflected + factor * transmitted, 1.0, 1e-6) << eta << thin << cos_o;
                if (!thin) {
                    EXPECT_NEAR(transmitted, (1.0 - reflected) / (eta * eta), 1e-6);
                }
                // Nothing continuous remains: the energy is all in the delta lobes.
                if (cos_o == 0.6f) {
                    EXPECT_EQ(energy_albedo(m, wo), 0.0);
                }
            }
        }
    }
    // Past the critical angle (sin 0.954 > 1 / 1.5) all is reflected.
    Material inside = make_material(vec3(1.0f), 0.0f, 0.0f, 1.0f, 1.0f / kGlass, false);
    vec3 wo = view_direction(0.3f);
    EXPECT_EQ(brdf_lobes(brdf_params(inside), wo).transmission, 0.0f);
    BrdfSample s = brdf_sample(inside, wo, vec3(0.99f, 0.5f, 0.5f));
    EXPECT_TRUE(s.is_delta && s.wi.z > 0.0f);
    EXPECT_FLOAT_EQ(s.weight.x * s.pdf, 1.0f);
}

// ---------------------------------------------------------------------------------------------
// Delta lobes

// A smooth thin wall transmits straight through (wi = -wo exactly) and mirrors (z kept); a smooth
// volume refracts by Snell's law in the plane of incidence; each lobe is chosen as often as its
// probability says; eval and pdf carry no delta lobe.
TEST(BtdfDelta, DirectionsAndProbabilities) {
    for (float eta : {kGlass, 1.0f / kGlass, 2.4f}) {
        for (bool thin : {true, false}) {
            Material m = make_material(vec3(0.9f, 0.7f, 0.5f), 0.0f, 0.0f, 1.0f, eta, thin);
            for (float cos_o : {1.0f, 0.9f, 0.6f}) {
                vec3 wo = view_direction(cos_o);
                vec3 mirror = vec3(-wo.x, -wo.y, wo.z);
                BrdfLobes l = brdf_lobes(brdf_params(m), wo);
                UniformSource source(5);
                int n = 20000, transmitted = 0;
                for (int k = 0; k < n; ++k) {
                    BrdfSample s = brdf_sample(m, wo, source.next3());
                    ASSERT_TRUE(s.is_delta && s.pdf > 0.0f);
                    if (s.wi.z > 0.0f) {
                        ASSERT_EQ(s.wi, mirror);
                        continue;
                    }
                    ++transmitted;
                    if (thin) {
                        ASSERT_EQ(s.wi, -wo);
                        continue;
                    }
                    float sin_o = std::sqrt(1.0f - wo.z * wo.z);
                    float sin_i = std::sqrt(1.0f - s.wi.z * s.wi.z);
                    ASSERT_NEAR(sin_o, eta * sin_i, 1e-5f) << "Snell";
                    ASSERT_NEAR(length(s.wi), 1.0f, 1e-6f);
                    ASSERT_NEAR(s.wi.x * wo.y - s.wi.y * wo.x, 0.0f, 1e-6f) << "plane";
                    ASSERT_LE(s.wi.x * wo.x + s.wi.y * wo.y, 0.0f) << "across the normal";
                }
                double fraction = double(transmitted) / n;
                EXPECT_NEAR(fraction, l.transmission,
                            4.0 * std::sqrt(l.transmission * (1.0 - l.transmission) / n) + 1e-9)
                    << eta << " " << thin << " " << cos_o;
                EXPECT_EQ(brdf_eval(m, wo, -wo), vec3(0.0f));
                EXPECT_EQ(brdf_pdf(m, wo, mirror), 0.0f);
            }
        }
    }
}

// A volume of ior 1 bends nothing: at any roughness its transmission is a delta lobe straight
// through; its rough reflection stays continuous.
TEST(BtdfDelta, VolumeOfIorOneTransmitsStraight) {
    Material m = make_material(vec3(1.0f), 0.0f, 0.5f, 1.0f, 1.0f, false);
    vec3 wo = view_direction(0.6f);
    UniformSource source(6);
    int transmitted = 0;
    for (int k = 0; k < 5000; ++k) {
        BrdfSample s = brdf_sample(m, wo, source.next3());
        if (s.pdf <= 0.0f) continue;
        ASSERT_EQ(s.is_delta, s.wi.z < 0.0f);
        if (s.wi.z < 0.0f) {
            ASSERT_EQ(s.wi, -wo);
            ++transmitted;
        }
    }
    EXPECT_GT(transmitted, 4000);
}

// ---------------------------------------------------------------------------------------------
// The direction mixture

// Three lights' lobes (weights 0.5, 0.3, 0.2), one axis below the surface.
GuideLobe three_light_lobes(float exponent, float c) {
    GuideLobe g = guide_lobe(normalize(vec3(-0.5f, 0.4f, 0.3f)), exponent, c);
    g.weight[0] = 0.5f, g.total = 0.5f;
    guide_add_lobe(g, normalize(vec3(0.7f, 0.1f, 0.6f)), 0.3f);
    guide_add_lobe(g, normalize(vec3(0.1f, -0.8f, -0.2f)), 0.2f);
    return g;
}

// The guide density lives above the surface only.
TEST(BtdfDirection, GuideStaysInTheUpperHemisphere) {
    GuideLobe g = three_light_lobes(3.0f, 0.5f);
    vec3 below = normalize(vec3(0.1f, -0.8f, -0.2f));
    EXPECT_EQ(guide_pdf(g, below), 0.0f);
    EXPECT_GT(guide_pdf(g, normalize(vec3(0.1f, -0.8f, 0.2f))), 0.0f);
    double mass = integrate([&](vec3 wi) { return double(guide_pdf(g, wi)); });
    EXPECT_LT(mass, 0.99);
}

// Over the whole sphere, the guided mixture with a rough glass samples direction_pdf.
TEST(BtdfDirection, MixtureChiSquareOverTheSphere) {
    std::uint64_t seed = 300;
    Material glass = make_material(vec3(1.0f), 0.0f, 0.4f, 1.0f, kGlass, false);
    Material thin = make_material(vec3(0.9f, 0.6f, 0.3f), 0.2f, 0.5f, 0.5f, kGlass, true);
    vec3 wo = view_direction(0.6f);
    for (const Material& m : {glass, thin}) {
        GuideLobe g = three_light_lobes(4.0f, 0.5f);
        auto sample = [&](vec3 u) -> std::optional<glm::vec3> {
            DirectionSample d = sample_direction(m, wo, g, u);
            if (d.pdf <= 0.0f) return std::nullopt;
            return d.wi;
        };
        Chi2Result r = chi2_sampler(
            sample, [&](vec3 wi) { return direction_pdf(m, wo, wi, g); }, seed++, "mixture");
        EXPECT_TRUE(r.passed) << r.message;
    }
}

// The guided mixture's mean weight is the radiance albedo: the continuous part's quadrature plus
// the delta lobes', which only the BRDF reaches (with probability 1 - c).
TEST(BtdfDirection, MixtureIsUnbiasedWithDeltaLobes) {
    vec3 wo = view_direction(0.6f);
    std::vector<Material> materials = {
        make_material(vec3(0.9f, 0.6f, 0.3f), 0.0f, 0.0f, 0.5f, kGlass, true),
        make_material(vec3(0.8f, 0.5f, 0.3f), 0.2f, 0.0f, 0.5f, kGlass, false),
        make_material(vec3(1.0f), 0.0f, 0.4f, 1.0f, kGlass, false),
    };
    for (const Material& m : materials) {
        GuideLobe g = three_light_lobes(4.0f, 0.5f);
        BrdfParams p = brdf_params(m);
        dvec3 expected(0.0);
        for (int c = 0; c < 3; ++c) {
            expected[c] = integrate(
                [&](vec3 wi) { return double(brdf_eval(m, wo, wi)[c]) * std::abs(wi.z); });
        }
        if (p.delta_reflection) expected += reference_delta_reflection(m, wo);
        if (p.delta_transmission) expected += reference_delta_transmission(m, wo);
        UniformSource source(12);
        dvec3 sum(0.0), sum2(0.0);
        int n = 200000;
        for (int k = 0; k < n; ++k) {
            dvec3 w(sample_direction(m, wo, g, source.next3()).weight);
            sum += w;
            sum2 += w * w;
        }
        dvec3 mean = sum / double(n);
        dvec3 error = glm::sqrt(glm::max(sum2 / double(n) - mean * mean, dvec3(0.0)) / double(n));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean[c], expected[c], 5.0 * error[c] + 2e-3) << c;
    }
}

}  // namespace
