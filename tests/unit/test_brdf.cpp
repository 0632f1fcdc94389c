// The glTF BRDF of shaders/shared/brdf.h and the direction mixture of direction.h: sampling
// against the pdf (chi-square), pdf mass, weight = f cos / pdf, reciprocity, the white furnace,
// the KHR_materials_specular Fresnel terms against an independent textbook evaluation.
#include <gtest/gtest.h>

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
constexpr int kChi2Tests = 23;

// A glTF material: base colour, metallic, roughness, KHR_materials_specular, KHR_materials_ior.
Material make_material(vec3 base, float metallic, float roughness, float specular = 1.0f,
                       vec3 specular_color = vec3(1.0f), float ior = 1.5f) {
    Material m;
    m.base_color = vec4(base, 1.0f);
    m.emission = vec4(0.0f);
    m.specular = vec4(specular_color, specular);
    m.params = vec4(metallic, roughness, ior, 0.0f);
    m.transmission = vec4(0.0f);
    m.attenuation = vec4(0.0f);
    m.textures = uvec4(INVALID_INDEX);
    m.textures2 = uvec4(INVALID_INDEX);
    return m;
}

struct NamedMaterial {
    std::string name;
    Material material;
};

// The materials every test runs on: the corners of the parameter space and one in the middle.
std::vector<NamedMaterial> test_materials() {
    return {
        {"lambert (specular 0)", make_material(vec3(0.7f), 0.0f, 0.5f, 0.0f)},
        {"rough dielectric", make_material(vec3(0.8f, 0.5f, 0.3f), 0.0f, 0.7f)},
        {"glossy dielectric", make_material(vec3(0.3f, 0.4f, 0.8f), 0.0f, 0.3f)},
        {"black dielectric", make_material(vec3(0.0f), 0.0f, 0.4f)},
        {"rough metal", make_material(vec3(0.95f, 0.64f, 0.54f), 1.0f, 0.5f)},
        {"glossy metal", make_material(vec3(0.9f), 1.0f, 0.25f)},
        {"mixed",
         make_material(vec3(0.6f, 0.8f, 0.2f), 0.4f, 0.45f, 0.6f, vec3(1.0f, 0.6f, 0.3f), 1.8f)},
    };
}

// Normal, oblique and grazing viewing directions.
const float kCosines[] = {1.0f, 0.6f, 0.15f};

vec3 view_direction(float cos_theta) {
    return spherical_direction(cos_theta, 1.1f);
}

Chi2Options chi2_options(std::uint64_t seed) {
    Chi2Options options;
    options.samples = 400'000;
    options.seed = seed;
    options.test_count = kChi2Tests;
    options.quadrature_intervals = 2;
    return options;
}

vkskel::stats::Grid2D sphere_grid() {
    return vkskel::stats::sphere_grid(40, 80);
}

// The chi-square test of a direction sampler (nothing when pdf = 0) against its pdf.
Chi2Result chi2_sampler(const std::function<std::optional<glm::vec3>(vec3)>& sample,
                        const std::function<float(vec3)>& pdf, std::uint64_t seed,
                        const std::string& label) {
    auto sampler = [&](UniformSource& source) { return sample(source.next3()); };
    auto density = [&](glm::vec3 w) { return double(pdf(w)); };
    Chi2Result r =
        vkskel::stats::chi2_test_sphere(sampler, density, sphere_grid(), chi2_options(seed));
    vkskel::stats::print_if_verbose(r, label);
    return r;
}

// The integral over the sphere of a function of wi.
double integrate(const std::function<double(vec3)>& f) {
    Chi2Options options;
    options.quadrature_intervals = 2;
    return vkskel::stats::integrate_sphere([&](glm::vec3 w) { return f(w); }, sphere_grid(),
                                           options);
}

// The directional albedo of one channel, by quadrature: the integral of f cos.
double albedo_quadrature(const Material& m, vec3 wo, int channel) {
    return integrate(
        [&](vec3 wi) { return double(brdf_eval(m, wo, wi)[channel]) * std::max(0.0f, wi.z); });
}

// ... and of all three.
dvec3 albedo_quadrature(const Material& m, vec3 wo) {
    return dvec3(albedo_quadrature(m, wo, 0), albedo_quadrature(m, wo, 1),
                 albedo_quadrature(m, wo, 2));
}

// The directional albedo by sampling: mean and standard error of the sample weights.
struct Estimate {
    dvec3 mean{0.0};
    dvec3 error{0.0};
};

Estimate albedo_sampled(const std::function<vec3(vec3)>& weight_of, int samples,
                        std::uint64_t seed) {
    UniformSource source(seed);
    dvec3 sum(0.0), sum2(0.0);
    for (int k = 0; k < samples; ++k) {
        dvec3 w(weight_of(source.next3()));
        sum += w;
        sum2 += w * w;
    }
    Estimate e;
    e.mean = sum / double(samples);
    e.error =
        glm::sqrt(glm::max(sum2 / double(samples) - e.mean * e.mean, dvec3(0.0)) / double(samples));
    return e;
}

// An independent evaluation in double from the textbook forms: D, G2 = 1 / (1 + Λo + Λi),
// f_spec = D G2 / (4 cos_o cos_i), the Fresnel mix of KHR_materials_specular.
dvec3 reference_brdf(const Material& m, vec3 wo_f, vec3 wi_f) {
    dvec3 wo(wo_f), wi(wi_f);
    if (wo.z <= 0.0 || wi.z <= 0.0) return dvec3(0.0);
    double metallic = m.params.x, alpha = std::max(double(m.params.y) * m.params.y, 1e-3),
           ior = m.params.z;
    dvec3 base(m.base_color.x, m.base_color.y, m.base_color.z);
    dvec3 h = glm::normalize(wo + wi);
    double a2 = alpha * alpha;
    double d = a2 / (std::numbers::pi * std::pow(h.z * h.z * (a2 - 1.0) + 1.0, 2.0));
    auto lambda = [&](dvec3 w) {
        return 0.5 * (std::sqrt(1.0 + a2 * (1.0 - w.z * w.z) / (w.z * w.z)) - 1.0);
    };
    double spec = d / (1.0 + lambda(wo) + lambda(wi)) / (4.0 * wo.z * wi.z);
    double fw = std::pow(1.0 - glm::dot(wo, h), 5.0);
    double specular = m.specular.w;
    dvec3 color(m.specular.x, m.specular.y, m.specular.z);
    dvec3 f0 = glm::min(std::pow((ior - 1.0) / (ior + 1.0), 2.0) * color, dvec3(1.0)) * specular;
    dvec3 fd = f0 + (dvec3(specular) - f0) * fw;
    double fd_max = std::max(fd.x, std::max(fd.y, fd.z));
    dvec3 dielectric = fd * spec + (1.0 - fd_max) * base / std::numbers::pi;
    dvec3 metal = (base + (dvec3(1.0) - base) * fw) * spec;
    return (1.0 - metallic) * dielectric + metallic * metal;
}

// The BRDF sampler as a direction sampler: nothing when it fails.
std::optional<glm::vec3> brdf_direction(const Material& m, vec3 wo, vec3 u) {
    BrdfSample s = brdf_sample(m, wo, u);
    if (s.pdf <= 0.0f) return std::nullopt;
    return s.wi;
}

// ---------------------------------------------------------------------------------------------
// Parameters and evaluation

TEST(Brdf, SpecularExtensionFresnelTerms) {
    BrdfParams p = brdf_params(make_material(vec3(0.5f), 0.0f, 0.5f));
    EXPECT_NEAR(p.dielectric_f0.x, 0.04f, 1e-6f);
    EXPECT_EQ(p.dielectric_f90, 1.0f);
    // ior 1.8, specular colour scaling f0 and clamped to 1 before the specular factor.
    p = brdf_params(make_material(vec3(0.5f), 0.0f, 0.5f, 0.5f, vec3(2.0f, 1.0f, 40.0f), 1.8f));
    float f0 = sqr(0.8f / 2.8f);
    EXPECT_NEAR(p.dielectric_f0.x, 2.0f * f0 * 0.5f, 1e-6f);
    EXPECT_NEAR(p.dielectric_f0.y, f0 * 0.5f, 1e-6f);
    EXPECT_NEAR(p.dielectric_f0.z, 0.5f, 1e-6f);
    EXPECT_EQ(p.dielectric_f90, 0.5f);
    EXPECT_FLOAT_EQ(brdf_params(make_material(vec3(0.5f), 0.0f, 0.0f)).alpha, BRDF_MIN_ALPHA);
    EXPECT_FLOAT_EQ(brdf_params(make_material(vec3(0.5f), 0.0f, 0.5f)).alpha, 0.25f);
}

// At normal incidence and reflection h = n: f = (1-m)(f0 D V + (1 - max f0) base/pi) + m base D V
// with D = 1 / (pi alpha^2) and V = 1/4.
TEST(Brdf, NormalIncidenceClosedForm) {
    vec3 n(0.0f, 0.0f, 1.0f);
    Material m = make_material(vec3(0.6f, 0.3f, 0.1f), 0.25f, 0.6f);
    float alpha = 0.36f, dv = 0.25f / (PI * alpha * alpha);
    vec3 base(0.6f, 0.3f, 0.1f);
    vec3 expected = 0.75f * (vec3(0.04f) * dv + 0.96f * base * INV_PI) + 0.25f * base * dv;
    vec3 f = brdf_eval(m, n, n);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], expected[c], 1e-5f * expected[c]) << c;
}

TEST(Brdf, MatchesTheTextbookEvaluation) {
    UniformSource source(1);
    for (const NamedMaterial& nm : test_materials()) {
        for (int k = 0; k < 2000; ++k) {
            vec3 wo = sample_uniform_hemisphere(source.next2());
            vec3 wi = sample_uniform_hemisphere(source.next2());
            if (wo.z < 0.01f || wi.z < 0.01f) continue;
            dvec3 expected = reference_brdf(nm.material, wo, wi);
            vec3 f = brdf_eval(nm.material, wo, wi);
            for (int c = 0; c < 3; ++c) {
                ASSERT_NEAR(f[c], expected[c], 2e-4 * expected[c] + 1e-7)
                    << nm.name << " channel " << c;
            }
        }
    }
}

TEST(Brdf, Reciprocal) {
    UniformSource source(2);
    for (const NamedMaterial& nm : test_materials()) {
        for (int k = 0; k < 2000; ++k) {
            vec3 wo = sample_uniform_hemisphere(source.next2());
            vec3 wi = sample_uniform_hemisphere(source.next2());
            vec3 a = brdf_eval(nm.material, wo, wi), b = brdf_eval(nm.material, wi, wo);
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(a[c], b[c], 1e-5f * a[c] + 1e-8f) << nm.name;
        }
    }
}

// Directions on or below the surface reflect nothing and are never sampled.
TEST(Brdf, BelowTheSurfaceIsZero) {
    Material m = make_material(vec3(0.5f), 0.3f, 0.4f);
    vec3 up = normalize(vec3(0.2f, 0.1f, 0.9f)), down = normalize(vec3(0.2f, 0.1f, -0.9f));
    vec3 flat = vec3(1.0f, 0.0f, 0.0f);
    EXPECT_EQ(brdf_eval(m, up, down), vec3(0.0f));
    EXPECT_EQ(brdf_eval(m, down, up), vec3(0.0f));
    EXPECT_EQ(brdf_eval(m, up, flat), vec3(0.0f));
    EXPECT_EQ(brdf_pdf(m, up, down), 0.0f);
    EXPECT_EQ(brdf_pdf(m, down, up), 0.0f);
    EXPECT_EQ(brdf_sample(m, down, vec3(0.3f, 0.5f, 0.5f)).pdf, 0.0f);
    EXPECT_EQ(brdf_sample(m, flat, vec3(0.3f, 0.5f, 0.5f)).pdf, 0.0f);
}

// Specular 0 turns a dielectric into Lambert: f = base / pi everywhere, only the cosine lobe.
TEST(Brdf, SpecularZeroIsLambert) {
    Material m = make_material(vec3(0.7f, 0.2f, 0.4f), 0.0f, 0.3f, 0.0f);
    UniformSource source(3);
    for (int k = 0; k < 1000; ++k) {
        vec3 wo = sample_uniform_hemisphere(source.next2());
        vec3 wi = sample_uniform_hemisphere(source.next2());
        vec3 f = brdf_eval(m, wo, wi);
        EXPECT_NEAR(f.x, 0.7f * INV_PI, 1e-6f);
        EXPECT_NEAR(f.y, 0.2f * INV_PI, 1e-6f);
        EXPECT_NEAR(brdf_pdf(m, wo, wi), cosine_hemisphere_pdf(wi), 1e-6f);
    }
    EXPECT_EQ(brdf_specular_probability(brdf_params(m), vec3(0.0f, 0.0f, 1.0f)), 0.0f);
}

TEST(Brdf, LobeProbabilities) {
    vec3 wo = normalize(vec3(0.3f, 0.0f, 0.8f));
    EXPECT_EQ(brdf_specular_probability(brdf_params(make_material(vec3(0.5f), 1.0f, 0.3f)), wo),
              1.0f);
    EXPECT_EQ(brdf_specular_probability(brdf_params(make_material(vec3(0.0f), 0.0f, 0.3f)), wo),
              1.0f);
    for (const NamedMaterial& nm : test_materials()) {
        float ps = brdf_specular_probability(brdf_params(nm.material), wo);
        EXPECT_GE(ps, 0.0f);
        EXPECT_LE(ps, 1.0f);
    }
    // A white dielectric sends most samples to the diffuse lobe, a half-metal more to specular.
    float white = brdf_specular_probability(brdf_params(make_material(vec3(1.0f), 0.0f, 0.3f)), wo);
    float half = brdf_specular_probability(brdf_params(make_material(vec3(1.0f), 0.5f, 0.3f)), wo);
    EXPECT_NEAR(white, BRDF_MIN_LOBE_PROBABILITY, 1e-6f);
    EXPECT_GT(half, 0.4f);
}

// ---------------------------------------------------------------------------------------------
// Sampling

TEST(BrdfSampling, ChiSquareAgainstThePdf) {
    std::uint64_t seed = 100;
    for (const NamedMaterial& nm : test_materials()) {
        for (float cos_o : kCosines) {
            vec3 wo = view_direction(cos_o);
            std::string label = nm.name + " cos_o " + std::to_string(cos_o);
            Chi2Result r =
                chi2_sampler([&](vec3 u) { return brdf_direction(nm.material, wo, u); },
                             [&](vec3 wi) { return brdf_pdf(nm.material, wo, wi); }, seed++, label);
            EXPECT_TRUE(r.passed) << label << ": " << r.message;
        }
    }
}

// The pdf integrates to at most 1 (the rest is the specular lobe's mass below the surface),
// to exactly 1 for Lambert, and to the fraction of samples that succeed.
TEST(BrdfSampling, PdfIntegratesToTheSampledMass) {
    for (const NamedMaterial& nm : test_materials()) {
        for (float cos_o : kCosines) {
            vec3 wo = view_direction(cos_o);
            double mass = integrate([&](vec3 wi) { return double(brdf_pdf(nm.material, wo, wi)); });
            UniformSource source(7);
            int valid = 0, n = 100000;
            for (int k = 0; k < n; ++k)
                valid += brdf_sample(nm.material, wo, source.next3()).pdf > 0.0f;
            double sampled = double(valid) / n, error = std::sqrt(sampled * (1.0 - sampled) / n);
            EXPECT_LE(mass, 1.0 + 2e-3) << nm.name << " " << cos_o;
            EXPECT_NEAR(mass, sampled, 4.0 * error + 2e-3) << nm.name << " " << cos_o;
        }
    }
    vec3 wo = view_direction(0.15f);
    EXPECT_NEAR(
        integrate([&](vec3 wi) { return double(brdf_pdf(test_materials()[0].material, wo, wi)); }),
        1.0, 1e-4);
}

// Every sample's weight is f cos / pdf with the pdf that brdf_pdf reports for its direction.
TEST(BrdfSampling, WeightIsEvalTimesCosineOverPdf) {
    UniformSource source(8);
    for (const NamedMaterial& nm : test_materials()) {
        for (float cos_o : {1.0f, 0.6f, 0.15f, 0.01f}) {
            vec3 wo = view_direction(cos_o);
            for (int k = 0; k < 2000; ++k) {
                BrdfSample s = brdf_sample(nm.material, wo, source.next3());
                if (s.pdf <= 0.0f) continue;
                float pdf = brdf_pdf(nm.material, wo, s.wi);
                vec3 expected = brdf_eval(nm.material, wo, s.wi) * s.wi.z / pdf;
                ASSERT_NEAR(s.pdf, pdf, 1e-5f * pdf) << nm.name;
                ASSERT_FALSE(s.is_delta);
                ASSERT_NEAR(length(s.wi), 1.0f, 1e-5f);
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(s.weight[c], expected[c], 1e-5f * expected[c] + 1e-9f);
            }
        }
    }
}

// White furnace: the directional albedo is at most 1, exactly 1 for white Lambert, and the
// mean sample weight (the estimator the renderer uses) agrees with the quadrature.
// The glTF dielectric layering weights the diffuse lobe by 1 - F(wo.h) of each wi's half
// vector, which is less than the specular lobe takes away off normal incidence: a white
// dielectric reflects more than 1 there (1.008 at cos 0.6, 1.19 at cos 0.15 for roughness
// 0.35), as the specification defines it. Its bound is checked at normal incidence only.
TEST(BrdfSampling, WhiteFurnace) {
    struct WhiteMaterial {
        std::string name;
        Material material;
        bool conserves_energy_off_normal;
    };
    std::vector<WhiteMaterial> white = {
        {"white lambert", make_material(vec3(1.0f), 0.0f, 0.5f, 0.0f), true},
        {"white dielectric rough", make_material(vec3(1.0f), 0.0f, 0.8f), false},
        {"white dielectric glossy", make_material(vec3(1.0f), 0.0f, 0.35f), false},
        {"white metal", make_material(vec3(1.0f), 1.0f, 0.5f), true},
        {"white half metal", make_material(vec3(1.0f), 0.5f, 0.4f, 0.8f, vec3(1.0f), 2.0f), true},
    };
    std::uint64_t seed = 200;
    for (const WhiteMaterial& wm : white) {
        for (float cos_o : kCosines) {
            vec3 wo = view_direction(cos_o);
            // White: the three channels are equal, one quadrature does.
            double quadrature = albedo_quadrature(wm.material, wo, 0);
            Estimate e = albedo_sampled(
                [&](vec3 u) { return brdf_sample(wm.material, wo, u).weight; }, 100000, seed++);
            if (wm.conserves_energy_off_normal || cos_o == 1.0f) {
                EXPECT_LE(quadrature, 1.0 + 1e-3) << wm.name << " " << cos_o;
            }
            EXPECT_NEAR(e.mean.x, quadrature, 5.0 * e.error.x + 2e-3) << wm.name << " " << cos_o;
        }
    }
    for (float cos_o : kCosines)
        EXPECT_NEAR(albedo_quadrature(white[0].material, view_direction(cos_o), 0), 1.0, 1e-4);
    // Lambert sampled by the cosine: every weight is the albedo itself.
    BrdfSample s = brdf_sample(white[0].material, view_direction(0.3f), vec3(0.5f, 0.25f, 0.75f));
    EXPECT_NEAR(s.weight.x, 1.0f, 1e-5f);
}

// A near-mirror (roughness 0, alpha clamped): finite weights, directions at the mirror, and a
// white metal's albedo close to 1.
TEST(BrdfSampling, NearMirror) {
    Material m = make_material(vec3(1.0f), 1.0f, 0.0f);
    for (float cos_o : {1.0f, 0.6f, 0.15f}) {
        vec3 wo = view_direction(cos_o);
        vec3 mirror = vec3(-wo.x, -wo.y, wo.z);
        UniformSource source(9);
        double sum = 0.0;
        int n = 20000, near_mirror = 0;
        for (int k = 0; k < n; ++k) {
            BrdfSample s = brdf_sample(m, wo, source.next3());
            ASSERT_TRUE(std::isfinite(s.weight.x) && std::isfinite(s.pdf));
            near_mirror += dot(s.wi, mirror) > 0.999f;
            sum += s.weight.x;
        }
        // GGX's tails hold P(theta_h > t) ~ alpha^2 / t^2: 0.2% of the samples beyond 2.6 degrees.
        EXPECT_GT(near_mirror, int(0.99 * n)) << cos_o;
        EXPECT_NEAR(sum / n, 1.0, 0.01) << cos_o;
    }
}

// ---------------------------------------------------------------------------------------------
// The direction mixture

// With c = 0 the interface is the BRDF, bit for bit.
TEST(Direction, WithoutGuidanceIsTheBrdf) {
    UniformSource source(10);
    for (const NamedMaterial& nm : test_materials()) {
        vec3 wo = view_direction(0.6f);
        for (int k = 0; k < 500; ++k) {
            vec3 u = source.next3();
            BrdfSample b = brdf_sample(nm.material, wo, u);
            DirectionSample d = sample_direction(nm.material, wo, guide_lobe_none(), u);
            ASSERT_EQ(b.wi, d.wi);
            ASSERT_EQ(b.weight, d.weight);
            ASSERT_EQ(b.pdf, d.pdf);
            ASSERT_EQ(direction_pdf(nm.material, wo, b.wi, guide_lobe_none()),
                      brdf_pdf(nm.material, wo, b.wi));
        }
    }
}

struct MixtureCase {
    std::string name;
    Material material;
    GuideLobe lobe;
};

// Three lights' lobes (the skeleton's mixture over lights), weighted 0.5, 0.3 and 0.2; one
// axis lies below the surface, as an importance point may for a light behind a corner.
GuideLobe three_light_lobes(float exponent, float c) {
    GuideLobe g = guide_lobe(normalize(vec3(-0.5f, 0.4f, 0.3f)), exponent, c);
    g.weight[0] = 0.5f, g.total = 0.5f;
    guide_add_lobe(g, normalize(vec3(0.7f, 0.1f, 0.6f)), 0.3f);
    guide_add_lobe(g, normalize(vec3(0.1f, -0.8f, -0.2f)), 0.2f);
    return g;
}

std::vector<MixtureCase> mixture_cases() {
    vec3 axis = normalize(vec3(-0.5f, 0.4f, 0.3f));
    return {
        {"glossy dielectric, c 0.5", test_materials()[2].material, guide_lobe(axis, 10.0f, 0.5f)},
        {"rough metal, c 0.3", test_materials()[4].material, guide_lobe(axis, 4.0f, 0.3f)},
        {"Lambert, three lights, c 0.5", test_materials()[0].material,
         three_light_lobes(2.0f, 0.5f)},
        {"rough metal, three lights, c 0.75", test_materials()[4].material,
         three_light_lobes(5.0f, 0.75f)},
    };
}

TEST(Direction, MixtureChiSquareAgainstItsPdf) {
    std::uint64_t seed = 300;
    vec3 wo = view_direction(0.6f);
    for (const MixtureCase& mc : mixture_cases()) {
        auto sample = [&](vec3 u) -> std::optional<glm::vec3> {
            DirectionSample d = sample_direction(mc.material, wo, mc.lobe, u);
            if (d.pdf <= 0.0f) return std::nullopt;
            return d.wi;
        };
        Chi2Result r = chi2_sampler(
            sample, [&](vec3 wi) { return direction_pdf(mc.material, wo, wi, mc.lobe); }, seed++,
            mc.name);
        EXPECT_TRUE(r.passed) << mc.name << ": " << r.message;
    }
}

// The mixture's weights are f cos / mixture pdf, and their mean is the same albedo (unbiased).
TEST(Direction, MixtureIsUnbiased) {
    vec3 wo = view_direction(0.6f);
    for (const MixtureCase& mc : mixture_cases()) {
        UniformSource source(11);
        for (int k = 0; k < 2000; ++k) {
            DirectionSample d = sample_direction(mc.material, wo, mc.lobe, source.next3());
            if (d.pdf <= 0.0f) continue;
            float pdf = direction_pdf(mc.material, wo, d.wi, mc.lobe);
            vec3 expected = brdf_eval(mc.material, wo, d.wi) * std::max(d.wi.z, 0.0f) / pdf;
            ASSERT_NEAR(d.pdf, pdf, 1e-5f * pdf);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(d.weight[c], expected[c], 1e-5f * expected[c] + 1e-9f);
        }
        dvec3 quadrature = albedo_quadrature(mc.material, wo);
        Estimate e = albedo_sampled(
            [&](vec3 u) { return sample_direction(mc.material, wo, mc.lobe, u).weight; }, 100000,
            12);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(e.mean[c], quadrature[c], 5.0 * e.error[c] + 2e-3) << mc.name;
    }
}

}  // namespace
