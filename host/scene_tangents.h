#pragma once
// Tangent frames for normal mapping, in glTF's convention: xyz is the unit tangent along +u and
// w = +1 or -1 the bitangent sign, the bitangent being w * cross(normal, xyz), which points along
// -v (up in the image, whose v runs downwards) where the uv mapping is not mirrored.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel {

// Per-vertex tangents of an indexed triangle list (3 corners per triangle) from one uv set:
// each triangle's unit dP/du and dP/dv, weighted by its angle at the vertex, summed over the
// triangles that share the vertex index; w from the handedness of (normal, dP/du, dP/dv). The
// vertex normal is `normals[v]` where given, else the angle-weighted face normal. vec4(0) where
// no triangle at the vertex has a usable uv parametrisation. xyz is orthogonalised to the vertex
// normal (and again by world_tangent, to the normal the triangle ends up with).
std::vector<glm::vec4> generate_tangents(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::vec3>& normals,
                                         const std::vector<glm::vec2>& uvs,
                                         const std::vector<uint32_t>& corners);

// A unit vector orthogonal to the unit vector n (Duff et al. 2017, "Building an Orthonormal
// Basis, Revisited").
glm::vec3 any_tangent(glm::vec3 n);

// A mesh-space tangent in world space: xyz through the linear part of the node's transform,
// Gram-Schmidt orthogonalised to the world normal, w negated when the transform mirrors (its
// determinant is negative: the bitangent then turns with the mirrored normal). A zero or
// degenerate tangent becomes (any_tangent(normal), +1).
glm::vec4 world_tangent(glm::vec4 local, const glm::dmat3& linear, bool mirrored, glm::vec3 normal);

}  // namespace vkskel
