// The preview's tone-map kernel: its bindings, push constants and flags, shared by the host and
// shaders/preview_tonemap.comp.
#ifndef VKSKEL_SHARED_PREVIEW_H
#define VKSKEL_SHARED_PREVIEW_H

#include "shared/prelude.h"

SHARED_BEGIN

// Descriptor set 0 of preview_tonemap.
const uint PREVIEW_BINDING_FILM = 0u;   // FilmPixel[] (shared/wavefront.h)
const uint PREVIEW_BINDING_IMAGE = 1u;  // uint[] 8-bit RGBA (or BGRA), row-major
const uint PREVIEW_BINDING_TEXT = 2u;   // uint[]: [0] rows of the text band, then 1 = ink per pixel
const uint PREVIEW_BINDING_COUNT = 3u;

const uint PREVIEW_GROUP_SIZE = 8u;  // 8 x 8 pixels per workgroup

// PreviewPush.flags
const uint PREVIEW_SRGB_CURVE = 1u;  // apply the sRGB curve (off for an _SRGB swapchain format)
const uint PREVIEW_SWAP_RB = 2u;     // write B, G, R, A (a BGRA swapchain format)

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

SHARED_END

#ifdef __cplusplus
namespace vkskel::shared {
static_assert(sizeof(PreviewPush) == 32);
}  // namespace vkskel::shared
#endif

#endif
