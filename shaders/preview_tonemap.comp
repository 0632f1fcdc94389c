#version 460
#extension GL_GOOGLE_include_directive : require
// Preview: each pixel's mean (its radiance sum over its own sample count, so a pass in progress
// shows no seam) -> exposure -> sRGB -> 8 bit, packed for the swapchain; the skeleton overlay's
// pixels replace the image's where the film's surface is not nearer; the help text's band is
// dimmed and its ink drawn white. The film and the overlay are read through texel views: a
// window's film may be larger than one storage-buffer binding (2^21 pixels on lavapipe).
#include "shared/preview.h"
#include "shared/wavefront.h"

layout(local_size_x = PREVIEW_GROUP_SIZE, local_size_y = PREVIEW_GROUP_SIZE) in;

layout(push_constant) uniform Push { PreviewPush pc; };

layout(binding = PREVIEW_BINDING_FILM) uniform usamplerBuffer film_texels;
layout(std430, binding = PREVIEW_BINDING_IMAGE) writeonly buffer ImageBuffer { uint image[]; };
layout(std430, binding = PREVIEW_BINDING_TEXT) readonly buffer TextBuffer { uint text[]; };
layout(binding = PREVIEW_BINDING_OVERLAY) uniform usamplerBuffer overlay_texels;

// Texel k of film pixel i (FilmPixel's fields in order: 0 radiance, 2 albedo and depth).
vec4 film_texel(uint i, uint k) {
    return uintBitsToFloat(texelFetch(film_texels, int(FILM_PIXEL_TEXELS * i + k)));
}

OverlayPixel load_overlay(uint i) {
    OverlayPixel overlay;
    overlay.color = texelFetch(overlay_texels, int(OVERLAY_PIXEL_TEXELS * i)).x;
    overlay.depth =
        uintBitsToFloat(texelFetch(overlay_texels, int(OVERLAY_PIXEL_TEXELS * i + 1u)).x);
    return overlay;
}

// The sRGB transfer curve (IEC 61966-2-1), as host/output_png applies it.
float srgb(float linear) {
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * pow(linear, 1.0f / 2.4f) - 0.055f;
}

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    uint i = p.y * pc.width + p.x;
    vec4 sum = film_texel(i, 0u);
    vec3 color = sum.w > 0.0f ? sum.rgb / sum.w : vec3(0.0f);
    color = clamp(color * pc.exposure, 0.0f, 1.0f);
    // The overlay, depth-tested against the film's mean first-hit distance.
    if ((pc.flags & PREVIEW_OVERLAY) != 0u) {
        float depth = sum.w > 0.0f ? film_texel(i, 2u).w / sum.w : 0.0f;
        OverlayPixel overlay = load_overlay(i);
        if (overlay_visible(overlay, depth)) color = overlay_color(overlay);
    }
    if ((pc.flags & PREVIEW_SRGB_CURVE) != 0u)
        color = vec3(srgb(color.r), srgb(color.g), srgb(color.b));
    // The text band over the top rows.
    if (p.y < text[0]) color = text[1u + i] != 0u ? vec3(1.0f) : 0.35f * color;
    uvec3 c = uvec3(clamp(color, 0.0f, 1.0f) * 255.0f + 0.5f);
    if ((pc.flags & PREVIEW_SWAP_RB) != 0u) c = c.bgr;
    image[i] = c.r | (c.g << 8) | (c.b << 16) | (255u << 24);
}
