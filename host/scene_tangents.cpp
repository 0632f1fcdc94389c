#include "host/scene_tangents.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "host/error.h"

namespace vkskel {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// MikkTSpace's test for a usable quantity: larger in magnitude than the smallest normal float.
bool not_zero(double x) {
    return std::abs(x) > double(std::numeric_limits<float>::min());
}

// The unit vector along v, or zero when v is zero or not finite.
glm::dvec3 unit_or_zero(glm::dvec3 v) {
    const double length = glm::length(v);
    return length > 0.0 && std::isfinite(length) ? v / length : glm::dvec3(0.0);
}

// v projected onto the plane of the unit normal n.
glm::dvec3 on_plane(glm::dvec3 v, glm::dvec3 n) {
    return v - n * glm::dot(n, v);
}

// The next and the previous corner of corner c in its triangle.
uint32_t next(uint32_t c) {
    return c - c % 3 + (c % 3 + 1) % 3;
}
uint32_t prev(uint32_t c) {
    return c - c % 3 + (c % 3 + 2) % 3;
}

// What the algorithm welds a corner by: position, normal and (s, t) = (u, -v).
struct Corner {
    glm::vec3 position, normal;
    glm::vec2 st;
};

// Lexicographic order of the corners' values (all finite), for welding.
bool less(const Corner& a, const Corner& b) {
    const auto values = [](const Corner& c) {
        return std::array<float, 8>{c.position.x, c.position.y, c.position.z, c.normal.x,
                                    c.normal.y,   c.normal.z,   c.st.x,       c.st.y};
    };
    return values(a) < values(b);
}

bool same(const Corner& a, const Corner& b) {
    return a.position == b.position && a.normal == b.normal && a.st == b.st;
}

// Whether vertex v has a normal of its own to use (else its corners take their face normals).
bool has_normal(const std::vector<glm::vec3>& normals, uint32_t v) {
    if (normals.empty()) return false;
    const double length = glm::length(glm::dvec3(normals[v]));
    return length > 1e-6 && std::isfinite(length);
}

// The corners of every whole triangle; glTF's v runs down the image, MikkTSpace's t up it.
std::vector<Corner> corners_of(const std::vector<glm::vec3>& positions,
                               const std::vector<glm::vec3>& normals,
                               const std::vector<glm::vec2>& uvs,
                               const std::vector<uint32_t>& corners) {
    std::vector<Corner> out(corners.size() - corners.size() % 3);
    for (size_t t = 0; t < out.size(); t += 3) {
        const glm::dvec3 p0 = positions[corners[t]];
        const glm::dvec3 e1 = glm::dvec3(positions[corners[t + 1]]) - p0;
        const glm::dvec3 e2 = glm::dvec3(positions[corners[t + 2]]) - p0;
        const glm::vec3 face(unit_or_zero(glm::cross(e1, e2)));
        for (size_t c = t; c < t + 3; ++c) {
            const uint32_t v = corners[c];
            const glm::vec3 n = has_normal(normals, v) ? glm::normalize(normals[v]) : face;
            out[c] = {positions[v], n, {uvs[v].x, -uvs[v].y}};
        }
    }
    return out;
}

// The corner that stands for each corner when welding: the first corner of its vertex where
// the vertex has a normal (all such corners are equal), else the corner itself.
std::vector<uint32_t> representatives(const std::vector<glm::vec3>& normals,
                                      const std::vector<uint32_t>& corners, size_t count,
                                      size_t vertices) {
    std::vector<uint32_t> first(normals.empty() ? 0 : vertices, kNone), out(count);
    for (uint32_t c = 0; c < count; ++c) {
        const uint32_t v = corners[c];
        if (has_normal(normals, v) && first[v] == kNone) first[v] = c;
        out[c] = has_normal(normals, v) ? first[v] : c;
    }
    return out;
}

// The welded vertex of each corner: one id per distinct (position, normal, st), whatever the
// indexing. Only the representatives are sorted.
std::vector<uint32_t> weld(const std::vector<Corner>& corners,
                           const std::vector<uint32_t>& representative) {
    std::vector<uint32_t> order;
    for (uint32_t c = 0; c < corners.size(); ++c)
        if (representative[c] == c) order.push_back(c);
    std::sort(order.begin(), order.end(),
              [&](uint32_t a, uint32_t b) { return less(corners[a], corners[b]); });
    std::vector<uint32_t> vertex(corners.size());
    uint32_t id = 0;
    for (size_t i = 0; i < order.size(); ++i) {
        if (i > 0 && !same(corners[order[i - 1]], corners[order[i]])) ++id;
        vertex[order[i]] = id;
    }
    for (uint32_t c = 0; c < corners.size(); ++c) vertex[c] = vertex[representative[c]];
    return vertex;
}

// One triangle as the algorithm sees it.
struct Triangle {
    glm::dvec3 tangent{0.0};  // unit dP/ds of a triangle with a usable frame, else zero
    bool preserving = false;  // positive (s, t) area: the uv map keeps the orientation
    bool any_group = true;    // no usable dP/ds, dP/dt: joins the first group that reaches it
    bool degenerate = false;  // two corners at one position: left out of the groups
};

// The frame of the triangle with corners c[0..2]. With e = edges in space and d = edges in
// (s, t), area * dP/ds and area * dP/dt solve [e1 e2] = [dP/ds dP/dt] [d1 d2], area = det [d1 d2].
Triangle triangle_frame(const Corner* c) {
    Triangle t;
    t.degenerate = c[0].position == c[1].position || c[0].position == c[2].position ||
                   c[1].position == c[2].position;
    const glm::dvec3 e1 = glm::dvec3(c[1].position) - glm::dvec3(c[0].position);
    const glm::dvec3 e2 = glm::dvec3(c[2].position) - glm::dvec3(c[0].position);
    const glm::dvec2 d1 = glm::dvec2(c[1].st) - glm::dvec2(c[0].st);
    const glm::dvec2 d2 = glm::dvec2(c[2].st) - glm::dvec2(c[0].st);
    const double area = d1.x * d2.y - d1.y * d2.x;
    t.preserving = area > 0.0;
    if (!not_zero(area)) return t;
    // The frame is usable where neither derivative vanishes; dP/ds = along_s / area.
    const glm::dvec3 along_s = e1 * d2.y - e2 * d1.y, along_t = e2 * d1.x - e1 * d2.x;
    const double length_s = glm::length(along_s), length_t = glm::length(along_t);
    t.any_group = !(not_zero(length_s / std::abs(area)) && not_zero(length_t / std::abs(area)));
    if (!t.any_group) t.tangent = (area > 0.0 ? 1.0 : -1.0) * along_s / length_s;
    return t;
}

// The frames of all triangles.
std::vector<Triangle> triangle_frames(const std::vector<Corner>& corners) {
    std::vector<Triangle> out(corners.size() / 3);
    for (size_t t = 0; t < out.size(); ++t) out[t] = triangle_frame(&corners[3 * t]);
    return out;
}

// An edge of a triangle between welded vertices a != b: key min << 32 | max, the corner it
// starts at, and whether it runs from min to max.
struct Edge {
    uint64_t key;
    uint32_t corner;
    bool forward;
};

Edge edge_at(uint32_t c, uint32_t a, uint32_t b) {
    return {uint64_t(std::min(a, b)) << 32 | std::max(a, b), c, a < b};
}

// Pairs, in one run of edges between the same two vertices (in corner order), the i-th edge of
// one direction with the i-th of the other: each edge with the first free opposite one.
void pair_run(const Edge* run, size_t n, std::vector<uint32_t>& across) {
    for (size_t f = 0, b = 0;; ++f, ++b) {
        while (f < n && !run[f].forward) ++f;
        while (b < n && run[b].forward) ++b;
        if (f >= n || b >= n) return;
        across[run[f].corner] = run[b].corner / 3;
        across[run[b].corner] = run[f].corner / 3;
    }
}

// The triangle across each corner's edge (to the next corner), kNone where none; degenerate
// triangles have no neighbours.
std::vector<uint32_t> neighbours(const std::vector<uint32_t>& vertex,
                                 const std::vector<Triangle>& triangles) {
    std::vector<Edge> edges;
    for (uint32_t c = 0; c < vertex.size(); ++c)
        if (!triangles[c / 3].degenerate) edges.push_back(edge_at(c, vertex[c], vertex[next(c)]));
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
        return a.key != b.key ? a.key < b.key : a.corner < b.corner;
    });
    std::vector<uint32_t> across(vertex.size(), kNone);
    for (size_t i = 0, j = 0; i < edges.size(); i = j) {
        while (j < edges.size() && edges[j].key == edges[i].key) ++j;
        pair_run(&edges[i], j - i, across);
    }
    return across;
}

// The corners around one welded vertex that share a tangent.
struct Group {
    uint32_t vertex;
    bool preserving;
};

// The mesh with its corners grouped.
struct Grouping {
    std::vector<uint32_t> vertex, across;  // per corner: welded vertex, triangle across its edge
    std::vector<Triangle> triangles;
    std::vector<Group> groups;
    std::vector<uint32_t> group;  // per corner, kNone where none
};

// The corner of triangle t at welded vertex v.
uint32_t corner_at(const Grouping& m, uint32_t t, uint32_t v) {
    return m.vertex[3 * t] == v ? 3 * t : m.vertex[3 * t + 1] == v ? 3 * t + 1 : 3 * t + 2;
}

// Whether corner c may join group g: it has none yet and its triangle has the group's orientation
// (which a triangle without a frame takes from the first group that reaches it).
bool may_join(Grouping& m, uint32_t c, uint32_t g) {
    if (m.group[c] != kNone) return false;
    Triangle& t = m.triangles[c / 3];
    const uint32_t first = c - c % 3;
    const bool untouched =
        m.group[first] == kNone && m.group[first + 1] == kNone && m.group[first + 2] == kNone;
    if (t.any_group && untouched) t.preserving = m.groups[g].preserving;
    return t.preserving == m.groups[g].preserving;
}

// Grows group g from triangle `start` across the two edges at the group's vertex, through every
// triangle that may join.
void flood(Grouping& m, uint32_t g, uint32_t start, std::vector<uint32_t>& stack) {
    stack.assign(1, start);
    while (!stack.empty()) {
        const uint32_t c = corner_at(m, stack.back(), m.groups[g].vertex);
        stack.pop_back();
        if (!may_join(m, c, g)) continue;
        m.group[c] = g;
        for (uint32_t t : {m.across[c], m.across[prev(c)]})
            if (t != kNone) stack.push_back(t);
    }
}

// Groups the corners: in order, each ungrouped corner of a triangle with a frame starts a group
// of the triangle's orientation.
void group_corners(Grouping& m) {
    m.group.assign(m.vertex.size(), kNone);
    std::vector<uint32_t> stack;
    for (uint32_t c = 0; c < m.vertex.size(); ++c) {
        const Triangle& t = m.triangles[c / 3];
        if (t.degenerate || t.any_group || m.group[c] != kNone) continue;
        m.groups.push_back({m.vertex[c], t.preserving});
        flood(m, uint32_t(m.groups.size() - 1), c / 3, stack);
    }
}

// The angle at corner c between its edges projected onto the plane of the normal n.
double corner_angle(const std::vector<Corner>& corners, uint32_t c, glm::dvec3 n) {
    const glm::dvec3 p = corners[c].position;
    const glm::dvec3 a = on_plane(glm::dvec3(corners[next(c)].position) - p, n);
    const glm::dvec3 b = on_plane(glm::dvec3(corners[prev(c)].position) - p, n);
    return std::acos(std::clamp(glm::dot(unit_or_zero(a), unit_or_zero(b)), -1.0, 1.0));
}

// Each corner's tangent: its group's angle-weighted sum of the triangles' dP/ds on the plane of
// the vertex normal, normalised; w = +1 for a group that keeps the orientation.
std::vector<glm::vec4> group_tangents(const std::vector<Corner>& corners, const Grouping& m) {
    std::vector<glm::dvec3> sum(m.groups.size(), glm::dvec3(0.0));
    for (uint32_t c = 0; c < corners.size(); ++c) {
        if (m.group[c] == kNone) continue;
        const glm::dvec3 n = corners[c].normal;
        const glm::dvec3 t = unit_or_zero(on_plane(m.triangles[c / 3].tangent, n));
        sum[m.group[c]] += corner_angle(corners, c, n) * t;
    }
    std::vector<glm::vec4> out(corners.size(), glm::vec4(0.0f));
    for (uint32_t c = 0; c < corners.size(); ++c) {
        if (m.group[c] == kNone) continue;
        const glm::dvec3 t = unit_or_zero(sum[m.group[c]]);
        const float w = m.groups[m.group[c]].preserving ? 1.0f : -1.0f;
        if (t != glm::dvec3(0.0)) out[c] = glm::vec4(glm::vec3(t), w);
    }
    return out;
}

// Corners of degenerate triangles copy the tangent of the first other corner at their vertex.
void copy_to_degenerate(const Grouping& m, std::vector<glm::vec4>& tangents) {
    std::vector<uint32_t> good(m.vertex.size(), kNone);
    for (uint32_t c = 0; c < m.vertex.size(); ++c)
        if (!m.triangles[c / 3].degenerate && good[m.vertex[c]] == kNone) good[m.vertex[c]] = c;
    for (uint32_t c = 0; c < m.vertex.size(); ++c)
        if (m.triangles[c / 3].degenerate && good[m.vertex[c]] != kNone)
            tangents[c] = tangents[good[m.vertex[c]]];
}

}  // namespace

std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& corners) {
    if (corners.size() >= kNone) throw Error("too many triangles to generate tangents for");
    const std::vector<Corner> corner = corners_of(positions, normals, uvs, corners);
    Grouping m;
    m.vertex = weld(corner, representatives(normals, corners, corner.size(), positions.size()));
    m.triangles = triangle_frames(corner);
    m.across = neighbours(m.vertex, m.triangles);
    group_corners(m);
    std::vector<glm::vec4> tangents = group_tangents(corner, m);
    copy_to_degenerate(m, tangents);
    tangents.resize(corners.size(), glm::vec4(0.0f));
    return tangents;
}

glm::vec3 any_tangent(glm::vec3 n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
}

glm::vec4 world_tangent(glm::vec4 local, const glm::dmat3& linear, bool mirrored,
                        glm::vec3 normal) {
    const glm::dvec3 n(normal);
    const glm::dvec3 t = linear * glm::dvec3(local);
    const glm::dvec3 unit = unit_or_zero(t - n * glm::dot(n, t));
    if (local.w == 0.0f || unit == glm::dvec3(0.0)) return glm::vec4(any_tangent(normal), 1.0f);
    const float w = (local.w < 0.0f) != mirrored ? -1.0f : 1.0f;
    return glm::vec4(glm::vec3(unit), w);
}

}  // namespace vkskel
