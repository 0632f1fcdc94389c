// Chi-square goodness-of-fit tests of a sampler against its density, as in Mitsuba 3's
// chi2 module: histogram the samples over a grid of a 2D domain, integrate the density over
// each cell numerically for the expected counts, pool the cells expecting fewer than 5, and
// compare the statistic with the chi-square distribution at a Šidák-corrected significance.
// The samples that the sampler rejects form one more category ("no sample"), so a density
// that integrates to less than 1 is tested as well.
#ifndef VKSKEL_TESTS_STATS_CHI2_H
#define VKSKEL_TESTS_STATS_CHI2_H

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel::stats {

// Uniform numbers in [0, 1) from a fixed seed, so that every test run sees the same samples.
class UniformSource {
public:
    explicit UniformSource(std::uint64_t seed) : m_engine(seed) {}
    float next();
    glm::vec2 next2();
    glm::vec3 next3();

private:
    std::mt19937_64 m_engine;
};

// A rectangle [lo, hi] split into nx * ny equal cells.
struct Grid2D {
    glm::dvec2 lo{0.0, 0.0};
    glm::dvec2 hi{1.0, 1.0};
    int nx = 32;
    int ny = 32;
};

struct Chi2Options {
    std::int64_t samples = 1'000'000;
    std::uint64_t seed = 1;
    double significance = 0.01;    // family-wise, before the Šidák correction
    int test_count = 1;            // the number of tests sharing that significance
    int quadrature_intervals = 3;  // per cell and dimension (composite Gauss-Legendre)
    int quadrature_points = 5;     // Gauss-Legendre nodes per interval
    double mass_tolerance = 1e-3;  // a density integrating to more than 1 + this fails
    // Adaptive quadrature for narrow lobes: a cell whose mass with twice the intervals differs
    // by more than refine_tolerance is integrated again with refine_intervals (0: never).
    int refine_intervals = 0;
    double refine_tolerance = 1e-7;
};

struct Chi2Result {
    bool passed = false;
    double statistic = 0.0;
    int dof = 0;
    double p_value = 0.0;
    double threshold = 0.0;     // the Šidák-corrected significance the p-value must reach
    double mass = 0.0;          // the density integrated over the grid
    std::int64_t rejected = 0;  // samples the sampler did not produce
    std::string message;        // why it failed, with the worst cells
};

// A point of the domain, or nothing when the sampler rejects the sample.
using PointSampler = std::function<std::optional<glm::dvec2>(UniformSource&)>;
using PointDensity = std::function<double(glm::dvec2)>;
// The probability mass of cell (i, j) of the grid.
using CellMass = std::function<double(int i, int j)>;
// A direction (not necessarily unit), or nothing.
using DirectionSampler = std::function<std::optional<glm::vec3>(UniformSource&)>;
using DirectionDensity = std::function<double(glm::vec3)>;

// The regularized upper incomplete gamma function Q(a, x) = Γ(a, x) / Γ(a).
double regularized_gamma_q(double a, double x);

// P(X >= statistic) for X chi-square distributed with dof degrees of freedom.
double chi2_survival(double statistic, int dof);

// The per-test significance that keeps the family-wise rate at `significance` (Šidák).
double sidak_significance(double significance, int test_count);

// The mass of every cell of the grid, integrating the density numerically (adaptively where
// options.refine_intervals asks for it).
std::vector<double> integrate_cells(const PointDensity& pdf, const Grid2D& grid,
                                    const Chi2Options& options);

// The test on a 2D domain, with the cells' masses given.
Chi2Result chi2_test_cells(const PointSampler& sampler, const CellMass& mass, const Grid2D& grid,
                           const Chi2Options& options);

// The test on a 2D domain, with the density given.
Chi2Result chi2_test_2d(const PointSampler& sampler, const PointDensity& pdf, const Grid2D& grid,
                        const Chi2Options& options);

// The grid of the sphere in (cos theta, phi): equal-area cells, cos theta in [-1, 1] (nx cells)
// and phi in [0, 2 pi) (ny cells). Density in solid angle.
Grid2D sphere_grid(int cos_theta_cells, int phi_cells);

// The test of a direction sampler on the sphere against its solid-angle density.
Chi2Result chi2_test_sphere(const DirectionSampler& sampler, const DirectionDensity& pdf,
                            const Grid2D& grid, const Chi2Options& options);

// The solid-angle density integrated over the whole sphere (1 for a sampler that never fails).
double integrate_sphere(const DirectionDensity& pdf, const Grid2D& grid,
                        const Chi2Options& options);

// Prints the result's summary to stderr when the environment sets VKSKEL_CHI2_VERBOSE, so the
// p-values of passing tests can be inspected too.
void print_if_verbose(const Chi2Result& result, const std::string& label);

}  // namespace vkskel::stats

#endif
