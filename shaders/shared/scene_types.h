// The scene as the kernels see it: structs that cross the bus (std430), shared by the
// host (scene upload) and GLSL. Sizes and offsets are checked at the end for C++.
#ifndef VKSKEL_SHARED_SCENE_TYPES_H
#define VKSKEL_SHARED_SCENE_TYPES_H

#include "shared/prelude.h"

SHARED_BEGIN

// Material flags (Material.params.w holds them as float bits).
const uint MATERIAL_DOUBLE_SIDED = 1u;

// The glTF metallic-roughness material with KHR_materials_specular / _ior /
// _emissive_strength folded in.
struct Material {
    vec4 base_color;      // rgb linear base colour, a = alpha
    vec4 emission;        // rgb emitted radiance (factor x strength), a unused
    vec4 specular;        // rgb KHR specularColorFactor, a = specularFactor
    vec4 params;          // x metallic, y perceptual roughness, z ior, w = uintBitsToFloat(flags)
};

// Per-triangle shading data, in BVH triangle order.
struct TriangleShading {
    vec4 n0;              // xyz vertex normals (world space, unit)
    vec4 n1;
    vec4 n2;
    vec4 uv01;            // xy = uv of vertex 0, zw = uv of vertex 1
    vec4 uv2_ids;         // xy = uv of vertex 2, z = bits(material), w = bits(light or INVALID)
};

// One emissive triangle for next-event estimation, in light order.
struct EmissiveTriangle {
    vec4 p0;              // xyz world position, w = area
    vec4 p1;              // xyz, w = probability of choosing this light
    vec4 p2;              // xyz, w = bits(flags: MATERIAL_DOUBLE_SIDED)
    vec4 radiance;        // rgb emitted radiance, w = cumulative probability up to and including it
};

SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace vkskel::shared {
static_assert(sizeof(Material) == 64);
static_assert(offsetof(Material, emission) == 16 && offsetof(Material, params) == 48);
static_assert(sizeof(TriangleShading) == 80);
static_assert(offsetof(TriangleShading, uv01) == 48 && offsetof(TriangleShading, uv2_ids) == 64);
static_assert(sizeof(EmissiveTriangle) == 64);
static_assert(offsetof(EmissiveTriangle, radiance) == 48);
}  // namespace vkskel::shared
#endif

#endif
