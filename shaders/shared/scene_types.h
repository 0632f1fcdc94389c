// The scene as the kernels see it: structs that cross the bus (std430), shared by the
// host (scene upload) and GLSL. Sizes and offsets are checked at the end for C++.
#ifndef VKSKEL_SHARED_SCENE_TYPES_H
#define VKSKEL_SHARED_SCENE_TYPES_H

#include "shared/prelude.h"

SHARED_BEGIN

// Material flags (Material.params.w holds them as float bits).
const uint MATERIAL_DOUBLE_SIDED = 1u;
const uint MATERIAL_ALPHA_MASK = 2u;    // alphaMode MASK: opaque where alpha >= cutoff
const uint MATERIAL_ALPHA_BLEND = 4u;   // alphaMode BLEND: stochastic opacity alpha
const uint MATERIAL_THIN_WALLED = 8u;   // transmission without a volume (thickness 0)
const uint MATERIAL_TEXCOORD1 = 16u;    // a texture of it reads TEXCOORD_1 (TriangleTexturing)

// The glTF metallic-roughness material with KHR_materials_specular / _ior /
// _emissive_strength / _transmission / _volume folded in. Texture slots index TextureSlot.
struct Material {
    vec4 base_color;      // rgb linear base colour, a = alpha
    vec4 emission;        // rgb emitted radiance (factor x strength), a = normal texture scale
    vec4 specular;        // rgb KHR specularColorFactor, a = specularFactor
    vec4 params;          // x metallic, y perceptual roughness, z ior, w = uintBitsToFloat(flags)
    vec4 transmission;    // x transmission factor, y alpha cutoff, z thickness factor, w unused
    vec4 attenuation;     // rgb absorption coefficient per unit length (-ln(colour) / distance)
    uvec4 textures;       // slots: base colour, metallic-roughness, emissive, normal; INVALID_INDEX = none
    uvec4 textures2;      // x transmission slot; yzw unused (INVALID_INDEX)
};

// Texture flags (TextureSlot.image.w): wrap s in bits 0-1, wrap t in bits 2-3 (0 repeat,
// 1 clamp to edge, 2 mirrored repeat), then these.
const uint TEXTURE_NEAREST = 16u;       // magFilter NEAREST; bilinear otherwise
const uint TEXTURE_SRGB = 32u;          // texels are sRGB-encoded colour (base colour, emissive)
const uint TEXTURE_TEXCOORD1 = 64u;     // sampled through TEXCOORD_1

// One textureInfo of one material: an image in the texel buffer (RGBA8, rows top to bottom),
// its sampler, uv set and KHR_texture_transform.
struct TextureSlot {
    uvec4 image;          // x first texel, y width, z height, w flags
    vec4 transform_u;     // u' = dot(transform_u.xyz, vec3(u, v, 1))
    vec4 transform_v;     // v' = dot(transform_v.xyz, vec3(u, v, 1))
};

// Per-triangle shading data, in BVH triangle order.
struct TriangleShading {
    vec4 n0;              // xyz vertex normals (world space, unit)
    vec4 n1;
    vec4 n2;
    vec4 uv01;            // xy = uv of vertex 0, zw = uv of vertex 1 (TEXCOORD_0)
    vec4 uv2_ids;         // xy = uv of vertex 2, z = bits(material), w = bits(light or INVALID)
};

// What texturing needs beyond TriangleShading, in BVH triangle order: tangents for normal
// maps and the second uv set. A separate array (each texel buffer has its own size limit,
// 2^27 texels on lavapipe) read only for materials with a normal texture or MATERIAL_TEXCOORD1;
// empty (a placeholder) when no material needs it.
struct TriangleTexturing {
    vec4 t0;              // xyz vertex tangents (world space, unit), w = bitangent sign (+-1)
    vec4 t1;
    vec4 t2;
    vec4 uv1_01;          // xy = TEXCOORD_1 of vertex 0, zw = of vertex 1
    vec4 uv1_2;           // xy = TEXCOORD_1 of vertex 2, zw unused
};

// Light types (Light.info.x).
const uint LIGHT_TRIANGLE = 0u;         // an emissive triangle
const uint LIGHT_POINT = 1u;            // KHR_lights_punctual point
const uint LIGHT_SPOT = 2u;             // KHR_lights_punctual spot
const uint LIGHT_DIRECTIONAL = 3u;      // KHR_lights_punctual directional

// One light for next-event estimation, in light order: the emissive triangles (BVH order),
// then the punctual lights (scene order). One CDF over all of them, in proportion to power.
struct Light {
    vec4 p0;              // triangle: vertex 0, w = area; point, spot: position; w unused else
    vec4 p1;              // triangle: vertex 1; spot, directional: unit direction the light
                          // travels; w = probability of choosing this light
    vec4 p2;              // triangle: vertex 2; spot: x = cone scale, y = cone offset (the
                          // attenuation is clamp(cos x + y, 0, 1)^2); w = cumulative probability
                          // up to and including this light
    vec4 radiance;        // rgb: triangle: emitted radiance (factor, x emissive texture); point,
                          // spot: radiant intensity (W/sr); directional: irradiance (W/m^2)
    uvec4 info;           // x = LIGHT_* type, y = material flags (MATERIAL_*), z = triangle (BVH
                          // order) or INVALID_INDEX, w = material or INVALID_INDEX
};

// The arrays' elements in 16-byte texels, for the kernels' texel-buffer views of them.
const uint MATERIAL_TEXELS = 8u;
const uint TRIANGLE_SHADING_TEXELS = 5u;
const uint LIGHT_TEXELS = 5u;
const uint TEXTURE_SLOT_TEXELS = 3u;
const uint TRIANGLE_TEXTURING_TEXELS = 5u;

SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace vkskel::shared {
static_assert(sizeof(Material) == 16 * MATERIAL_TEXELS);
static_assert(offsetof(Material, emission) == 16 && offsetof(Material, params) == 48);
static_assert(offsetof(Material, transmission) == 64 && offsetof(Material, textures) == 96);
static_assert(sizeof(TextureSlot) == 16 * TEXTURE_SLOT_TEXELS);
static_assert(offsetof(TextureSlot, transform_v) == 32);
static_assert(sizeof(TriangleShading) == 16 * TRIANGLE_SHADING_TEXELS);
static_assert(offsetof(TriangleShading, uv01) == 48 && offsetof(TriangleShading, uv2_ids) == 64);
static_assert(sizeof(TriangleTexturing) == 16 * TRIANGLE_TEXTURING_TEXELS);
static_assert(offsetof(TriangleTexturing, uv1_01) == 48);
static_assert(sizeof(Light) == 16 * LIGHT_TEXELS);
static_assert(offsetof(Light, radiance) == 48 && offsetof(Light, info) == 64);
}  // namespace vkskel::shared
#endif

#endif
