// Chi-square goodness of fit: histogram, numerically integrated expectations, pooling, p-value.
#include "stats/chi2.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <sstream>

namespace vkskel::stats {

float UniformSource::next() {
    // The top 24 bits: a float in [0, 1) that is never rounded up to 1.
    return float(m_engine() >> 40) * (1.0f / 16777216.0f);
}

glm::vec2 UniformSource::next2() {
    float a = next();
    return {a, next()};
}

glm::vec3 UniformSource::next3() {
    float a = next();
    float b = next();
    return {a, b, next()};
}

namespace {

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's method on P_n.
struct Quadrature {
    std::vector<double> nodes;
    std::vector<double> weights;
};

// P_n(x) and its derivative by the three-term recurrence.
std::pair<double, double> legendre(int n, double x) {
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    double dp = n * (x * p1 - p0) / (x * x - 1.0);
    return {p1, dp};
}

Quadrature gauss_legendre(int n) {
    Quadrature q;
    for (int i = 1; i <= n; ++i) {
        double x = std::cos(std::numbers::pi * (i - 0.25) / (n + 0.5));
        for (int iteration = 0; iteration < 100; ++iteration) {
            auto [p, dp] = legendre(n, x);
            double dx = p / dp;
            x -= dx;
            if (std::abs(dx) < 1e-15) break;
        }
        double dp = legendre(n, x).second;
        q.nodes.push_back(x);
        q.weights.push_back(2.0 / ((1.0 - x * x) * dp * dp));
    }
    return q;
}

// Composite rule on [a, b]: `intervals` pieces, each with the Gauss-Legendre nodes.
Quadrature composite_rule(double a, double b, int intervals, const Quadrature& base) {
    Quadrature q;
    double width = (b - a) / intervals;
    for (int k = 0; k < intervals; ++k) {
        double mid = a + (k + 0.5) * width;
        for (std::size_t i = 0; i < base.nodes.size(); ++i) {
            q.nodes.push_back(mid + 0.5 * width * base.nodes[i]);
            q.weights.push_back(0.5 * width * base.weights[i]);
        }
    }
    return q;
}

// The mass of the cell [corner, corner + size] by the composite rule.
double cell_mass(const PointDensity& pdf, glm::dvec2 corner, glm::dvec2 size, int intervals,
                 const Quadrature& base) {
    Quadrature qx = composite_rule(corner.x, corner.x + size.x, intervals, base);
    Quadrature qy = composite_rule(corner.y, corner.y + size.y, intervals, base);
    double sum = 0.0;
    for (std::size_t b = 0; b < qy.nodes.size(); ++b) {
        for (std::size_t a = 0; a < qx.nodes.size(); ++a) {
            sum += qx.weights[a] * qy.weights[b] * pdf({qx.nodes[a], qy.nodes[b]});
        }
    }
    return sum;
}

// The cell of a point, or -1 outside the grid.
int cell_index(const Grid2D& grid, glm::dvec2 p) {
    glm::dvec2 t = (p - grid.lo) / (grid.hi - grid.lo);
    if (!(t.x >= 0.0 && t.x <= 1.0 && t.y >= 0.0 && t.y <= 1.0)) return -1;
    int i = std::min(int(t.x * grid.nx), grid.nx - 1);
    int j = std::min(int(t.y * grid.ny), grid.ny - 1);
    return i + grid.nx * j;
}

// One category of the multinomial: a cell (or the rejected samples, index -1).
struct Category {
    double expected;
    double observed;
    int index;
};

// Categories expecting fewer than 5 samples merge into one; if that one still expects fewer
// than 5, it joins the smallest remaining category.
std::vector<Category> pool(std::vector<Category> categories) {
    std::sort(categories.begin(), categories.end(),
              [](const Category& a, const Category& b) { return a.expected < b.expected; });
    Category pooled{0.0, 0.0, -2};
    std::vector<Category> kept;
    for (const Category& c : categories) {
        if (c.expected < 5.0) {
            pooled.expected += c.expected;
            pooled.observed += c.observed;
        } else {
            kept.push_back(c);
        }
    }
    if (pooled.expected >= 5.0 || kept.empty()) {
        kept.push_back(pooled);
    } else {
        kept.front().expected += pooled.expected;
        kept.front().observed += pooled.observed;
    }
    return kept;
}

// The worst categories, for a failure message.
std::string describe_worst(std::vector<Category> categories, const Grid2D& grid) {
    auto contribution = [](const Category& c) {
        return (c.observed - c.expected) * (c.observed - c.expected) / c.expected;
    };
    std::sort(categories.begin(), categories.end(), [&](const Category& a, const Category& b) {
        return contribution(a) > contribution(b);
    });
    std::ostringstream out;
    for (std::size_t k = 0; k < std::min<std::size_t>(5, categories.size()); ++k) {
        const Category& c = categories[k];
        if (c.index >= 0) {
            out << " cell(" << c.index % grid.nx << "," << c.index / grid.nx << ")";
        } else {
            out << (c.index == -1 ? " rejected" : " pooled");
        }
        out << " observed " << c.observed << " expected " << c.expected << ";";
    }
    return out.str();
}

// The histogram of the sampler's points over the grid.
struct Histogram {
    std::vector<double> counts;
    std::int64_t rejected = 0;
    std::int64_t outside = 0;
};

Histogram histogram(const PointSampler& sampler, const Grid2D& grid, const Chi2Options& options) {
    Histogram h;
    h.counts.assign(std::size_t(grid.nx) * grid.ny, 0.0);
    UniformSource source(options.seed);
    for (std::int64_t k = 0; k < options.samples; ++k) {
        std::optional<glm::dvec2> p = sampler(source);
        if (!p) {
            ++h.rejected;
            continue;
        }
        int index = cell_index(grid, *p);
        if (index < 0) {
            ++h.outside;
        } else {
            h.counts[index] += 1.0;
        }
    }
    return h;
}

// The point of the sphere at (cos theta, phi).
glm::vec3 sphere_point(glm::dvec2 p) {
    double sin_theta = std::sqrt(std::max(0.0, 1.0 - p.x * p.x));
    return glm::vec3(glm::dvec3(sin_theta * std::cos(p.y), sin_theta * std::sin(p.y), p.x));
}

// (cos theta, phi in [0, 2 pi)) of a direction.
glm::dvec2 sphere_coordinates(glm::vec3 w) {
    glm::dvec3 d = glm::normalize(glm::dvec3(w));
    double phi = std::atan2(d.y, d.x);
    if (phi < 0.0) phi += 2.0 * std::numbers::pi;
    return {std::clamp(d.z, -1.0, 1.0), phi};
}

}  // namespace

double regularized_gamma_q(double a, double x) {
    if (x <= 0.0) return 1.0;
    double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
    // Below a + 1 the series of P(a, x) converges fast; Q = 1 - P.
    if (x < a + 1.0) {
        double term = 1.0 / a, sum = term;
        for (int n = 1; n < 100000 && std::abs(term) > std::abs(sum) * 1e-16; ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return std::max(0.0, 1.0 - sum * std::exp(log_prefactor));
    }
    // Above it, the continued fraction of Q(a, x), evaluated by the modified Lentz method.
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        d = std::abs(d) < tiny ? tiny : d;
        c = b + an / c;
        c = std::abs(c) < tiny ? tiny : c;
        d = 1.0 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1.0) < 1e-16) break;
    }
    return std::exp(log_prefactor) * h;
}

double chi2_survival(double statistic, int dof) {
    return regularized_gamma_q(0.5 * dof, 0.5 * statistic);
}

double sidak_significance(double significance, int test_count) {
    return 1.0 - std::pow(1.0 - significance, 1.0 / test_count);
}

std::vector<double> integrate_cells(const PointDensity& pdf, const Grid2D& grid,
                                    const Chi2Options& options) {
    Quadrature base = gauss_legendre(options.quadrature_points);
    glm::dvec2 size = (grid.hi - grid.lo) / glm::dvec2(grid.nx, grid.ny);
    int intervals = options.quadrature_intervals;
    std::vector<double> mass(std::size_t(grid.nx) * grid.ny, 0.0);
    for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i) {
            glm::dvec2 corner = grid.lo + glm::dvec2(i, j) * size;
            double m = cell_mass(pdf, corner, size, intervals, base);
            // Where doubling the intervals changes the mass, the rule has not converged.
            if (options.refine_intervals > 0) {
                double finer = cell_mass(pdf, corner, size, 2 * intervals, base);
                m = std::abs(finer - m) > options.refine_tolerance
                        ? cell_mass(pdf, corner, size, options.refine_intervals, base)
                        : finer;
            }
            mass[i + std::size_t(grid.nx) * j] = m;
        }
    }
    return mass;
}

Chi2Result chi2_test_cells(const PointSampler& sampler, const CellMass& mass, const Grid2D& grid,
                           const Chi2Options& options) {
    Chi2Result result;
    result.threshold = sidak_significance(options.significance, options.test_count);
    Histogram h = histogram(sampler, grid, options);
    result.rejected = h.rejected;
    double n = double(options.samples);
    // One category per cell, plus the rejected samples.
    std::vector<Category> categories;
    for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i) {
            int index = i + grid.nx * j;
            double m = mass(i, j);
            result.mass += m;
            categories.push_back({n * m, h.counts[index], index});
        }
    }
    categories.push_back({n * std::max(0.0, 1.0 - result.mass), double(h.rejected), -1});
    // A sample where the density is zero, or off the grid, fails outright; so does a density
    // whose integral exceeds 1 by more than the quadrature's error.
    if (h.outside > 0) {
        result.message = std::to_string(h.outside) + " samples outside the domain";
        return result;
    }
    if (result.mass > 1.0 + options.mass_tolerance) {
        result.message = "the density integrates to " + std::to_string(result.mass) + " > 1";
        return result;
    }
    for (const Category& c : categories) {
        if (c.expected <= 0.0 && c.observed > 0.0) {
            result.message = "samples where the density is zero:" + describe_worst({c}, grid);
            return result;
        }
    }
    std::vector<Category> kept = pool(categories);
    for (const Category& c : kept) {
        result.statistic += (c.observed - c.expected) * (c.observed - c.expected) / c.expected;
    }
    result.dof = int(kept.size()) - 1;
    result.p_value = result.dof > 0 ? chi2_survival(result.statistic, result.dof) : 1.0;
    result.passed = result.p_value >= result.threshold;
    std::ostringstream out;
    out << "chi2 " << result.statistic << " dof " << result.dof << " p " << result.p_value
        << " threshold " << result.threshold << " mass " << result.mass << " rejected "
        << result.rejected << "; worst:" << describe_worst(kept, grid);
    result.message = out.str();
    return result;
}

Chi2Result chi2_test_2d(const PointSampler& sampler, const PointDensity& pdf, const Grid2D& grid,
                        const Chi2Options& options) {
    std::vector<double> masses = integrate_cells(pdf, grid, options);
    CellMass mass = [&](int i, int j) { return masses[i + std::size_t(grid.nx) * j]; };
    return chi2_test_cells(sampler, mass, grid, options);
}

Grid2D sphere_grid(int cos_theta_cells, int phi_cells) {
    Grid2D grid;
    grid.lo = {-1.0, 0.0};
    grid.hi = {1.0, 2.0 * std::numbers::pi};
    grid.nx = cos_theta_cells;
    grid.ny = phi_cells;
    return grid;
}

Chi2Result chi2_test_sphere(const DirectionSampler& sampler, const DirectionDensity& pdf,
                            const Grid2D& grid, const Chi2Options& options) {
    // d(omega) = d(cos theta) d(phi): the solid-angle density is the density of the grid's domain.
    PointSampler points = [&](UniformSource& source) -> std::optional<glm::dvec2> {
        std::optional<glm::vec3> w = sampler(source);
        if (!w) return std::nullopt;
        return sphere_coordinates(*w);
    };
    PointDensity density = [&](glm::dvec2 p) { return pdf(sphere_point(p)); };
    return chi2_test_2d(points, density, grid, options);
}

double integrate_sphere(const DirectionDensity& pdf, const Grid2D& grid,
                        const Chi2Options& options) {
    PointDensity density = [&](glm::dvec2 p) { return pdf(sphere_point(p)); };
    std::vector<double> masses = integrate_cells(density, grid, options);
    double total = 0.0;
    for (double m : masses) total += m;
    return total;
}

void print_if_verbose(const Chi2Result& result, const std::string& label) {
    if (std::getenv("VKSKEL_CHI2_VERBOSE") == nullptr) return;
    std::cerr << label << ": " << (result.passed ? "pass " : "FAIL ") << result.message << "\n";
}

}  // namespace vkskel::stats
