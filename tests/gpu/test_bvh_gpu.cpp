// The BVH traversal on the device (the bvh_trace kernel, the code the wavefront runs) against
// brute force on the CPU, on random triangle soups and a room of boxes, validation layers on.
#include <random>

#include <gtest/gtest.h>

#include "host/bvh_trace.h"

namespace vkskel {
namespace {

std::vector<glm::vec3> random_soup(std::mt19937& rng, int triangles) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), small(-0.2f, 0.2f);
    std::vector<glm::vec3> positions;
    for (int t = 0; t < triangles; ++t) {
        glm::vec3 c(unit(rng), unit(rng), unit(rng));
        for (int v = 0; v < 3; ++v)
            positions.push_back(c + glm::vec3(small(rng), small(rng), small(rng)));
    }
    return positions;
}

// Axis-aligned boxes on a floor inside a closed room: many rays graze shared edges.
std::vector<glm::vec3> box_room() {
    std::vector<glm::vec3> p;
    auto box = [&](glm::vec3 lo, glm::vec3 hi) {
        glm::vec3 c[8];
        for (int i = 0; i < 8; ++i)
            c[i] = {i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z};
        int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
        for (auto& f : faces)
            p.insert(p.end(), {c[f[0]], c[f[1]], c[f[2]], c[f[0]], c[f[2]], c[f[3]]});
    };
    box({-1, -1, -1}, {1, 1, 1});
    box({-0.6f, -1, -0.6f}, {-0.1f, 0.2f, -0.1f});
    box({0.1f, -1, 0.1f}, {0.6f, -0.4f, 0.6f});
    return p;
}

std::vector<shared::BvhRay> random_rays(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::vector<shared::BvhRay> rays;
    for (int i = 0; i < count; ++i) {
        shared::BvhRay r;
        r.origin = 0.9f * glm::vec3(unit(rng), unit(rng), unit(rng));
        r.direction = glm::vec3(unit(rng), unit(rng), unit(rng));
        if (i % 7 == 0) r.direction = glm::vec3(0.0f, i % 2 ? 1.0f : -1.0f, 0.0f);  // axis-parallel
        r.tmin = 0.0f;
        r.tmax = i % 5 == 0 ? 0.5f : 1e30f;
        rays.push_back(r);
    }
    return rays;
}

// The closest hit by testing every triangle, in BVH order.
shared::BvhHit brute_force(const Bvh& bvh, const shared::BvhRay& ray) {
    shared::BvhRayState state = shared::bvh_ray_state(ray);
    shared::BvhHit hit{ray.tmax, shared::INVALID_INDEX, glm::vec2(0.0f)};
    for (uint32_t i = 0; i < bvh.triangles.size(); ++i) {
        float t;
        glm::vec2 b;
        if (shared::bvh_triangle_hit(bvh.triangles[i], state, hit.t, t, b)) hit = {t, i, b};
    }
    return hit;
}

void expect_gpu_matches_brute_force(const std::vector<glm::vec3>& positions, std::mt19937& rng,
                                    BvhBinding binding = BvhBinding::texel) {
    DeviceOptions options;
    options.validate = true;
    Device device(options);
    Bvh bvh = build_bvh(positions);
    BvhTracer tracer(device, bvh, binding);
    auto rays = random_rays(rng, 20000);
    auto hits = tracer.trace(rays);
    int mismatches = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        shared::BvhHit expected = brute_force(bvh, rays[i]);
        bool same = hits[i].triangle == expected.triangle ||
                    (expected.triangle != shared::INVALID_INDEX &&
                     std::abs(hits[i].t - expected.t) <= 1e-5f * expected.t);
        if (!same && ++mismatches < 5)
            ADD_FAILURE() << "ray " << i << ": gpu triangle " << hits[i].triangle << " t "
                          << hits[i].t << ", brute force " << expected.triangle << " t "
                          << expected.t;
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(device.validation_messages(), 0u);
}

TEST(BvhGpu, RandomSoupMatchesBruteForce) {
    std::mt19937 rng(1);
    expect_gpu_matches_brute_force(random_soup(rng, 3000), rng);
}

TEST(BvhGpu, RandomSoupThroughStorageBuffersMatchesBruteForce) {
    std::mt19937 rng(3);
    expect_gpu_matches_brute_force(random_soup(rng, 3000), rng, BvhBinding::storage);
}

TEST(BvhGpu, BoxRoomMatchesBruteForce) {
    std::mt19937 rng(2);
    expect_gpu_matches_brute_force(box_room(), rng);
}

// Three small triangles whose boxes miss the corner of their union's minimum, where the root's
// unused slot sits (the first one is the target).
std::vector<glm::vec3> corner_triangles() {
    return {{1.0f, 2.0f, 2.0f}, {1.5f, 2.0f, 2.5f}, {1.0f, 2.5f, 2.0f},  // target
            {2.0f, 1.0f, 2.0f}, {2.5f, 1.5f, 2.0f}, {2.0f, 1.0f, 2.5f},  //
            {2.0f, 2.0f, 1.0f}, {2.5f, 2.0f, 1.5f}, {2.0f, 2.5f, 1.0f}};
}

// A ray through that corner (so the unused slot sorts nearest) onto the target's centroid,
// through both bindings: the traversal goes on past the unused slot.
TEST(BvhGpu, UnusedSlotEnteredFirstLeavesTheTraversalGoingOn) {
    std::vector<glm::vec3> positions = corner_triangles();
    Bvh bvh = build_bvh(positions);
    ASSERT_EQ(shared::bvh_child_refs(bvh.nodes.at(0)).w, shared::BVH_LEAF_BIT);
    glm::vec3 corner = bvh.nodes[0].origin;
    glm::vec3 direction = (positions[0] + positions[1] + positions[2]) / 3.0f - corner;
    shared::BvhRay ray{corner - direction, 0.0f, direction, 1e30f};
    DeviceOptions options;
    options.validate = true;
    Device device(options);
    for (BvhBinding binding : {BvhBinding::texel, BvhBinding::storage}) {
        BvhTracer tracer(device, bvh, binding);
        std::vector<shared::BvhHit> hits = tracer.trace({ray});
        ASSERT_NE(hits[0].triangle, shared::INVALID_INDEX);
        EXPECT_EQ(bvh.triangle_order.at(hits[0].triangle), 0u);
        EXPECT_NEAR(hits[0].t, 2.0f, 1e-5f);
    }
    EXPECT_EQ(device.validation_messages(), 0u);
}

}  // namespace
}  // namespace vkskel
