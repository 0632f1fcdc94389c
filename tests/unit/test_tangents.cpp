// MikkTSpace tangents (host/scene_tangents.h), worked by hand: a flat quad, a mirror line, a uv
// seam on a cylinder and on a strip, two indexings of one mesh, degenerate triangles and triangle
// order; and the loader splitting a vertex whose corners get different tangents.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/scene_gltf.h"
#include "host/scene_tangents.h"
#include "support/gltf_builder.h"
#include "support/image_files.h"

namespace vkskel {
namespace {

using nlohmann::json;
using namespace gltf_test;

// An indexed triangle list as generate_tangents takes it.
struct Mesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> corners;
};

std::vector<glm::vec4> tangents(const Mesh& m) {
    return generate_tangents(m.positions, m.normals, m.uvs, m.corners);
}

void expect_tangent(glm::vec4 got, glm::vec3 xyz, float w, float tolerance = 1e-5f) {
    expect_near(glm::vec3(got), xyz, tolerance);
    EXPECT_EQ(got.w, w);
}

// The same mesh with every corner its own vertex (a triangle soup).
Mesh unshared(const Mesh& m) {
    Mesh out;
    for (uint32_t v : m.corners) {
        out.corners.push_back(uint32_t(out.positions.size()));
        out.positions.push_back(m.positions[v]);
        out.normals.push_back(m.normals[v]);
        out.uvs.push_back(m.uvs[v]);
    }
    return out;
}

// Two unit quads side by side in z = 0 facing +Z (x in [0, 2], y in [0, 1]), u(x) given at
// x = 0, 1, 2 and v = 1 - y. Triangles 0, 1 are the left quad, 2, 3 the right one.
Mesh strip(float u0, float u1, float u2) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    m.normals.assign(6, glm::vec3(0, 0, 1));
    m.uvs = {{u0, 1}, {u1, 1}, {u2, 1}, {u0, 0}, {u1, 0}, {u2, 0}};
    m.corners = {0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4};
    return m;
}

// ---- Flat quad ----------------------------------------------------------------------------------

TEST(MikkTSpace, FlatQuadTangentAlongU) {
    // u along +X, v falling along +Y: the bitangent cross(+Z, +X) = +Y is up the image, w = +1.
    for (const glm::vec4& t : tangents(strip(0, 0.5f, 1))) expect_tangent(t, {1, 0, 0}, 1);
    // u running the other way mirrors the map: t = -X, w = -1 (w * cross(n, t) still +Y).
    for (const glm::vec4& t : tangents(strip(1, 0.5f, 0))) expect_tangent(t, {-1, 0, 0}, -1);
}

// ---- Mirror line --------------------------------------------------------------------------------

TEST(MikkTSpace, MirroredHalfSplitsTheSeamVertex) {
    // u = x on the left, 2 - x on the right: the middle column (u = 1 on both sides) is one
    // vertex, but the two halves differ in orientation and keep their own tangents there.
    const std::vector<glm::vec4> t = tangents(strip(0, 1, 0));
    ASSERT_EQ(t.size(), 12u);
    for (size_t c = 0; c < 6; ++c) expect_tangent(t[c], {1, 0, 0}, 1);
    for (size_t c = 6; c < 12; ++c) expect_tangent(t[c], {-1, 0, 0}, -1);
}

// ---- uv seams -----------------------------------------------------------------------------------

TEST(MikkTSpace, UvSeamOnAStripKeepsEachSidesTangent) {
    // The right quad's uv island is turned a quarter (u = y, v = x - 1, orientation kept): the
    // middle column has other uvs there, so its positions are two vertices with their own tangents.
    Mesh m = strip(0, 1, 2);
    m.positions.insert(m.positions.end(), {{1, 0, 0}, {1, 1, 0}});
    m.normals.resize(8, glm::vec3(0, 0, 1));
    m.uvs = {{0, 1}, {1, 1}, {0, 1}, {0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 0}};
    m.corners = {0, 1, 4, 0, 4, 3, 6, 2, 5, 6, 5, 7};
    const std::vector<glm::vec4> t = tangents(m);
    for (size_t c = 0; c < 6; ++c) expect_tangent(t[c], {1, 0, 0}, 1);
    for (size_t c = 6; c < 12; ++c) expect_tangent(t[c], {0, 1, 0}, 1);
}

// A cylinder of radius 1 around +Z, n = kFacets flat facets, z in [0, 1], smooth radial normals, as
// a triangle soup. Column k at angle 2 pi k / n has u_k = k (k + 1) / (n (n + 1)) (uneven, so that
// facets differ) and v = 1 - z + kShear u (so that dP/du leans out of the xy plane); column
// n is column 0 again in space, with other uvs: the seam.
constexpr int kFacets = 8;
constexpr float kShear = 0.5f;

float column_u(int k) {
    return float(k * (k + 1)) / float(kFacets * (kFacets + 1));
}

glm::vec3 column_at(int k, float z) {
    const double angle = 2.0 * std::numbers::pi * k / kFacets;
    return glm::vec3(glm::dvec3(std::cos(angle), std::sin(angle), z));
}

Mesh cylinder() {
    Mesh m;
    const auto corner = [&](int k, float z) {
        m.corners.push_back(uint32_t(m.positions.size()));
        m.positions.push_back(column_at(k % kFacets, z));
        m.normals.push_back(glm::vec3(column_at(k % kFacets, 0)));
        m.uvs.push_back({column_u(k), 1 - z + kShear * column_u(k)});
    };
    for (int k = 0; k < kFacets; ++k)
        for (auto [a, z] : {std::pair{k, 0}, {k + 1, 0}, {k + 1, 1}, {k, 0}, {k + 1, 1}, {k, 1}})
            corner(a, float(z));
    return m;
}

// Facet k's dP/du along a line of constant v: the chord per unit u, climbing with the shear,
// projected onto the plane of the normal n and normalised.
glm::dvec3 facet_tangent(int k, glm::dvec3 n) {
    const glm::dvec3 chord = glm::dvec3(column_at(k + 1, 0)) - glm::dvec3(column_at(k, 0));
    const glm::dvec3 along =
        chord / double(column_u(k + 1) - column_u(k)) + glm::dvec3(0, 0, kShear);
    return glm::normalize(along - n * glm::dot(n, along));
}

TEST(MikkTSpace, CylinderSeamIsSmoothOnEachSide) {
    const Mesh m = cylinder();
    const std::vector<glm::vec4> t = tangents(m);
    ASSERT_EQ(t.size(), m.corners.size());
    for (size_t c = 0; c < t.size(); ++c) {
        // The corner's column (0..n: the seam's two sides are 0 and n) from its u.
        int column = 0;
        while (column_u(column) != m.uvs[c].x) ++column;
        const glm::dvec3 n = m.normals[c];
        // Each facet meets the column at a right angle (in the tangent plane): equal weights.
        glm::dvec3 expected(0.0);
        if (column > 0) expected += facet_tangent(column - 1, n);
        if (column < kFacets) expected += facet_tangent(column, n);
        SCOPED_TRACE("corner " + std::to_string(c) + " column " + std::to_string(column));
        expect_tangent(t[c], glm::vec3(glm::normalize(expected)), 1);
    }
}

TEST(MikkTSpace, FlatNormalsKeepAFoldsFacesApart) {
    // The right quad folded up into the wall x = 1 (normal -X), u climbing it; no normals given:
    // the corners on the fold take their own face's normal, so they are two vertices each.
    Mesh m = strip(0, 1, 2);
    m.positions[2] = {1, 0, 1};
    m.positions[5] = {1, 1, 1};
    m.normals.clear();
    const std::vector<glm::vec4> t = tangents(m);
    for (size_t c = 0; c < 6; ++c) expect_tangent(t[c], {1, 0, 0}, 1);
    // w * cross(-X, +Z) = +Y: up the image (v falls along +Y).
    for (size_t c = 6; c < 12; ++c) expect_tangent(t[c], {0, 0, 1}, 1);
}

// ---- Indexing and order -------------------------------------------------------------------------

// A bumpy 4 x 4 grid over [0, 3]^2 with smooth normals and a wavy uv map, vertices shared.
Mesh bumpy_grid() {
    Mesh m;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            const float h = 0.3f * std::sin(1.3f * x) * std::cos(0.9f * y);
            m.positions.push_back({float(x), float(y), h});
            m.normals.push_back(
                glm::normalize(glm::vec3(-0.39f * std::cos(1.3f * x) * std::cos(0.9f * y),
                                         0.27f * std::sin(1.3f * x) * std::sin(0.9f * y), 1)));
            m.uvs.push_back({0.3f * x + 0.05f * y * y, 1 - 0.25f * y + 0.04f * x});
        }
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x < 3; ++x) {
            const uint32_t a = 4 * y + x, b = a + 1, c = a + 5, d = a + 4;
            m.corners.insert(m.corners.end(), {a, b, c, a, c, d});
        }
    return m;
}

TEST(MikkTSpace, IndexingDoesNotMatter) {
    const Mesh shared = bumpy_grid();
    const std::vector<glm::vec4> a = tangents(shared), b = tangents(unshared(shared));
    ASSERT_EQ(a.size(), b.size());
    for (size_t c = 0; c < a.size(); ++c) {
        SCOPED_TRACE("corner " + std::to_string(c));
        expect_tangent(b[c], glm::vec3(a[c]), a[c].w, 1e-6f);
        EXPECT_EQ(a[c].w, 1.0f);
    }
    // Smooth: the corners of one shared vertex agree.
    for (size_t c = 0; c < a.size(); ++c)
        for (size_t d = 0; d < a.size(); ++d)
            if (shared.corners[c] == shared.corners[d])
                expect_tangent(a[d], glm::vec3(a[c]), a[c].w, 1e-6f);
}

TEST(MikkTSpace, TriangleAndCornerOrderDoNotMatter) {
    const Mesh m = bumpy_grid();
    const std::vector<glm::vec4> expected = tangents(m);
    // The triangles shuffled, and each one's corners turned by its index.
    std::vector<uint32_t> order(m.corners.size() / 3);
    for (uint32_t t = 0; t < order.size(); ++t) order[t] = t;
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    Mesh shuffled = m;
    std::vector<size_t> from;  // the original corner of each shuffled corner
    shuffled.corners.clear();
    for (size_t i = 0; i < order.size(); ++i)
        for (size_t k = 0; k < 3; ++k) {
            from.push_back(3 * order[i] + (k + i) % 3);
            shuffled.corners.push_back(m.corners[from.back()]);
        }
    const std::vector<glm::vec4> got = tangents(shuffled);
    for (size_t c = 0; c < got.size(); ++c) {
        SCOPED_TRACE("corner " + std::to_string(c));
        expect_tangent(got[c], glm::vec3(expected[from[c]]), expected[from[c]].w, 1e-6f);
    }
}

// ---- Degenerate triangles -----------------------------------------------------------------------

TEST(MikkTSpace, DegenerateUvTriangleTakesItsNeighboursTangent) {
    // The left quad's second triangle (0, 4, 3) has its uvs on one line: no frame of its own. It
    // joins the groups of its good neighbour at the two vertices they share; its third corner
    // (vertex 3, in no good triangle) has none.
    Mesh m = strip(0, 1, 2);
    m.uvs[3] = {0.5f, 0.5f};
    m.corners = {0, 1, 4, 0, 4, 3};
    const std::vector<glm::vec4> t = tangents(m);
    for (size_t c : {0, 1, 2, 3, 4}) expect_tangent(t[c], {1, 0, 0}, 1);
    EXPECT_EQ(t[5], glm::vec4(0.0f));
}

TEST(MikkTSpace, CollapsedTriangleCopiesTheTangentsAtItsVertices) {
    // Triangle (0, 4, 4) has two corners at one position: left out of the groups, each corner
    // copies the tangent of its vertex. The mirrored right quad makes vertex 4's corners disagree:
    // the first (in triangle order) is the one copied.
    Mesh m = strip(0, 1, 0);
    m.corners.insert(m.corners.begin(), {0, 4, 4});
    const std::vector<glm::vec4> t = tangents(m);
    ASSERT_EQ(t.size(), 15u);
    for (size_t c = 0; c < 9; ++c) expect_tangent(t[c], {1, 0, 0}, 1);
    for (size_t c = 9; c < 15; ++c) expect_tangent(t[c], {-1, 0, 0}, -1);
}

TEST(MikkTSpace, NoUsableUvsGiveNoTangent) {
    Mesh m = strip(0, 1, 2);
    m.uvs.assign(6, glm::vec2(0.5f));
    for (const glm::vec4& t : tangents(m)) EXPECT_EQ(t, glm::vec4(0.0f));
}

// ---- Loader -------------------------------------------------------------------------------------

TEST(MikkTSpace, LoaderSplitsTheMirrorLineVertices) {
    // The mirrored strip as a normal-mapped glTF mesh: the two middle vertices become two each.
    const Mesh m = strip(0, 1, 0);
    Gltf g;
    const int material =
        g.push("materials", {{"emissiveFactor", {1, 1, 1}}, {"normalTexture", {{"index", 0}}}});
    g.push("textures",
           {{"source",
             g.push("images", {{"uri", "data:image/png;base64," +
                                           base64(image_test::png(1, 1, 3, {128, 128, 255}))}})}});
    const std::vector<uint16_t> indices(m.corners.begin(), m.corners.end());
    const json attributes = {{"POSITION", g.vec3s(m.positions)},
                             {"NORMAL", g.vec3s(m.normals)},
                             {"TEXCOORD_0", g.vec2s(m.uvs)}};
    g.scene({g.node({{"mesh", g.mesh(attributes, g.indices(indices), material)}})});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.tangents.size(), 12u);
    for (size_t i = 0; i < 12; ++i) {
        SCOPED_TRACE("corner " + std::to_string(i));
        const bool left = i < 6;
        expect_tangent(s.tangents[i], {left ? 1.0f : -1.0f, 0, 0}, left ? 1.0f : -1.0f);
        // The copies keep their position and uv.
        EXPECT_EQ(s.positions[i], m.positions[m.corners[i]]);
        EXPECT_EQ(s.uvs[i], m.uvs[m.corners[i]]);
    }
}

}  // namespace
}  // namespace vkskel
