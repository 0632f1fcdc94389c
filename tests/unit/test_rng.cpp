// The counter-based RNG of shaders/shared/rng.h: range, determinism, uniformity in 1D and 2D
// (chi-square), independence across each of its five counters, and avalanche of the hash.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>

#include "shared/rng.h"
#include "stats/chi2.h"

namespace {

using namespace vkskel::shared;
using vkskel::stats::Chi2Options;
using vkskel::stats::Chi2Result;
using vkskel::stats::Grid2D;
using vkskel::stats::UniformSource;

// Every chi-square test of this executable shares the family-wise significance.
constexpr int kChi2Tests = 9;
constexpr std::int64_t kSamples = 2'000'000;

// The five counters, one of which a test sweeps.
struct Counters {
    uint seed = 7u;
    uint pixel = 1234u;
    uint sample_index = 5u;
    uint bounce = 2u;
    uint dimension = 3u;
};

float draw(const Counters& c) {
    return rng_float(c.seed, c.pixel, c.sample_index, c.bounce, c.dimension);
}

// The chi-square test of `draws` (k -> a point of [0, 1)^2) against the uniform density on
// an nx by ny grid.
Chi2Result chi2_uniform_grid(const std::function<glm::dvec2(uint)>& draws, int nx, int ny) {
    Grid2D grid;
    grid.nx = nx;
    grid.ny = ny;
    uint k = 0u;
    auto sampler = [&](UniformSource&) -> std::optional<glm::dvec2> { return draws(k++); };
    const double cell = 1.0 / (double(nx) * ny);
    Chi2Options options;
    options.samples = kSamples;
    options.test_count = kChi2Tests;
    Chi2Result r = vkskel::stats::chi2_test_cells(
        sampler, [=](int, int) { return cell; }, grid, options);
    vkskel::stats::print_if_verbose(
        r, ::testing::UnitTest::GetInstance()->current_test_info()->name());
    return r;
}

// Sweeps one counter (k -> counters): the pair (draw(at(k)), draw(partner(k))) must be
// uniform on [0, 1)^2, i.e. each uniform and the two independent.
Chi2Result chi2_pairs(const std::function<Counters(uint)>& at,
                      const std::function<Counters(uint)>& partner, int cells) {
    return chi2_uniform_grid([&](uint k) { return glm::dvec2(draw(at(k)), draw(partner(k))); },
                             cells, cells);
}

// The 1D test: 1000 bins along x, one along y.
Chi2Result chi2_uniform(const std::function<Counters(uint)>& at) {
    return chi2_uniform_grid([&](uint k) { return glm::dvec2(draw(at(k)), 0.5); }, 1000, 1);
}

TEST(Rng, FloatsLieInTheHalfOpenUnitInterval) {
    EXPECT_EQ(rng_to_float(0u), 0.0f);
    EXPECT_LT(rng_to_float(0xffffffffu), 1.0f);
    EXPECT_EQ(rng_to_float(0xffffffffu), 1.0f - 1.0f / 16777216.0f);
    for (uint i = 0u; i < 100000u; ++i) {
        float u = rng_float(i, 0u, 0u, 0u, 0u);
        ASSERT_GE(u, 0.0f);
        ASSERT_LT(u, 1.0f);
    }
}

// The same counters give the same number, and the key helpers walk the dimensions in order.
TEST(Rng, DeterministicAndKeyedByDimension) {
    EXPECT_EQ(rng_hash(1u, 2u, 3u, 4u, 5u), rng_hash(1u, 2u, 3u, 4u, 5u));
    RngKey key = rng_key(1u, 2u, 3u, 4u);
    EXPECT_EQ(rng_next(key), rng_float(1u, 2u, 3u, 4u, 0u));
    vec2 ab = rng_next2(key);
    EXPECT_EQ(ab.x, rng_float(1u, 2u, 3u, 4u, 1u));
    EXPECT_EQ(ab.y, rng_float(1u, 2u, 3u, 4u, 2u));
    vec3 c = rng_next3(key);
    EXPECT_EQ(c.z, rng_float(1u, 2u, 3u, 4u, 5u));
    EXPECT_EQ(key.dimension, 6u);
    vec2 d = rng_float2(1u, 2u, 3u, 4u, 7u);
    EXPECT_EQ(d.x, rng_float(1u, 2u, 3u, 4u, 7u));
    EXPECT_EQ(d.y, rng_float(1u, 2u, 3u, 4u, 8u));
}

// Each counter changes the value: swapping two counters' values does too.
TEST(Rng, EveryCounterMatters) {
    uint base = rng_hash(1u, 2u, 3u, 4u, 5u);
    EXPECT_NE(base, rng_hash(9u, 2u, 3u, 4u, 5u));
    EXPECT_NE(base, rng_hash(1u, 9u, 3u, 4u, 5u));
    EXPECT_NE(base, rng_hash(1u, 2u, 9u, 4u, 5u));
    EXPECT_NE(base, rng_hash(1u, 2u, 3u, 9u, 5u));
    EXPECT_NE(base, rng_hash(1u, 2u, 3u, 4u, 9u));
    EXPECT_NE(base, rng_hash(1u, 3u, 2u, 4u, 5u));
    EXPECT_NE(base, rng_hash(1u, 2u, 3u, 5u, 4u));
}

// Flipping any single input bit flips each output bit with probability close to 1/2.
TEST(Rng, Avalanche) {
    UniformSource source(3);
    for (int which = 0; which < 5; ++which) {
        double flipped = 0.0;
        const int trials = 4000;
        for (int t = 0; t < trials; ++t) {
            uint in[5];
            for (uint& v : in) v = uint(source.next() * 4294967296.0);
            uint before = rng_hash(in[0], in[1], in[2], in[3], in[4]);
            in[which] ^= 1u << (t % 32);
            uint after = rng_hash(in[0], in[1], in[2], in[3], in[4]);
            flipped += std::popcount(before ^ after);
        }
        EXPECT_NEAR(flipped / (32.0 * trials), 0.5, 0.01) << "counter " << which;
    }
}

TEST(Rng, UniformAlongPixels) {
    Chi2Result r = chi2_uniform([](uint k) { return Counters{.pixel = k}; });
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Rng, UniformAlongDimensions) {
    Chi2Result r = chi2_uniform([](uint k) { return Counters{.dimension = k}; });
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(Rng, UniformAlongSeeds) {
    Chi2Result r = chi2_uniform([](uint k) { return Counters{.seed = k}; });
    EXPECT_TRUE(r.passed) << r.message;
}

// Consecutive dimensions of one vertex are independent (what a 2D warp consumes).
TEST(Rng, IndependentAcrossDimensions) {
    Chi2Result r = chi2_pairs([](uint k) { return Counters{.pixel = k}; },
                              [](uint k) { return Counters{.pixel = k, .dimension = 4u}; }, 32);
    EXPECT_TRUE(r.passed) << r.message;
}

// The same dimension at consecutive bounces.
TEST(Rng, IndependentAcrossBounces) {
    Chi2Result r = chi2_pairs([](uint k) { return Counters{.pixel = k}; },
                              [](uint k) { return Counters{.pixel = k, .bounce = 3u}; }, 32);
    EXPECT_TRUE(r.passed) << r.message;
}

// Neighbouring pixels.
TEST(Rng, IndependentAcrossPixels) {
    Chi2Result r = chi2_pairs([](uint k) { return Counters{.pixel = 2u * k}; },
                              [](uint k) { return Counters{.pixel = 2u * k + 1u}; }, 32);
    EXPECT_TRUE(r.passed) << r.message;
}

// Consecutive samples of one pixel.
TEST(Rng, IndependentAcrossSamples) {
    Chi2Result r = chi2_pairs([](uint k) { return Counters{.pixel = k}; },
                              [](uint k) { return Counters{.pixel = k, .sample_index = 6u}; }, 32);
    EXPECT_TRUE(r.passed) << r.message;
}

// Seeds next to each other give unrelated images.
TEST(Rng, IndependentAcrossSeeds) {
    Chi2Result r = chi2_pairs([](uint k) { return Counters{.dimension = k}; },
                              [](uint k) { return Counters{.seed = 8u, .dimension = k}; }, 32);
    EXPECT_TRUE(r.passed) << r.message;
}

// Fine 2D structure: a 2D warp's two numbers on a 200 x 200 grid.
TEST(Rng, Uniform2DFineGrid) {
    Chi2Result r =
        chi2_pairs([](uint k) { return Counters{.sample_index = k, .dimension = 0u}; },
                   [](uint k) { return Counters{.sample_index = k, .dimension = 1u}; }, 200);
    EXPECT_TRUE(r.passed) << r.message;
}

}  // namespace
