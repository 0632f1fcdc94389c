// Texture sampling and the textured material, written once in the common subset of GLSL and
// C++ (prelude.h): glTF samplers (repeat, clamp to edge, mirrored repeat; bilinear or nearest),
// the exact sRGB decoding of colour textures, KHR_texture_transform, the two uv sets, and
// what a material's textures do to it (base colour and alpha, metallic B and roughness G,
// emission, normal map, alpha MASK / BLEND).
//
// Images. Every image lives in one texel array of RGBA8 texels, rows top to bottom, so that
// glTF uv (0, 0) is the top-left corner of texel (0, 0); texel (x, y) of a slot is at
// slot.image.x + y * width + x. Texel centres sit at half-integers: u * width - 0.5 is the
// continuous texel coordinate of bilinear filtering, floor(u * width) the texel of nearest.
// There is no mip chain: pixel filtering over many samples averages a minified texture.
//
// Access. Functions take the textures as their first parameter through TEXTURE_PARAM, passed
// on with TEXTURE_ARG, and read them through TEXTURE_SLOT(i) / TEXTURE_TEXEL(i):
//   - C++:  a TextureView (slots and RGBA8 bytes, e.g. a std::vector's data()).
//   - GLSL: the includer declares `TextureSlot load_texture_slot(uint i)` and
//           `uniform samplerBuffer texture_texels` (an R8G8B8A8_UNORM texel buffer view)
//           before including this header.
#ifndef VKSKEL_SHARED_TEXTURE_H
#define VKSKEL_SHARED_TEXTURE_H

#include "shared/prelude.h"
#include "shared/scene_types.h"

// The includer may define TEXTURES_ENABLED as a constant (a specialization constant in the
// kernels) that is false for a scene without textures.
#ifndef TEXTURES_ENABLED
#define TEXTURES_ENABLED true
#endif

SHARED_BEGIN

// Wrap modes (TextureSlot.image.w: bits 0-1 for s, bits 2-3 for t).
const uint TEXTURE_WRAP_REPEAT = 0u;
const uint TEXTURE_WRAP_CLAMP = 1u;
const uint TEXTURE_WRAP_MIRRORED = 2u;
const uint TEXTURE_WRAP_MASK = 3u;
const uint TEXTURE_WRAP_T_SHIFT = 2u;

// Shading normals closer to the geometric surface than this cosine fall back to the
// interpolated normal (a normal map must not turn the surface away from its side).
const float TEXTURE_MIN_NORMAL_COS = 1e-3f;

SHARED_END

#ifdef __cplusplus
namespace vkskel::shared {
// The textures as the CPU reads them: the slots and 4 bytes per texel.
struct TextureView {
    const TextureSlot* slots;
    const uint8_t* texels;
};

// Texel i as UNORM floats, as the R8G8B8A8_UNORM view returns it on the device.
inline vec4 texture_unorm_texel(const TextureView& textures, uint i) {
    const uint8_t* t = textures.texels + 4 * size_t(i);
    return vec4(float(t[0]), float(t[1]), float(t[2]), float(t[3])) * (1.0f / 255.0f);
}
}  // namespace vkskel::shared
#define TEXTURE_PARAM const TextureView &textures,
#define TEXTURE_ARG textures,
#define TEXTURE_SLOT(i) textures.slots[i]
#define TEXTURE_TEXEL(i) texture_unorm_texel(textures, i)
#else
#define TEXTURE_PARAM
#define TEXTURE_ARG
#define TEXTURE_SLOT(i) load_texture_slot(i)
#define TEXTURE_TEXEL(i) texelFetch(texture_texels, int(i))
#endif

SHARED_BEGIN

// The sRGB electro-optical transfer function (IEC 61966-2-1), exactly: linear from the code.
SHARED_INLINE float srgb_to_linear(float c) {
    return c <= 0.04045f ? c * (1.0f / 12.92f) : pow((c + 0.055f) * (1.0f / 1.055f), 2.4f);
}

// A fetched texel in linear terms: rgb decoded for sRGB slots, alpha always linear.
SHARED_INLINE vec4 texture_decode(vec4 texel, uint flags) {
    if ((flags & TEXTURE_SRGB) == 0u) return texel;
    return vec4(srgb_to_linear(texel.x), srgb_to_linear(texel.y), srgb_to_linear(texel.z), texel.w);
}

// KHR_texture_transform: (u, v, 1) through the slot's two rows.
SHARED_INLINE vec2 texture_transform(TextureSlot s, vec2 uv) {
    vec3 h = vec3(uv.x, uv.y, 1.0f);
    return vec2(dot(vec3(s.transform_u), h), dot(vec3(s.transform_v), h));
}

// A coordinate brought into the range that wrapping folds back, reading the same texels:
// [0, 1] for repeat, [0, 2] for mirrored repeat, [-1, 2] for clamp. NaN and infinities give 0.
SHARED_INLINE float texture_reduce(float u, uint mode) {
    if (!(abs(u) < 1e30f)) return 0.0f;
    if (mode == TEXTURE_WRAP_CLAMP) return clamp(u, -1.0f, 2.0f);
    float period = mode == TEXTURE_WRAP_MIRRORED ? 2.0f : 1.0f;
    return u - period * floor(u / period);
}

// A texel index of a reduced coordinate (in [-size - 1, 2 size]) folded into [0, size).
SHARED_INLINE int texture_wrap(int i, int size, uint mode) {
    if (mode == TEXTURE_WRAP_CLAMP) return clamp(i, 0, size - 1);
    int period = mode == TEXTURE_WRAP_MIRRORED ? 2 * size : size;
    if (i < 0) i += period;
    if (i >= period) i -= period;
    if (mode == TEXTURE_WRAP_MIRRORED && i >= size) i = period - 1 - i;
    return clamp(i, 0, size - 1);
}

SHARED_INLINE uint texture_wrap_s(TextureSlot s) {
    return s.image.w & TEXTURE_WRAP_MASK;
}
SHARED_INLINE uint texture_wrap_t(TextureSlot s) {
    return (s.image.w >> TEXTURE_WRAP_T_SHIFT) & TEXTURE_WRAP_MASK;
}

// Texel (x, y) of the slot's image (both in range), decoded.
SHARED_INLINE vec4 texture_texel(TEXTURE_PARAM TextureSlot s, int x, int y) {
    uint i = s.image.x + uint(y) * s.image.y + uint(x);
    return texture_decode(TEXTURE_TEXEL(i), s.image.w);
}

// Nearest filtering at uv (already transformed).
SHARED_INLINE vec4 texture_nearest(TEXTURE_PARAM TextureSlot s, vec2 uv) {
    int w = int(s.image.y);
    int h = int(s.image.z);
    int x = int(floor(texture_reduce(uv.x, texture_wrap_s(s)) * float(w)));
    int y = int(floor(texture_reduce(uv.y, texture_wrap_t(s)) * float(h)));
    return texture_texel(TEXTURE_ARG s, texture_wrap(x, w, texture_wrap_s(s)),
                         texture_wrap(y, h, texture_wrap_t(s)));
}

// Bilinear filtering at uv (already transformed): the four texels around it, each decoded
// before they are weighted (filtering happens in linear terms).
SHARED_INLINE vec4 texture_bilinear(TEXTURE_PARAM TextureSlot s, vec2 uv) {
    int w = int(s.image.y);
    int h = int(s.image.z);
    uint ws = texture_wrap_s(s);
    uint wt = texture_wrap_t(s);
    float x = texture_reduce(uv.x, ws) * float(w) - 0.5f;
    float y = texture_reduce(uv.y, wt) * float(h) - 0.5f;
    float x0 = floor(x);
    float y0 = floor(y);
    float fx = x - x0;
    float fy = y - y0;
    int xa = texture_wrap(int(x0), w, ws);
    int xb = texture_wrap(int(x0) + 1, w, ws);
    int ya = texture_wrap(int(y0), h, wt);
    int yb = texture_wrap(int(y0) + 1, h, wt);
    vec4 top = mix(texture_texel(TEXTURE_ARG s, xa, ya), texture_texel(TEXTURE_ARG s, xb, ya), fx);
    vec4 bottom =
        mix(texture_texel(TEXTURE_ARG s, xa, yb), texture_texel(TEXTURE_ARG s, xb, yb), fx);
    return mix(top, bottom, fy);
}

SHARED_INLINE bool texture_uses_texcoord1(TextureSlot s) {
    return (s.image.w & TEXTURE_TEXCOORD1) != 0u;
}

// The slot sampled at a surface point with uv sets uv0 and uv1: set, transform, filter.
SHARED_INLINE vec4 texture_sample(TEXTURE_PARAM TextureSlot s, vec2 uv0, vec2 uv1) {
    vec2 uv = texture_transform(s, texture_uses_texcoord1(s) ? uv1 : uv0);
    if ((s.image.w & TEXTURE_NEAREST) != 0u) return texture_nearest(TEXTURE_ARG s, uv);
    return texture_bilinear(TEXTURE_ARG s, uv);
}

// Slot `slot` sampled, or white where there is none (INVALID_INDEX).
SHARED_INLINE vec4 texture_or_white(TEXTURE_PARAM uint slot, vec2 uv0, vec2 uv1) {
    if (!TEXTURES_ENABLED || slot == INVALID_INDEX) return vec4(1.0f);
    return texture_sample(TEXTURE_ARG TEXTURE_SLOT(slot), uv0, uv1);
}

// The material at a surface point: base colour and alpha times the base colour texture,
// metallic times its B and roughness times its G (metallic-roughness texture), emission times
// the emissive texture. The normal texture is applied by normal_mapped.
SHARED_INLINE Material textured_material(TEXTURE_PARAM Material m, vec2 uv0, vec2 uv1) {
    m.base_color *= texture_or_white(TEXTURE_ARG m.textures.x, uv0, uv1);
    vec4 mr = texture_or_white(TEXTURE_ARG m.textures.y, uv0, uv1);
    m.params.x *= mr.z;
    m.params.y *= mr.y;
    vec4 e = texture_or_white(TEXTURE_ARG m.textures.z, uv0, uv1);
    m.emission = vec4(vec3(m.emission) * vec3(e), m.emission.w);
    m.transmission.x *= texture_or_white(TEXTURE_ARG m.textures2.x, uv0, uv1).x;
    return m;
}

// The emitted radiance factor at a surface point (emission times the emissive texture).
SHARED_INLINE vec3 textured_emission(TEXTURE_PARAM Material m, vec2 uv0, vec2 uv1) {
    return vec3(m.emission) * vec3(texture_or_white(TEXTURE_ARG m.textures.z, uv0, uv1));
}

// The material's alpha at a surface point: baseColorFactor.a times the texture's alpha (which
// is linear even in an sRGB texture, so the slot's decoding is skipped).
SHARED_INLINE float material_alpha(TEXTURE_PARAM Material m, vec2 uv0, vec2 uv1) {
    if (!TEXTURES_ENABLED || m.textures.x == INVALID_INDEX) return m.base_color.w;
    TextureSlot s = TEXTURE_SLOT(m.textures.x);
    s.image.w &= ~TEXTURE_SRGB;
    return m.base_color.w * texture_sample(TEXTURE_ARG s, uv0, uv1).w;
}

// Whether a ray stops at a point of alpha `alpha`: MASK where alpha >= cutoff; BLEND with
// probability alpha, decided by u uniform in [0, 1) (stochastic opacity, unbiased for the
// blended result); opaque materials always.
SHARED_INLINE bool material_alpha_accepts(Material m, float alpha, float u) {
    uint flags = floatBitsToUint(m.params.w);
    if ((flags & MATERIAL_ALPHA_MASK) != 0u) return alpha >= m.transmission.y;
    if ((flags & MATERIAL_ALPHA_BLEND) != 0u) return u < alpha;
    return true;
}

// The expected opacity at a point of alpha `alpha`: what a light sample on an alpha-tested
// emitter is weighted by, so that it agrees with the rays that hit it.
SHARED_INLINE float material_coverage(Material m, float alpha) {
    uint flags = floatBitsToUint(m.params.w);
    if ((flags & MATERIAL_ALPHA_MASK) != 0u) return alpha >= m.transmission.y ? 1.0f : 0.0f;
    if ((flags & MATERIAL_ALPHA_BLEND) != 0u) return clamp(alpha, 0.0f, 1.0f);
    return 1.0f;
}

// The normal-mapped shading normal: the texel's rgb as a tangent-space normal 2 rgb - 1, its
// xy scaled by `scale` (normalTexture.scale), in the frame (T, B, N) with N the interpolated
// unit normal, T the tangent made orthogonal to it and B = sign N x T. The interpolated normal
// where the frame or the result is degenerate.
SHARED_INLINE vec3 normal_mapped(vec3 n, vec4 tangent, vec3 texel, float scale) {
    vec3 t = vec3(tangent) - dot(vec3(tangent), n) * n;
    float t_len = length(t);
    if (!(t_len > 1e-6f)) return n;
    t /= t_len;
    vec3 b = (tangent.w < 0.0f ? -1.0f : 1.0f) * cross(n, t);
    vec3 local = 2.0f * texel - 1.0f;
    vec3 mapped = scale * local.x * t + scale * local.y * b + local.z * n;
    float len = length(mapped);
    return len > 1e-6f ? mapped / len : n;
}

SHARED_END

#endif
