#pragma once
// Tangent frames for normal mapping, in glTF's convention: xyz is the unit tangent along +u and
// w = +1 or -1 the bitangent sign, the bitangent being w * cross(normal, xyz), which points along
// -v (up in the image, whose v runs downwards) where the uv mapping is not mirrored.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel {

// Per-corner tangents (3 corners per triangle) by the MikkTSpace algorithm (M. Mikkelsen,
// "Simulation of Wrinkled Surfaces Revisited", 2008), which glTF 2.0 recommends where TANGENT is
// missing:
// - corners with equal (position, normal, uv) are one vertex, however the file indexes them;
// - each triangle has its unit dP/du and an orientation, from the sign of its uv area; a triangle
//   without usable uv derivatives takes the orientation of the first group that reaches it;
// - around a vertex, triangles joined by shared edges and of one orientation form a group (a
//   mirror line or uv seam splits the vertex); the group's tangent is the sum of its triangles'
//   dP/du, each projected onto the plane of the vertex normal, normalised and weighted by the
//   corner's angle in that plane; w = +1 where the uv map keeps the orientation (the signed
//   (u, -v) area of the counter-clockwise triangle is positive), -1 where it mirrors;
// - a triangle with two corners at one position copies, per corner, the tangent of a good corner
//   of the same vertex.
// The normal of a corner is `normals[v]` where given and not zero, else the triangle's face
// normal. vec4(0) where no usable tangent exists (world_tangent then picks any).
std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& corners);

// Bytes that generate_tangents holds at most per corner and per vertex, for memory budgets.
inline constexpr uint64_t kTangentBytesPerCorner = 128;
inline constexpr uint64_t kTangentBytesPerVertex = 4;

// A unit vector orthogonal to the unit vector n (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited").
glm::vec3 any_tangent(glm::vec3 n);

// A mesh-space tangent in world space: xyz through the linear part of the node's transform,
// Gram-Schmidt orthogonalised to the world normal, w negated when the transform mirrors (its
// determinant is negative: the bitangent then turns with the mirrored normal). A zero or
// degenerate tangent becomes (any_tangent(normal), +1).
glm::vec4 world_tangent(glm::vec4 local, const glm::dmat3& linear, bool mirrored, glm::vec3 normal);

}  // namespace vkskel
