// The wavefront's state as it lives in buffers: paths, queues, shadow rays, the film, and the
// binding numbers and push constants every kernel shares (one descriptor set for all).
#ifndef VKSKEL_SHARED_WAVEFRONT_H
#define VKSKEL_SHARED_WAVEFRONT_H

#include "shared/prelude.h"

SHARED_BEGIN

// Descriptor set 0, the same layout for every kernel: a storage buffer per binding but for the
// scene's read-only arrays and the *_TEXELS views that the kernels read the path state, the
// queues and the film through, which are uniform texel buffers (R32G32B32A32_UINT views of the
// same bytes unless said otherwise), and the parameters, a uniform buffer.
const uint BINDING_BVH_NODES = 0u;       // as BVH_BINDING_NODES in shared/bvh.h
const uint BINDING_BVH_TRIANGLES = 1u;   // as BVH_BINDING_TRIANGLES
const uint BINDING_PARAMS = 2u;          // RenderParams (uniform buffer)
const uint BINDING_SHADING = 3u;         // TriangleShading[]
const uint BINDING_MATERIALS = 4u;       // Material[]
const uint BINDING_LIGHTS = 5u;          // Light[]
const uint BINDING_PATHS = 6u;           // PathState[]
const uint BINDING_QUEUES = 7u;          // Queues
const uint BINDING_RAY_QUEUE = 8u;       // uint[] path indices
const uint BINDING_MATERIAL_QUEUE = 9u;  // uint[] path indices
const uint BINDING_SHADOW_QUEUE = 10u;   // ShadowRay[]
const uint BINDING_FILM = 11u;           // FilmPixel[]
const uint BINDING_NODE_GRID = 12u;      // R32_UINT, per voxel: nearest skeleton node, or -1
const uint BINDING_IMPORTANCE = 13u;     // vec4[] per (node, guided light): xyz point, w = valid
const uint BINDING_TEXTURE_SLOTS = 14u;  // TextureSlot[] (shared/texture.h)
const uint BINDING_TEXELS = 15u;         // uniform texel buffer, R8G8B8A8_UNORM: every image
const uint BINDING_TEXTURING = 16u;      // TriangleTexturing[] (placeholder when unused)
const uint BINDING_PATH_TEXELS = 17u;    // PathState[] as at BINDING_PATHS, for reading
const uint BINDING_EMITTER_QUEUE = 18u;  // uint[] path indices
const uint BINDING_SHADOW_TEXELS = 19u;  // ShadowRay[] as at BINDING_SHADOW_QUEUE, for reading
// The path queues as at BINDING_RAY_QUEUE, _MATERIAL_QUEUE and _EMITTER_QUEUE, for reading
// (R32_UINT views).
const uint BINDING_RAY_QUEUE_TEXELS = 20u;
const uint BINDING_MATERIAL_QUEUE_TEXELS = 21u;
const uint BINDING_EMITTER_QUEUE_TEXELS = 22u;
const uint BINDING_FILM_TEXELS = 23u;  // FilmPixel[] as at BINDING_FILM, for reading
const uint BINDING_COUNT = 24u;

const uint WORKGROUP_SIZE = 64u;

// Queue identifiers (index into Queues arrays).
const uint QUEUE_RAY = 0u;
const uint QUEUE_MATERIAL = 1u;
const uint QUEUE_SHADOW = 2u;
const uint QUEUE_EMITTER = 3u;  // paths whose ray hit an emissive triangle
const uint QUEUE_COUNT = 4u;

// Random-number dimensions within one bounce.
const uint DIM_PIXEL_JITTER = 0u;   // 2 dimensions
const uint DIM_LIGHT_CHOICE = 2u;
const uint DIM_LIGHT_POINT = 3u;    // 2
const uint DIM_DIRECTION = 5u;      // 3: strategy / lobe choice and the direction
const uint DIM_ROULETTE = 8u;
const uint DIMENSIONS_PER_BOUNCE = 16u;

// Stochastic opacity (alpha BLEND): the number that decides whether a ray stops at a triangle
// has dimension DIM_ALPHA | kind << ALPHA_KIND_SHIFT | triangle (triangle < 2^27, see bvh.h),
// apart from every per-bounce dimension, so each (ray, triangle) gets its own.
const uint DIM_ALPHA = 0x80000000u;
const uint ALPHA_KIND_SHIFT = 27u;
const uint ALPHA_RAY_EXTENSION = 0u;  // the path's next ray
const uint ALPHA_RAY_SHADOW = 1u;     // a light sample's shadow ray
const uint ALPHA_RAY_GUIDE = 2u;      // the skeleton lobe's visibility test

// RenderParams.flags
const uint RENDER_NEE = 1u;
// Skeleton lobes on (some node guides toward a light); the kernels see it as the
// specialization constant RENDER_GUIDED (host/wavefront.cpp): off, the lobes fold away.
const uint RENDER_GUIDE = 2u;
const uint RENDER_GUIDE_VISIBILITY = 4u;  // fall back to the BRDF when imp_n is not visible

// PathState.direction.w flags
const uint PATH_SPECULAR_BOUNCE = 1u;

// Constant for a whole render: written once by the host.
struct RenderParams {
    vec4 camera_position;   // xyz, w = tan(yfov / 2)
    vec4 camera_forward;    // xyz unit, w = aspect (width / height)
    vec4 camera_right;      // xyz unit
    vec4 camera_up;         // xyz unit
    uvec4 image;            // x width, y height, z seed, w flags
    uvec4 limits;           // x max depth, y light count, z rr start depth, w unused
    vec4 guide_origin;      // skeleton grid: xyz world position of voxel (0,0,0)'s corner, w voxel size
    uvec4 guide_dims;       // xyz voxels, w = guided lights (at most GUIDE_MAX_LOBES)
    vec4 guide_settings;    // x = c (probability of the skeleton lobe), y = exponent s
    vec4 guide_weights;     // choice probability q_L of each guided light
    vec4 background;        // rgb: radiance of the rays that escape (--background); w unused
};

// Per dispatch.
struct WavefrontPush {
    uint wave_start;        // first pixel of this wave
    uint wave_size;         // paths in this wave
    uint sample_index;
    uint bounce;
    uint queue_mask;        // queue_args: the queues to snapshot and reset
    uint film_start;        // the pixel at the start of the film's bound window
    uint pad1;
    uint pad2;
};

// One path of the wave; path i traces pixel wave_start + i.
struct PathState {
    vec4 origin;            // xyz ray origin, w = solid-angle pdf of the direction sampled there
    vec4 direction;         // xyz unit, w = bits(flags)
    vec4 throughput;        // rgb, w unused
    vec4 radiance;          // rgb accumulated, w unused
    vec4 hit;               // x = t (< 0: miss), y = bits(triangle), zw = barycentrics
    vec4 albedo;            // first hit: rgb albedo, w = depth (distance to first hit)
    vec4 normal;            // first hit: xyz shading normal, w = skeleton node + 1 (0: none)
};
// A PathState in 16-byte texels, for the kernels' texel-buffer view of the paths.
const uint PATH_STATE_TEXELS = 7u;

// A shadow ray and what it carries if unoccluded.
struct ShadowRay {
    vec4 origin;            // xyz, w = tmax
    vec4 direction;         // xyz unit, w = bits(path index)
    vec4 contribution;      // rgb, w unused
};
// A ShadowRay in 16-byte texels, for the kernels' texel-buffer view of the shadow queue.
const uint SHADOW_RAY_TEXELS = 3u;

// Queue counters: count is pushed to by producers; snapshot is what consumers read
// (taken, and count reset, by the queue_args kernel between stages); dispatch holds the
// indirect dispatch arguments (x, y, z, unused) for each queue.
// totals counts the rays traced over the whole render as 64-bit (lo, hi) pairs:
// xy extension rays, zw shadow rays.
struct Queues {
    uvec4 count;
    uvec4 snapshot;
    uvec4 dispatch[QUEUE_COUNT];
    uvec4 totals;
};

// Film sums over samples.
struct FilmPixel {
    vec4 radiance;          // rgb sum, w = samples taken
    vec4 radiance_sq;       // rgb sum of squares (for the variance of the mean), w unused
    vec4 albedo;            // rgb sum, w = depth sum
    vec4 normal;            // xyz sum, w = the last sample's skeleton node + 1 (0: none)
};
// A FilmPixel in 16-byte texels, for the kernels' texel-buffer view of the film.
const uint FILM_PIXEL_TEXELS = 4u;

SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace vkskel::shared {
static_assert(sizeof(RenderParams) == 176 && offsetof(RenderParams, image) == 64);
static_assert(offsetof(RenderParams, background) == 160);
static_assert(offsetof(RenderParams, guide_origin) == 96 && offsetof(RenderParams, guide_weights) == 144);
static_assert(sizeof(WavefrontPush) == 32);
static_assert(sizeof(PathState) == 16 * PATH_STATE_TEXELS && offsetof(PathState, hit) == 64);
static_assert(sizeof(ShadowRay) == 16 * SHADOW_RAY_TEXELS);
static_assert(sizeof(Queues) == 112 && offsetof(Queues, dispatch) == 32);
static_assert(offsetof(Queues, totals) == 96);
static_assert(QUEUE_COUNT <= 4, "Queues holds the counts of at most four queues in a uvec4");
static_assert(sizeof(FilmPixel) == 16 * FILM_PIXEL_TEXELS);
}  // namespace vkskel::shared
#endif

#endif
