// The preview's tone-map kernel: its bindings, push constants and flags, and the skeleton
// overlay's pixels and depth test, shared by the host and shaders/preview_tonemap.comp.
#ifndef VKSKEL_SHARED_PREVIEW_H
#define VKSKEL_SHARED_PREVIEW_H

#include "shared/prelude.h"

SHARED_BEGIN

// Descriptor set 0 of preview_tonemap.
const uint PREVIEW_BINDING_FILM = 0u;   // FilmPixel[] (shared/wavefront.h), R32G32B32A32_UINT view
const uint PREVIEW_BINDING_IMAGE = 1u;  // uint[] 8-bit RGBA (or BGRA), row-major
const uint PREVIEW_BINDING_TEXT = 2u;   // uint[]: [0] rows of the text band, then 1 = ink per pixel
const uint PREVIEW_BINDING_OVERLAY = 3u;  // OverlayPixel[] per film pixel (with PREVIEW_OVERLAY),
                                          // R32_UINT view
const uint PREVIEW_BINDING_COUNT = 4u;

const uint PREVIEW_GROUP_SIZE = 8u;  // 8 x 8 pixels per workgroup

// PreviewPush.flags
const uint PREVIEW_SRGB_CURVE = 1u;  // apply the sRGB curve (off for an _SRGB swapchain format)
const uint PREVIEW_SWAP_RB = 2u;     // write B, G, R, A (a BGRA swapchain format)
const uint PREVIEW_OVERLAY = 4u;     // draw the skeleton overlay's pixels over the image

struct PreviewPush {
    uint width;       // of the film and of the image buffer
    uint height;
    uint flags;
    uint pad0;
    float exposure;   // the linear scale 2^EV
    float pad1;
    float pad2;
    float pad3;
};

// One pixel of the skeleton overlay: its colour, 0 where nothing is drawn, else linear display
// RGB in 8 bits each (r lowest) with 0xff in the top byte; and the drawn point's distance from
// the camera, the same measure as the film's depth layer (the first hit's ray distance).
struct OverlayPixel {
    uint color;
    float depth;
};

const uint OVERLAY_DRAWN = 0xff000000u;
const uint OVERLAY_PIXEL_TEXELS = 2u;  // 32-bit texels

// An overlay pixel shows unless the film's surface there is nearer than the drawn point (with a
// little slack for the depth's mean over the pixel); where the film has no depth (no sample
// yet, or the rays escaped) it always shows.
const float OVERLAY_DEPTH_SLACK = 1.001f;

SHARED_INLINE bool overlay_visible(OverlayPixel overlay, float film_depth) {
    if ((overlay.color & OVERLAY_DRAWN) == 0u) return false;
    return film_depth <= 0.0f || overlay.depth <= film_depth * OVERLAY_DEPTH_SLACK;
}

// The overlay pixel's colour, linear in [0, 1].
SHARED_INLINE vec3 overlay_color(OverlayPixel overlay) {
    uint c = overlay.color;
    return vec3(float(c & 0xffu), float((c >> 8u) & 0xffu), float((c >> 16u) & 0xffu)) / 255.0f;
}

SHARED_END

#ifdef __cplusplus
#include <cstddef>
namespace vkskel::shared {
static_assert(sizeof(PreviewPush) == 32);
static_assert(sizeof(OverlayPixel) == 4 * OVERLAY_PIXEL_TEXELS);
static_assert(offsetof(OverlayPixel, depth) == 4);
}  // namespace vkskel::shared
#endif

#endif
