// The warps of shaders/shared/sampling.h against their pdfs (chi-square, Šidák-corrected),
// their pdfs' normalization, frames, the power heuristic, and the chi-square helper itself.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "shared/sampling.h"
#include "stats/chi2.h"

namespace {

using namespace vkskel::shared;
using vkskel::stats::Chi2Options;
using vkskel::stats::Chi2Result;
using vkskel::stats::UniformSource;

// Every chi-square test of this executable shares the family-wise significance.
constexpr int kChi2Tests = 18;

Chi2Options chi2_options(std::uint64_t seed) {
    Chi2Options options;
    options.samples = 400'000;
    options.seed = seed;
    options.test_count = kChi2Tests;
    return options;
}

// 40 cells in cos(theta) put grid lines at every multiple of 0.05 (0 and 0.5 included), where
// the cone's and the hemispheres' densities jump.
vkskel::stats::Grid2D sphere_grid() {
    return vkskel::stats::sphere_grid(40, 80);
}

// A direction warp and its pdf on the sphere.
Chi2Result chi2_direction(const std::function<vec3(vec2)>& warp,
                          const std::function<float(vec3)>& pdf, std::uint64_t seed) {
    auto sampler = [&](UniformSource& source) -> std::optional<glm::vec3> {
        return warp(source.next2());
    };
    auto density = [&](glm::vec3 w) { return double(pdf(w)); };
    Chi2Result r =
        vkskel::stats::chi2_test_sphere(sampler, density, sphere_grid(), chi2_options(seed));
    vkskel::stats::print_if_verbose(
        r, ::testing::UnitTest::GetInstance()->current_test_info()->name());
    return r;
}

// The pdf integrated over the sphere.
double sphere_integral(const std::function<float(vec3)>& pdf) {
    Chi2Options options;
    options.quadrature_intervals = 4;
    return vkskel::stats::integrate_sphere([&](glm::vec3 w) { return double(pdf(w)); },
                                           sphere_grid(), options);
}

// Directions of the grazing, oblique and normal kinds, for GGX.
vec3 direction_at(float cos_theta, float phi) {
    return spherical_direction(cos_theta, phi);
}

// ---------------------------------------------------------------------------------------------
// The chi-square helper

// The chi-square survival function for an even number of degrees of freedom, exactly.
double chi2_survival_even(double x, int dof) {
    double sum = 0.0, log_term = 0.0;
    for (int i = 0; i < dof / 2; ++i) {
        if (i > 0) log_term += std::log(0.5 * x) - std::log(double(i));
        sum += std::exp(log_term - 0.5 * x);
    }
    return sum;
}

TEST(Chi2Helper, SurvivalMatchesClosedForms) {
    for (double x : {0.1, 1.0, 3.841458820694124, 10.0, 30.0}) {
        EXPECT_NEAR(vkskel::stats::chi2_survival(x, 1), std::erfc(std::sqrt(0.5 * x)), 1e-12) << x;
    }
    for (int dof : {2, 4, 10, 100, 1000, 3000}) {
        for (double f : {0.5, 0.9, 1.0, 1.1, 1.5}) {
            double x = f * dof;
            EXPECT_NEAR(vkskel::stats::chi2_survival(x, dof), chi2_survival_even(x, dof), 1e-10)
                << dof << " " << x;
        }
    }
}

TEST(Chi2Helper, SidakCorrection) {
    EXPECT_NEAR(vkskel::stats::sidak_significance(0.01, 1), 0.01, 1e-15);
    double s = vkskel::stats::sidak_significance(0.01, 20);
    EXPECT_NEAR(1.0 - std::pow(1.0 - s, 20), 0.01, 1e-12);
}

// The helper must reject a sampler whose pdf is wrong: cosine samples against a uniform pdf.
TEST(Chi2Helper, RejectsAWrongPdf) {
    Chi2Result r = chi2_direction(sample_cosine_hemisphere, uniform_hemisphere_pdf, 99);
    EXPECT_FALSE(r.passed) << r.message;
    EXPECT_LT(r.p_value, 1e-6);
}

// ... and one that leaves the pdf's support.
TEST(Chi2Helper, RejectsSamplesOutsideTheSupport) {
    auto cone = [](vec3 w) { return uniform_cone_pdf(w, 0.5f); };
    Chi2Result r = chi2_direction([](vec2 u) { return sample_uniform_cone(u, 0.45f); }, cone, 98);
    EXPECT_FALSE(r.passed) << r.message;
}

// A 2D density with a mass below one: the rejected samples are one more category.
TEST(Chi2Helper, CountsRejectedSamples) {
    vkskel::stats::Grid2D grid;
    grid.nx = grid.ny = 16;
    auto sampler = [](UniformSource& source) -> std::optional<glm::dvec2> {
        glm::vec2 u = source.next2();
        if (u.x + u.y > 1.5f) return std::nullopt;
        return glm::dvec2(u);
    };
    // The right mass passes, a density claiming no rejection fails.
    auto half = [](glm::dvec2 p) { return p.x + p.y > 1.5 ? 0.0 : 1.0; };
    auto cells_right = [](int i, int j) {
        return (i + j + 2 <= 24) ? 1.0 / 256 : (i + j + 1 == 24 ? 0.5 / 256 : 0.0);
    };
    auto cells_wrong = [](int, int) { return 1.0 / 256; };
    Chi2Result right = vkskel::stats::chi2_test_cells(sampler, cells_right, grid, chi2_options(5));
    Chi2Result wrong = vkskel::stats::chi2_test_cells(sampler, cells_wrong, grid, chi2_options(5));
    EXPECT_TRUE(right.passed) << right.message;
    EXPECT_FALSE(wrong.passed) << wrong.message;
    EXPECT_NEAR(vkskel::stats::integrate_cells(half, grid, chi2_options(5))[0], 1.0 / 256, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Sphere, hemisphere, cone, power cosine

TEST(Warps, UniformSphere) {
    Chi2Result r = chi2_direction(
        sample_uniform_sphere, [](vec3) { return uniform_sphere_pdf(); }, 1);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, UniformHemisphere) {
    Chi2Result r = chi2_direction(sample_uniform_hemisphere, uniform_hemisphere_pdf, 2);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, CosineHemisphere) {
    Chi2Result r = chi2_direction(sample_cosine_hemisphere, cosine_hemisphere_pdf, 3);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, UniformCone) {
    Chi2Result r = chi2_direction([](vec2 u) { return sample_uniform_cone(u, 0.5f); },
                                  [](vec3 w) { return uniform_cone_pdf(w, 0.5f); }, 4);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, PowerCosine) {
    std::uint64_t seed = 10;
    for (float s : {1.0f, 8.0f, 40.0f}) {
        Chi2Result r = chi2_direction([s](vec2 u) { return sample_power_cosine(u, s); },
                                      [s](vec3 w) { return power_cosine_pdf(w.z, s); }, seed++);
        EXPECT_TRUE(r.passed) << "s=" << s << " " << r.message;
    }
}

// Around a tilted axis, so the lobe crosses cells in theta and phi and the frame is exercised.
TEST(Warps, PowerCosineAroundAnAxis) {
    vec3 axis = normalize(vec3(0.6f, -0.3f, -0.5f));
    Chi2Result r =
        chi2_direction([&](vec2 u) { return sample_power_cosine_around(axis, 6.0f, u); },
                       [&](vec3 w) { return power_cosine_around_pdf(axis, w, 6.0f); }, 13);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, PdfsIntegrateToOne) {
    EXPECT_NEAR(sphere_integral([](vec3) { return uniform_sphere_pdf(); }), 1.0, 1e-4);
    EXPECT_NEAR(sphere_integral(uniform_hemisphere_pdf), 1.0, 1e-4);
    EXPECT_NEAR(sphere_integral(cosine_hemisphere_pdf), 1.0, 1e-4);
    EXPECT_NEAR(sphere_integral([](vec3 w) { return uniform_cone_pdf(w, 0.5f); }), 1.0, 1e-4);
    for (float s : {0.5f, 1.0f, 8.0f, 40.0f}) {
        EXPECT_NEAR(sphere_integral([s](vec3 w) { return power_cosine_pdf(w.z, s); }), 1.0, 1e-3)
            << s;
    }
}

// The warps' outputs are unit vectors inside their support, also at the corners of [0, 1)^2.
TEST(Warps, UnitAndInsideTheSupportAtTheCorners) {
    const float one = 0.99999994f;
    for (vec2 u : {vec2(0.0f), vec2(one, 0.0f), vec2(0.0f, one), vec2(one)}) {
        EXPECT_NEAR(length(sample_uniform_sphere(u)), 1.0f, 1e-6f);
        EXPECT_GT(sample_uniform_hemisphere(u).z, 0.0f);
        EXPECT_GT(sample_cosine_hemisphere(u).z, 0.0f);
        EXPECT_GE(sample_uniform_cone(u, 0.5f).z, 0.5f);
        EXPECT_GT(sample_power_cosine(u, 20.0f).z, 0.0f);
        EXPECT_TRUE(std::isfinite(sample_power_cosine(u, 0.0f).z));
    }
}

// ---------------------------------------------------------------------------------------------
// Triangles

// Barycentrics (b1, b2) are uniform over the half of the unit square below the diagonal; the
// grid's diagonal cells are exactly half inside, so the cells' masses are known exactly.
TEST(Warps, UniformTriangle) {
    vkskel::stats::Grid2D grid;
    grid.nx = grid.ny = 40;
    auto sampler = [](UniformSource& source) -> std::optional<glm::dvec2> {
        vec3 b = sample_uniform_triangle(source.next2());
        if (std::abs(b.x + b.y + b.z - 1.0f) > 1e-6f || b.x < 0.0f) return glm::dvec2(-1.0);
        return glm::dvec2(b.y, b.z);
    };
    auto mass = [&](int i, int j) {
        double cell = 2.0 / (grid.nx * grid.ny);
        return i + j + 2 <= grid.nx ? cell : (i + j + 1 == grid.nx ? 0.5 * cell : 0.0);
    };
    Chi2Result r = vkskel::stats::chi2_test_cells(sampler, mass, grid, chi2_options(20));
    vkskel::stats::print_if_verbose(r, "UniformTriangle");
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Warps, TrianglePointAndAreaPdf) {
    vec3 p0(1.0f, 0.0f, 0.0f), p1(0.0f, 2.0f, 0.0f), p2(0.0f, 0.0f, 3.0f);
    float area = 0.5f * std::sqrt(36.0f + 9.0f + 4.0f);
    EXPECT_NEAR(triangle_area(p0, p1, p2), area, 1e-5f);
    EXPECT_NEAR(uniform_triangle_pdf(p0, p1, p2), 1.0f / area, 1e-5f);
    // Points lie on the triangle's plane x + y/2 + z/3 = 1 and inside it.
    UniformSource source(21);
    for (int k = 0; k < 1000; ++k) {
        vec3 p = sample_triangle_point(p0, p1, p2, source.next2());
        EXPECT_NEAR(p.x + p.y / 2.0f + p.z / 3.0f, 1.0f, 1e-5f);
        EXPECT_GE(glm::min(p.x, glm::min(p.y, p.z)), -1e-6f);
    }
}

TEST(Warps, AreaToSolidAngle) {
    EXPECT_FLOAT_EQ(pdf_area_to_solid_angle(0.5f, 4.0f, 0.5f), 4.0f);
    EXPECT_FLOAT_EQ(pdf_area_to_solid_angle(0.5f, 4.0f, -0.5f), 4.0f);
    EXPECT_EQ(pdf_area_to_solid_angle(0.5f, 4.0f, 0.0f), 0.0f);
}

// ---------------------------------------------------------------------------------------------
// GGX

struct GgxCase {
    float alpha;
    float cos_o;  // on the grid's lines: the reflection pdf jumps at cos(theta_i) = -cos_o
};

const GgxCase kGgxCases[] = {{0.5f, 1.0f}, {0.3f, 0.7f}, {0.8f, 0.1f}, {0.15f, 0.5f}};

// The normal distribution is normalized: the integral of D(h) cos(theta_h) is 1.
TEST(Ggx, ProjectedNormalDistributionIntegratesToOne) {
    for (float alpha : {0.1f, 0.3f, 0.6f, 1.0f}) {
        EXPECT_NEAR(sphere_integral([=](vec3 h) { return ggx_d(h, alpha) * h.z; }), 1.0, 2e-3)
            << alpha;
    }
}

// The visible normals from wo integrate to one (checks G1 against D), and so does the
// density of their reflections over the whole sphere.
TEST(Ggx, VisibleNormalPdfsIntegrateToOne) {
    for (const GgxCase& c : kGgxCases) {
        vec3 wo = direction_at(c.cos_o, 0.4f);
        EXPECT_NEAR(sphere_integral([&](vec3 h) { return ggx_vndf_pdf(wo, h, c.alpha); }), 1.0,
                    2e-3)
            << c.alpha;
        EXPECT_NEAR(sphere_integral([&](vec3 wi) { return ggx_reflection_pdf(wo, wi, c.alpha); }),
                    1.0, 2e-3)
            << c.alpha;
    }
}

TEST(Ggx, VisibleNormalSampling) {
    std::uint64_t seed = 30;
    for (const GgxCase& c : kGgxCases) {
        vec3 wo = direction_at(c.cos_o, 0.4f);
        Chi2Result r = chi2_direction([&](vec2 u) { return sample_ggx_vndf(wo, c.alpha, u); },
                                      [&](vec3 h) { return ggx_vndf_pdf(wo, h, c.alpha); }, seed++);
        EXPECT_TRUE(r.passed) << "alpha " << c.alpha << " cos_o " << c.cos_o << " " << r.message;
    }
}

TEST(Ggx, ReflectedVisibleNormalSampling) {
    std::uint64_t seed = 40;
    for (const GgxCase& c : kGgxCases) {
        vec3 wo = direction_at(c.cos_o, 0.4f);
        Chi2Result r = chi2_direction(
            [&](vec2 u) { return reflect_about(wo, sample_ggx_vndf(wo, c.alpha, u)); },
            [&](vec3 wi) { return ggx_reflection_pdf(wo, wi, c.alpha); }, seed++);
        EXPECT_TRUE(r.passed) << "alpha " << c.alpha << " cos_o " << c.cos_o << " " << r.message;
    }
}

TEST(Ggx, MaskingLimits) {
    EXPECT_FLOAT_EQ(ggx_g1(vec3(0.0f, 0.0f, 1.0f), 0.5f), 1.0f);
    EXPECT_EQ(ggx_g1(vec3(1.0f, 0.0f, 0.0f), 0.5f), 0.0f);
    EXPECT_EQ(ggx_g1(normalize(vec3(1.0f, 0.0f, -0.1f)), 0.5f), 0.0f);
    // A near-mirror still has its peak of 1 / (pi alpha^2) at the normal.
    EXPECT_NEAR(ggx_d(vec3(0.0f, 0.0f, 1.0f), 1e-3f) * PI * 1e-6f, 1.0f, 1e-5f);
}

// ---------------------------------------------------------------------------------------------
// Frames and MIS

TEST(Frame, OrthonormalRightHandedAndInvertible) {
    UniformSource source(50);
    std::vector<vec3> normals = {vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0),
                                 normalize(vec3(1e-4f, 0, -1))};
    for (int k = 0; k < 1000; ++k) normals.push_back(sample_uniform_sphere(source.next2()));
    for (vec3 n : normals) {
        Frame f = frame_from_normal(n);
        EXPECT_NEAR(dot(f.t, f.b), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(f.t, f.n), 0.0f, 1e-5f);
        EXPECT_NEAR(dot(f.b, f.n), 0.0f, 1e-5f);
        EXPECT_NEAR(length(f.t), 1.0f, 1e-5f);
        EXPECT_NEAR(length(f.b), 1.0f, 1e-5f);
        EXPECT_NEAR(dot(cross(f.t, f.b), f.n), 1.0f, 1e-5f);
        vec3 v = sample_uniform_sphere(source.next2());
        EXPECT_NEAR(length(frame_to_local(f, frame_to_world(f, v)) - v), 0.0f, 1e-5f);
        EXPECT_NEAR(frame_to_local(f, n).z, 1.0f, 1e-5f);
    }
}

TEST(PowerHeuristic, WeightsSumToOneAndSurviveExtremes) {
    EXPECT_FLOAT_EQ(power_heuristic(1.0f, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(power_heuristic(3.0f, 1.0f), 0.9f);
    EXPECT_EQ(power_heuristic(0.0f, 1.0f), 0.0f);
    EXPECT_EQ(power_heuristic(1.0f, 0.0f), 1.0f);
    for (float a : {1e-30f, 0.3f, 2.0f, 1e30f}) {
        for (float b : {1e-30f, 0.7f, 5.0f, 1e30f}) {
            EXPECT_NEAR(power_heuristic(a, b) + power_heuristic(b, a), 1.0f, 1e-6f)
                << a << " " << b;
        }
    }
    EXPECT_FLOAT_EQ(power_heuristic(FLOAT_MAX, FLOAT_MAX), 0.5f);
}

}  // namespace
