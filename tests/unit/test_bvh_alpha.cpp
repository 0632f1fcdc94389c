// The alpha hook of the shared traversal (shared/bvh.h) on the CPU: triangles flagged
// BVH_TRIANGLE_ALPHA are asked at each geometric hit, a refusal lets closest-hit and any-hit
// traversal go on behind them (as brute force with the same rule says), and opaque triangles
// never reach the test.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "host/bvh.h"

namespace vkskel {
namespace {

using glm::vec2;
using glm::vec3;

// Random triangles in the unit cube, every third one flagged for the alpha test.
struct AlphaScene {
    std::vector<vec3> positions;
    Bvh bvh;
};

AlphaScene make_scene(uint32_t seed) {
    AlphaScene s;
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int t = 0; t < 300; ++t) {
        vec3 c(u(random), u(random), u(random));
        for (int k = 0; k < 3; ++k)
            s.positions.push_back(c + 0.2f * vec3(u(random), u(random), u(random)) - 0.1f);
    }
    s.bvh = build_bvh(s.positions);
    for (uint32_t i = 0; i < s.bvh.triangles.size(); ++i)
        if (s.bvh.triangle_order[i] % 3 == 0)
            s.bvh.triangles[i].v0.w = glm::uintBitsToFloat(shared::BVH_TRIANGLE_ALPHA);
    return s;
}

// The rule under test: a cut-out where the barycentric u is below 0.5; counts its calls and
// remembers whether it ever saw an opaque triangle.
struct Cutout {
    const Bvh* bvh;
    int calls = 0;
    bool saw_opaque = false;
};

bool flagged(const shared::BvhTriangle& t) {
    return (glm::floatBitsToUint(t.v0.w) & shared::BVH_TRIANGLE_ALPHA) != 0u;
}

bool cutout_accepts(vec2 barycentrics) {
    return barycentrics.x >= 0.5f;
}

bool cutout_test(const void* context, uint32_t triangle, vec2 barycentrics) {
    auto* cutout = static_cast<Cutout*>(const_cast<void*>(context));
    ++cutout->calls;
    if (!flagged(cutout->bvh->triangles[triangle])) cutout->saw_opaque = true;
    return cutout_accepts(barycentrics);
}

// Brute force with the same triangle test and the same rule.
shared::BvhHit brute_force(const Bvh& bvh, const shared::BvhRay& ray) {
    shared::BvhRayState r = shared::bvh_ray_state(ray);
    shared::BvhHit best{ray.tmax, shared::INVALID_INDEX, vec2(0.0f)};
    for (uint32_t i = 0; i < bvh.triangles.size(); ++i) {
        float t;
        vec2 b;
        if (!shared::bvh_triangle_hit(bvh.triangles[i], r, best.t, t, b)) continue;
        if (flagged(bvh.triangles[i]) && !cutout_accepts(b)) continue;
        best = {t, i, b};
    }
    return best;
}

std::vector<shared::BvhRay> random_rays(uint32_t seed, int count) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<shared::BvhRay> rays;
    for (int i = 0; i < count; ++i) {
        vec3 origin = vec3(0.5f) + 1.5f * vec3(u(random), u(random), u(random));
        vec3 target = vec3(0.5f) + 0.3f * vec3(u(random), u(random), u(random));
        rays.push_back({origin, 0.0f, target - origin, 10.0f});
    }
    return rays;
}

TEST(BvhAlpha, ClosestHitSkipsRefusedTriangles) {
    AlphaScene s = make_scene(1);
    Cutout cutout{&s.bvh};
    shared::BvhView view = s.bvh.view();
    view.alpha = cutout_test;
    view.alpha_context = &cutout;
    int behind_cutout = 0;
    for (const shared::BvhRay& ray : random_rays(2, 3000)) {
        shared::BvhHit hit;
        bool found = shared::bvh_intersect_closest(view, ray, hit);
        shared::BvhHit expected = brute_force(s.bvh, ray);
        ASSERT_EQ(found, expected.triangle != shared::INVALID_INDEX);
        ASSERT_EQ(hit.triangle, expected.triangle);
        if (found) {
            ASSERT_FLOAT_EQ(hit.t, expected.t);
        }
        // A ray whose plain closest hit is a refused point shows the test at work.
        shared::BvhHit plain;
        shared::bvh_intersect_closest(s.bvh.view(), ray, plain);
        if (plain.triangle != hit.triangle) ++behind_cutout;
    }
    EXPECT_GT(behind_cutout, 50);
    EXPECT_GT(cutout.calls, 0);
    EXPECT_FALSE(cutout.saw_opaque);
}

TEST(BvhAlpha, OcclusionSeesThroughRefusedTriangles) {
    AlphaScene s = make_scene(3);
    Cutout cutout{&s.bvh};
    shared::BvhView view = s.bvh.view();
    view.alpha = cutout_test;
    view.alpha_context = &cutout;
    int differs = 0;
    for (const shared::BvhRay& ray : random_rays(4, 3000)) {
        bool expected = brute_force(s.bvh, ray).triangle != shared::INVALID_INDEX;
        ASSERT_EQ(shared::bvh_occluded(view, ray), expected);
        differs += shared::bvh_occluded(s.bvh.view(), ray) != expected;
    }
    EXPECT_GT(differs, 5);
    EXPECT_FALSE(cutout.saw_opaque);
}

TEST(BvhAlpha, NoTestMeansOpaque) {
    AlphaScene s = make_scene(5);
    Bvh unflagged = build_bvh(s.positions);
    for (const shared::BvhRay& ray : random_rays(6, 500)) {
        shared::BvhHit a, b;
        shared::bvh_intersect_closest(s.bvh.view(), ray, a);
        shared::bvh_intersect_closest(unflagged.view(), ray, b);
        ASSERT_EQ(a.triangle, b.triangle);
    }
}

}  // namespace
}  // namespace vkskel
