#include "host/scene_tangents.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vkskel {
namespace {

// The unit vector along v, or zero when v is zero or not finite.
glm::dvec3 unit_or_zero(glm::dvec3 v) {
    const double length = glm::length(v);
    return length > 0.0 && std::isfinite(length) ? v / length : glm::dvec3(0.0);
}

// The interior angle of a triangle at corner p between edges to q and r.
double corner_angle(glm::dvec3 p, glm::dvec3 q, glm::dvec3 r) {
    const double cosine = glm::dot(unit_or_zero(q - p), unit_or_zero(r - p));
    return std::acos(std::clamp(cosine, -1.0, 1.0));
}

// Sums of angle-weighted unit vectors at each vertex.
struct Accumulated {
    std::vector<glm::dvec3> along_u, along_v, normal;
};

// Adds one triangle: its dP/du and dP/dv solve [e1 e2] = [dP/du dP/dv] [duv1 duv2].
void accumulate(const std::array<uint32_t, 3>& v, const std::vector<glm::vec3>& positions,
                const std::vector<glm::vec2>& uvs, Accumulated& sum) {
    const glm::dvec3 p[3] = {positions[v[0]], positions[v[1]], positions[v[2]]};
    const glm::dvec2 uv[3] = {uvs[v[0]], uvs[v[1]], uvs[v[2]]};
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
    const double det = d1.x * d2.y - d2.x * d1.y;
    const glm::dvec3 face = unit_or_zero(glm::cross(e1, e2));
    const bool mapped = det != 0.0 && std::isfinite(det);
    const glm::dvec3 along_u = mapped ? unit_or_zero((e1 * d2.y - e2 * d1.y) / det) : glm::dvec3(0);
    const glm::dvec3 along_v = mapped ? unit_or_zero((e2 * d1.x - e1 * d2.x) / det) : glm::dvec3(0);
    for (int k = 0; k < 3; ++k) {
        const double angle = corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
        sum.along_u[v[size_t(k)]] += angle * along_u;
        sum.along_v[v[size_t(k)]] += angle * along_v;
        sum.normal[v[size_t(k)]] += angle * face;
    }
}

// One vertex's tangent from its sums: orthogonal to its normal, w from the handedness.
glm::vec4 vertex_tangent(glm::dvec3 along_u, glm::dvec3 along_v, glm::dvec3 normal) {
    const glm::dvec3 n = unit_or_zero(normal);
    const glm::dvec3 t = unit_or_zero(along_u - n * glm::dot(n, along_u));
    if (t == glm::dvec3(0.0)) return glm::vec4(0.0f);
    // glTF: w * cross(n, t) points along -v (the image's up).
    const float w = glm::dot(glm::cross(n, t), along_v) > 0.0 ? -1.0f : 1.0f;
    return glm::vec4(glm::vec3(t), w);
}

}  // namespace

std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& corners) {
    const size_t n = positions.size();
    Accumulated sum{std::vector<glm::dvec3>(n), std::vector<glm::dvec3>(n),
                    std::vector<glm::dvec3>(n)};
    for (size_t t = 0; t + 2 < corners.size(); t += 3)
        accumulate({corners[t], corners[t + 1], corners[t + 2]}, positions, uvs, sum);
    std::vector<glm::vec4> tangents(n);
    for (size_t v = 0; v < n; ++v) {
        const glm::dvec3 given = normals.empty() ? glm::dvec3(0.0) : glm::dvec3(normals[v]);
        const glm::dvec3 normal = unit_or_zero(given) != glm::dvec3(0.0) ? given : sum.normal[v];
        tangents[v] = vertex_tangent(sum.along_u[v], sum.along_v[v], normal);
    }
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
