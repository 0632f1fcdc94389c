// The BVH: closest hits and occlusion equal brute force over every triangle (with the same
// shared ray-triangle test), on random soups, a Cornell-box-like scene and the awkward cases;
// the build's structural invariants; the watertightness of the triangle test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "host/bvh.h"
#include "host/bvh_sah.h"

namespace vkskel {
namespace {

using glm::vec3;
using shared::BvhNode;

using Positions = std::vector<vec3>;

// ---------------------------------------------------------------------------------------------
// Scenes

void add_triangle(Positions& p, vec3 a, vec3 b, vec3 c) {
    p.push_back(a);
    p.push_back(b);
    p.push_back(c);
}

// Two triangles a-b-c, a-c-d.
void add_quad(Positions& p, vec3 a, vec3 b, vec3 c, vec3 d) {
    add_triangle(p, a, b, c);
    add_triangle(p, a, c, d);
}

// The five visible faces of an axis-aligned box rotated by `angle` about y around its centre.
void add_block(Positions& p, vec3 lo, vec3 hi, float angle) {
    vec3 centre = 0.5f * (lo + hi);
    auto corner = [&](int i) {
        vec3 q = vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z) - centre;
        float c = std::cos(angle), s = std::sin(angle);
        return centre + vec3(c * q.x + s * q.z, q.y, -s * q.x + c * q.z);
    };
    add_quad(p, corner(2), corner(3), corner(7), corner(6));  // top
    add_quad(p, corner(0), corner(1), corner(3), corner(2));  // -z
    add_quad(p, corner(4), corner(6), corner(7), corner(5));  // +z
    add_quad(p, corner(0), corner(2), corner(6), corner(4));  // -x
    add_quad(p, corner(1), corner(5), corner(7), corner(3));  // +x
}

// A closed unit room with a light quad below the ceiling and two blocks.
Positions cornell_box() {
    Positions p;
    add_quad(p, {0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});  // floor
    add_quad(p, {0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0});  // ceiling
    add_quad(p, {0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0});  // back
    add_quad(p, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});  // front
    add_quad(p, {0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0});  // left
    add_quad(p, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});  // right
    add_quad(p, {0.4f, 0.99f, 0.4f}, {0.6f, 0.99f, 0.4f}, {0.6f, 0.99f, 0.6f},
             {0.4f, 0.99f, 0.6f});  // light
    add_block(p, {0.15f, 0.0f, 0.2f}, {0.45f, 0.6f, 0.5f}, 0.3f);
    add_block(p, {0.55f, 0.0f, 0.5f}, {0.85f, 0.3f, 0.8f}, -0.3f);
    return p;
}

Positions random_soup(int count, uint32_t seed, float max_size) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_real_distribution<float> offset(-max_size, max_size);
    Positions p;
    for (int i = 0; i < count; ++i) {
        vec3 a(unit(rng), unit(rng), unit(rng));
        add_triangle(p, a, a + vec3(offset(rng), offset(rng), offset(rng)),
                     a + vec3(offset(rng), offset(rng), offset(rng)));
    }
    return p;
}

// The cube [-1, 1]^3 tiled by n x n quads per face, pushed onto the unit sphere; vertices
// shared between faces come from the same lattice point, so the mesh is closed.
Positions closed_sphere(int n) {
    auto vertex = [n](int i, int j, int k) {
        return glm::normalize(vec3(float(2 * i - n), float(2 * j - n), float(2 * k - n)));
    };
    Positions p;
    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side <= n; side += n) {
            for (int a = 0; a < n; ++a) {
                for (int b = 0; b < n; ++b) {
                    auto at = [&](int u, int v) {
                        int c[3];
                        c[axis] = side, c[(axis + 1) % 3] = u, c[(axis + 2) % 3] = v;
                        return vertex(c[0], c[1], c[2]);
                    };
                    add_quad(p, at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1));
                }
            }
        }
    }
    return p;
}

// Unit cubes on the integer lattice, a random subset of an 5^3 grid: every face, edge and
// vertex lies on integer coordinates.
Positions lattice_cubes(uint32_t seed) {
    std::mt19937 rng(seed);
    Positions p;
    for (int x = 0; x < 5; ++x)
        for (int y = 0; y < 5; ++y)
            for (int z = 0; z < 5; ++z)
                if (rng() % 3 == 0) add_block(p, vec3(x, y, z), vec3(x + 1, y + 1, z + 1), 0.0f);
    return p;
}

// ---------------------------------------------------------------------------------------------
// Rays

vec3 random_direction(std::mt19937& rng) {
    std::normal_distribution<float> normal;
    vec3 d(normal(rng), normal(rng), normal(rng));
    return glm::length(d) > 0.0f ? glm::normalize(d) : vec3(0, 0, 1);
}

// Rays from origins in [lo, hi] in random directions; some with a finite tmax or a tmin.
std::vector<Ray> random_rays(int count, uint32_t seed, vec3 lo, vec3 hi) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Ray ray;
        ray.origin = lo + (hi - lo) * vec3(unit(rng), unit(rng), unit(rng));
        ray.direction = random_direction(rng) * (0.5f + unit(rng));
        if (i % 4 == 1) ray.tmax = unit(rng);
        if (i % 4 == 2) ray.tmin = 0.2f * unit(rng);
        rays.push_back(ray);
    }
    return rays;
}

// Rays along the coordinate axes from lattice and half-lattice points in [-1, 6]^3.
std::vector<Ray> axis_rays(int count, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Ray ray;
        for (int axis = 0; axis < 3; ++axis) ray.origin[axis] = float(rng() % 15) * 0.5f - 1.0f;
        ray.direction = vec3(0.0f);
        ray.direction[rng() % 3] = rng() % 2 ? 1.0f : -1.0f;
        // Zero components of either sign.
        for (int axis = 0; axis < 3; ++axis)
            if (ray.direction[axis] == 0.0f && rng() % 2) ray.direction[axis] = -0.0f;
        rays.push_back(ray);
    }
    return rays;
}

// ---------------------------------------------------------------------------------------------
// Brute force: the shared triangle test over every input triangle.

shared::BvhTriangle triangle_of(const Positions& p, size_t t) {
    shared::BvhTriangle tri;
    tri.v0 = glm::vec4(p[3 * t], 0.0f);
    tri.v1 = glm::vec4(p[3 * t + 1], 0.0f);
    tri.v2 = glm::vec4(p[3 * t + 2], 0.0f);
    return tri;
}

// The closest hit; triangle is the input index.
bool brute_closest(const Positions& p, const Ray& ray, Hit& hit) {
    shared::BvhRayState state = shared::bvh_ray_state(to_shared(ray));
    hit = Hit{ray.tmax, shared::INVALID_INDEX, {}};
    for (size_t t = 0; t < p.size() / 3; ++t) {
        float th;
        glm::vec2 b;
        if (shared::bvh_triangle_hit(triangle_of(p, t), state, hit.t, th, b))
            hit = Hit{th, uint32_t(t), b};
    }
    return hit.triangle != shared::INVALID_INDEX;
}

bool brute_occluded(const Positions& p, const Ray& ray) {
    Hit hit;
    return brute_closest(p, ray, hit);
}

// The hit t of one input triangle, or -1.
float triangle_t(const Positions& p, size_t t, const Ray& ray) {
    shared::BvhRayState state = shared::bvh_ray_state(to_shared(ray));
    float th;
    glm::vec2 b;
    return shared::bvh_triangle_hit(triangle_of(p, t), state, ray.tmax, th, b) ? th : -1.0f;
}

bool close_t(float a, float b) {
    return std::abs(a - b) <= 1e-5f * std::max(1.0f, std::abs(b));
}

// Closest hits and occlusion of every ray agree with brute force; returns the number of hits.
int expect_brute_force(const Positions& p, const Bvh& bvh, const std::vector<Ray>& rays) {
    int hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const Ray& ray = rays[i];
        Hit expected;
        Hit got;
        bool want = brute_closest(p, ray, expected);
        bool have = intersect_closest(bvh, ray, got);
        EXPECT_EQ(have, want) << "ray " << i;
        EXPECT_EQ(occluded(bvh, ray), brute_occluded(p, ray)) << "ray " << i;
        if (!want || !have) continue;
        ++hits;
        uint32_t input = bvh.triangle_order.at(got.triangle);
        EXPECT_TRUE(close_t(got.t, expected.t))
            << "ray " << i << ": " << got.t << " vs " << expected.t;
        // A different triangle is only right when it is hit as close (a tie).
        if (input != expected.triangle)
            EXPECT_TRUE(close_t(triangle_t(p, input, ray), expected.t)) << "ray " << i;
        else
            EXPECT_EQ(got.barycentrics, expected.barycentrics) << "ray " << i;
    }
    return hits;
}

// ---------------------------------------------------------------------------------------------
// Structure

struct Bounds3 {
    vec3 lo{FLT_MAX};
    vec3 hi{-FLT_MAX};
    void grow(vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void grow(const Bounds3& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
};

bool inside(const Bounds3& inner, vec3 lo, vec3 hi) {
    return inner.lo.x > inner.hi.x || (glm::all(glm::greaterThanEqual(inner.lo, lo)) &&
                                       glm::all(glm::lessThanEqual(inner.hi, hi)));
}

struct TreeStats {
    uint32_t max_depth = 0;
    uint32_t leaves = 0;
};

// Walks the 4-wide tree and checks every invariant of the layout.
class StructureCheck {
public:
    StructureCheck(const Bvh& bvh, size_t triangles)
        : m_bvh(bvh), m_node_seen(bvh.nodes.size(), 0), m_triangle_seen(triangles, 0) {}

    // Checks node `index` at `depth`; returns the bounds of the geometry below it.
    Bounds3 node(uint32_t index, uint32_t depth) {
        stats.max_depth = std::max(stats.max_depth, depth);
        EXPECT_EQ(m_node_seen[index]++, 0) << "node " << index << " reached twice";
        const BvhNode& node = m_bvh.nodes[index];
        vec3 scale = shared::bvh_node_scale(node.exponents);
        expect_full(node, index);
        Bounds3 all;
        for (uint32_t c = 0; c < shared::BVH_WIDTH; ++c) {
            // Every child's decoded box holds all the geometry below it.
            vec3 lo, hi;
            shared::bvh_child_bounds(node, scale, c, lo, hi);
            Bounds3 below = child(shared::bvh_child_refs(node)[c], depth);
            EXPECT_TRUE(inside(below, lo, hi)) << "node " << index << " child " << c;
            // ... and is tight: at most one grid step and the padding larger on each side.
            for (int axis = 0; axis < 3 && below.lo.x <= below.hi.x; ++axis) {
                float pad_lo = 1e-5f * std::abs(below.lo[axis]) + 1e-20f;
                float pad_hi = 1e-5f * std::abs(below.hi[axis]) + 1e-20f;
                EXPECT_GE(lo[axis], below.lo[axis] - scale[axis] - pad_lo) << "node " << index;
                EXPECT_LE(hi[axis], below.hi[axis] + scale[axis] + pad_hi) << "node " << index;
            }
            all.grow(below);
        }
        return all;
    }

    // The collapse opens interior children while there is room: a node with an unused slot
    // has only leaves below it.
    void expect_full(const BvhNode& node, uint32_t index) {
        bool unused = false, interior = false;
        for (uint32_t c = 0; c < shared::BVH_WIDTH; ++c) {
            unused = unused || shared::bvh_child_refs(node)[c] == shared::BVH_LEAF_BIT;
            interior = interior || !shared::bvh_is_leaf(shared::bvh_child_refs(node)[c]);
        }
        EXPECT_FALSE(unused && interior) << "node " << index << " has room left";
    }

    // Checks a child reference; returns the bounds of the geometry below it.
    Bounds3 child(uint32_t ref, uint32_t depth) {
        Bounds3 box;
        if (!shared::bvh_is_leaf(ref)) {
            EXPECT_GT(ref, 0u);
            EXPECT_LT(ref, m_bvh.nodes.size());
            if (ref == 0 || ref >= m_bvh.nodes.size() || m_node_seen[ref]) return box;
            return node(ref, depth + 1);
        }
        uint32_t first = ref & shared::BVH_LEAF_FIRST_MASK;
        uint32_t count = (ref >> shared::BVH_LEAF_COUNT_SHIFT) & 0xfu;
        if (count == 0) return box;
        ++stats.leaves;
        EXPECT_LE(count, kBvhMaxLeafSize);
        EXPECT_LE(size_t(first) + count, m_triangle_seen.size());
        for (uint32_t t = first; t < first + count && t < m_triangle_seen.size(); ++t) {
            ++m_triangle_seen[t];
            const shared::BvhTriangle& tri = m_bvh.triangles[t];
            for (glm::vec4 v : {tri.v0, tri.v1, tri.v2}) box.grow(vec3(v));
        }
        return box;
    }

    // Every node reached once, every triangle in exactly one leaf.
    void expect_complete() {
        for (size_t i = 0; i < m_node_seen.size(); ++i)
            EXPECT_EQ(m_node_seen[i], 1) << "node " << i;
        for (size_t t = 0; t < m_triangle_seen.size(); ++t)
            EXPECT_EQ(m_triangle_seen[t], 1) << "triangle " << t;
    }

    TreeStats stats;

private:
    const Bvh& m_bvh;
    std::vector<int> m_node_seen;
    std::vector<int> m_triangle_seen;
};

// Walks the tree from node 0 and checks every invariant of the layout; returns its stats.
TreeStats expect_valid_structure(const Positions& p, const Bvh& bvh) {
    size_t count = p.size() / 3;
    EXPECT_FALSE(bvh.nodes.empty());
    EXPECT_EQ(bvh.triangles.size(), count);
    EXPECT_EQ(bvh.triangle_order.size(), count);
    if (bvh.nodes.empty() || bvh.triangles.size() != count) return {};
    StructureCheck check(bvh, count);
    check.node(0, 0);
    check.expect_complete();
    // The order is a permutation; the stack holds three entries per level, and three more.
    std::vector<int> order_seen(count, 0);
    for (uint32_t input : bvh.triangle_order) {
        EXPECT_LT(input, count);
        if (input < count) ++order_seen[input];
    }
    for (size_t t = 0; t < count; ++t) EXPECT_EQ(order_seen[t], 1) << "input triangle " << t;
    EXPECT_LE(3 * check.stats.max_depth + 3, shared::BVH_STACK_SIZE);
    return check.stats;
}

// The triangles in BVH order are the input triangles that triangle_order names.
void expect_same_geometry(const Positions& p, const Bvh& bvh) {
    for (size_t i = 0; i < bvh.triangles.size(); ++i) {
        shared::BvhTriangle want = triangle_of(p, bvh.triangle_order[i]);
        EXPECT_EQ(bvh.triangles[i].v0, want.v0) << i;
        EXPECT_EQ(bvh.triangles[i].v1, want.v1) << i;
        EXPECT_EQ(bvh.triangles[i].v2, want.v2) << i;
    }
}

// ---------------------------------------------------------------------------------------------
// Tests

TEST(Bvh, EmptySceneHasOneNodeAndNoHits) {
    Bvh bvh = build_bvh({});
    EXPECT_EQ(bvh.nodes.size(), 1u);
    expect_valid_structure({}, bvh);
    Hit hit;
    EXPECT_FALSE(intersect_closest(bvh, Ray{vec3(0), vec3(0, 0, 1)}, hit));
    EXPECT_EQ(hit.triangle, shared::INVALID_INDEX);
    EXPECT_FALSE(occluded(bvh, Ray{vec3(0), vec3(0, 0, 1)}));
}

TEST(Bvh, RejectsPositionsNotInTriples) {
    Positions p = {vec3(0), vec3(1), vec3(2), vec3(3)};
    EXPECT_THROW(build_bvh(p), std::invalid_argument);
}

TEST(Bvh, OneTriangleHitDistanceBarycentricsAndInterval) {
    Positions p;
    add_triangle(p, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    // Straight down onto the point 0.5 v0 + 0.25 v1 + 0.25 v2, with a direction of length 2.
    Ray ray{vec3(0.25f, 0.25f, 3.0f), vec3(0, 0, -2)};
    Hit hit;
    ASSERT_TRUE(intersect_closest(bvh, ray, hit));
    EXPECT_EQ(hit.triangle, 0u);
    EXPECT_FLOAT_EQ(hit.t, 1.5f);
    EXPECT_FLOAT_EQ(hit.barycentrics.x, 0.25f);
    EXPECT_FLOAT_EQ(hit.barycentrics.y, 0.25f);
    // Open interval: the hit at t = 1.5 is outside (tmin, 1.5) and (1.5, inf).
    EXPECT_FALSE(occluded(bvh, Ray{ray.origin, ray.direction, 0.0f, 1.5f}));
    EXPECT_FALSE(occluded(bvh, Ray{ray.origin, ray.direction, 1.5f, FLT_MAX}));
    EXPECT_TRUE(occluded(bvh, Ray{ray.origin, ray.direction, 1.4f, 1.6f}));
    // Both sides are hit; a ray beside it or away from it misses.
    EXPECT_TRUE(occluded(bvh, Ray{vec3(0.25f, 0.25f, -3.0f), vec3(0, 0, 1)}));
    EXPECT_FALSE(occluded(bvh, Ray{vec3(0.75f, 0.75f, 3.0f), vec3(0, 0, -1)}));
    EXPECT_FALSE(occluded(bvh, Ray{ray.origin, -ray.direction}));
}

TEST(Bvh, HitPointIsTheBarycentricInterpolation) {
    Positions p = random_soup(300, 7, 0.2f);
    Bvh bvh = build_bvh(p);
    int hits = 0;
    for (const Ray& ray : random_rays(2000, 8, vec3(-0.5f), vec3(1.5f))) {
        Hit hit;
        if (!intersect_closest(bvh, ray, hit)) continue;
        ++hits;
        const shared::BvhTriangle& tri = bvh.triangles[hit.triangle];
        float u = hit.barycentrics.x, v = hit.barycentrics.y;
        vec3 on_triangle = (1 - u - v) * vec3(tri.v0) + u * vec3(tri.v1) + v * vec3(tri.v2);
        EXPECT_LT(glm::length(on_triangle - (ray.origin + hit.t * ray.direction)), 1e-4f);
        EXPECT_GE(u, 0.0f);
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(u + v, 1.0f + 1e-6f);
    }
    EXPECT_GT(hits, 200);
}

TEST(Bvh, RandomSoupMatchesBruteForce) {
    Positions p = random_soup(3000, 1, 0.1f);
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    expect_same_geometry(p, bvh);
    // Rays from outside and from inside the soup's bounds.
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(3000, 2, vec3(-1.0f), vec3(2.0f))), 100);
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(3000, 3, vec3(0.2f), vec3(0.8f))), 1000);
}

TEST(Bvh, LargeTrianglesOverlapping) {
    Positions p = random_soup(500, 11, 1.0f);
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(2000, 12, vec3(-1.0f), vec3(2.0f))), 400);
}

TEST(Bvh, CornellBoxMatchesBruteForce) {
    Positions p = cornell_box();
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    // Inside the closed room every ray hits something.
    std::vector<Ray> inside = random_rays(4000, 4, vec3(0.01f), vec3(0.99f));
    for (Ray& ray : inside) ray.tmin = 0.0f, ray.tmax = FLT_MAX;
    EXPECT_EQ(expect_brute_force(p, bvh, inside), 4000);
    // Shadow-ray-like segments between points in the room, and rays from outside.
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(4000, 5, vec3(0.01f), vec3(0.99f))), 1000);
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(2000, 6, vec3(-2.0f), vec3(3.0f))), 30);
}

TEST(Bvh, AxisParallelRaysAlongFacesAndEdges) {
    Positions p = lattice_cubes(9);
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    EXPECT_GT(expect_brute_force(p, bvh, axis_rays(6000, 10)), 1000);
}

TEST(Bvh, AxisParallelRaysThroughCornellBox) {
    Positions p = cornell_box();
    Bvh bvh = build_bvh(p);
    std::vector<Ray> rays = axis_rays(3000, 13);
    for (Ray& ray : rays) ray.origin = ray.origin * 0.125f + 0.0625f;
    EXPECT_GT(expect_brute_force(p, bvh, rays), 1000);
}

TEST(Bvh, ClosedMeshNeverLeaksThroughEdgesOrVertices) {
    Positions p = closed_sphere(6);
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    std::mt19937 rng(14);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (int i = 0; i < 6000; ++i) {
        // Aim from near the centre at a vertex, a point on an edge, or anywhere on a triangle.
        size_t t = rng() % (p.size() / 3);
        vec3 a = p[3 * t], b = p[3 * t + 1 + rng() % 2];
        vec3 target = i % 3 == 0 ? a : i % 3 == 1 ? glm::mix(a, b, unit(rng)) : p[3 * t + 2];
        vec3 origin = vec3(unit(rng), unit(rng), unit(rng)) * 0.2f - 0.1f;
        rays.push_back(Ray{origin, target - origin});
    }
    EXPECT_EQ(expect_brute_force(p, bvh, rays), 6000);
}

TEST(Bvh, DegenerateTrianglesAreKeptAndHarmless) {
    Positions p = random_soup(400, 15, 0.1f);
    vec3 q(0.5f, 0.5f, 0.5f);
    for (int i = 0; i < 50; ++i) {
        float s = 0.01f * float(i);
        add_triangle(p, q, q, q);                                      // a point
        add_triangle(p, q, q + vec3(s, 0, 0), q + vec3(2 * s, 0, 0));  // collinear
        add_triangle(p, q, q + vec3(0, s, 0), q);                      // repeated vertex
        add_triangle(p, p[3 * i], p[3 * i + 1], p[3 * i + 2]);         // a duplicate
    }
    add_triangle(p, vec3(NAN), q, q + vec3(0.1f));
    add_triangle(p, q, vec3(INFINITY, 0, 0), q + vec3(0, 0.1f, 0));
    Bvh bvh = build_bvh(p);
    TreeStats stats = expect_valid_structure(p, bvh);
    EXPECT_GT(stats.leaves, 10u);
    // Non-finite triangles are stored collapsed to the origin; every node stays finite.
    auto finite = [](vec3 v) { return std::isfinite(v.x + v.y + v.z); };
    for (const shared::BvhTriangle& tri : bvh.triangles)
        for (glm::vec4 v : {tri.v0, tri.v1, tri.v2}) EXPECT_TRUE(finite(vec3(v)));
    for (const BvhNode& node : bvh.nodes) EXPECT_TRUE(finite(node.origin));
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(3000, 16, vec3(-0.5f), vec3(1.5f))), 100);
}

TEST(Bvh, IdenticalTrianglesSplitToShallowLeaves) {
    Positions p;
    for (int i = 0; i < 2000; ++i) add_triangle(p, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    Bvh bvh = build_bvh(p);
    TreeStats stats = expect_valid_structure(p, bvh);
    EXPECT_LE(stats.max_depth, 10u);
    Hit hit;
    ASSERT_TRUE(intersect_closest(bvh, Ray{vec3(0.2f, 0.2f, 1.0f), vec3(0, 0, -1)}, hit));
    EXPECT_FLOAT_EQ(hit.t, 1.0f);
}

TEST(Bvh, FlatSceneInOnePlane) {
    Positions p = random_soup(1000, 17, 0.05f);
    for (vec3& v : p) v.z = 0.0f;
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    std::vector<Ray> rays =
        random_rays(3000, 18, vec3(-0.5f, -0.5f, -1.0f), vec3(1.5f, 1.5f, 1.0f));
    // Some rays lie in the plane itself, where nothing may be hit.
    for (size_t i = 0; i < rays.size(); i += 5) rays[i].origin.z = rays[i].direction.z = 0.0f;
    EXPECT_GT(expect_brute_force(p, bvh, rays), 25);
}

TEST(Bvh, ZeroDirectionHitsNothing) {
    Positions p = cornell_box();
    Bvh bvh = build_bvh(p);
    Hit hit;
    EXPECT_FALSE(intersect_closest(bvh, Ray{vec3(0.5f), vec3(0.0f)}, hit));
    EXPECT_FALSE(occluded(bvh, Ray{vec3(0.5f), vec3(0.0f)}));
}

TEST(Bvh, FarAwayTrianglesAtExponentialDistances) {
    // Up to 2^59, where the edge functions still fit a float.
    Positions p;
    for (int i = 0; i < 60; ++i) {
        float x = std::ldexp(1.0f, i), s = 0.25f * x;
        add_triangle(p, {x, 0, 0}, {x + s, 0, 0}, {x, s, 0});
    }
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    // Straight down onto each triangle.
    std::vector<Ray> rays;
    for (int i = 0; i < 60; ++i) {
        float x = std::ldexp(1.0f, i);
        rays.push_back(Ray{vec3(x * 1.05f, x * 0.05f, x), vec3(0, 0, -1)});
    }
    EXPECT_EQ(expect_brute_force(p, bvh, rays), 60);
}

TEST(Bvh, UnusedSlotEnteredFirstLeavesTheTraversalGoingOn) {
    // Three small triangles whose boxes each miss the corner of their union's minimum: the
    // root holds them and one unused slot, a point box at that corner.
    Positions p;
    vec3 a(1.0f, 2.0f, 2.0f), b(1.5f, 2.0f, 2.5f), c(1.0f, 2.5f, 2.0f);
    add_triangle(p, a, b, c);
    add_triangle(p, {2.0f, 1.0f, 2.0f}, {2.5f, 1.5f, 2.0f}, {2.0f, 1.0f, 2.5f});
    add_triangle(p, {2.0f, 2.0f, 1.0f}, {2.5f, 2.0f, 1.5f}, {2.0f, 2.5f, 1.0f});
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    const BvhNode& root = bvh.nodes.at(0);
    ASSERT_EQ(shared::bvh_child_refs(root).w, shared::BVH_LEAF_BIT);
    // A ray through that corner first, then onto the first triangle's centroid: the unused
    // slot sorts nearest, and the traversal must go on to the triangle.
    vec3 corner = root.origin;
    vec3 direction = (a + b + c) / 3.0f - corner;
    Ray ray{corner - direction, direction};
    shared::BvhRayState state = shared::bvh_ray_state(to_shared(ray));
    shared::BvhNodePlanes planes = shared::bvh_node_planes(root, state);
    float unused_entry = shared::bvh_child_entry(planes, 3, state, FLT_MAX);
    ASSERT_NEAR(unused_entry, 1.0f, 1e-5f);
    for (uint32_t slot = 0; slot < 3; ++slot)
        EXPECT_GT(shared::bvh_child_entry(planes, slot, state, FLT_MAX), unused_entry) << slot;
    Hit hit;
    ASSERT_TRUE(intersect_closest(bvh, ray, hit));
    EXPECT_EQ(bvh.triangle_order.at(hit.triangle), 0u);
    EXPECT_NEAR(hit.t, 2.0f, 1e-5f);
    EXPECT_TRUE(occluded(bvh, ray));
    EXPECT_EQ(expect_brute_force(p, bvh, {ray}), 1);
}

// The depth of the deepest interior node below `node`, which is at `depth` (the root at 0);
// counts the leaves holding each triangle in `seen`.
uint32_t deepest_interior(const sah::Tree& tree, uint32_t node, uint32_t depth,
                          std::vector<int>& seen) {
    const sah::Node& n = tree.nodes[node];
    if (n.leaf()) {
        for (uint32_t t = n.first_or_left; t < n.first_or_left + n.count; ++t) ++seen.at(t);
        return 0;
    }
    return std::max({depth, deepest_interior(tree, n.first_or_left, depth + 1, seen),
                     deepest_interior(tree, n.right, depth + 1, seen)});
}

TEST(Bvh, DepthLimitHoldsWhereTheSahWouldGoDeeper) {
    // Triangles along x whose sizes double every ten: the SAH peels off the big ones first.
    Positions p;
    for (int i = 0; i < 500; ++i) {
        float x = float(i), s = std::exp2(float(i) / 10.0f);
        add_triangle(p, {x - s, -s, -s}, {x + s, -s, s}, {x, 2 * s, 0});
    }
    std::vector<int> seen(500, 0);
    sah::Tree free_tree = sah::build_tree(p, kBvhMaxLeafSize, 1000);
    EXPECT_GT(deepest_interior(free_tree, free_tree.root, 0, seen), 12u);
    // With a limit of 12 (enough for 500 triangles), every triangle still in exactly one leaf.
    seen.assign(500, 0);
    sah::Tree tree = sah::build_tree(p, kBvhMaxLeafSize, 12);
    EXPECT_LE(deepest_interior(tree, tree.root, 0, seen), 12u);
    for (int t = 0; t < 500; ++t) EXPECT_EQ(seen[t], 1) << t;
    // The BVH proper keeps within its stack and finds what brute force finds.
    Bvh bvh = build_bvh(p);
    expect_valid_structure(p, bvh);
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(500, 21, vec3(0, -5, -5), vec3(500, 5, 5))),
              250);
}

TEST(Bvh, ParallelBuildOfALargeSoup) {
    Positions p = random_soup(200000, 19, 0.01f);
    Bvh bvh = build_bvh(p);
    TreeStats stats = expect_valid_structure(p, bvh);
    expect_same_geometry(p, bvh);
    EXPECT_GT(stats.leaves, 200000u / kBvhMaxLeafSize);
    EXPECT_GT(expect_brute_force(p, bvh, random_rays(150, 20, vec3(0.0f), vec3(1.0f))), 50);
}

}  // namespace
}  // namespace vkskel
