#version 460
#extension GL_GOOGLE_include_directive : require
// Preview: each pixel's mean (its radiance sum over its own sample count, so a pass in progress
// shows no seam) -> exposure -> sRGB -> 8 bit, packed for the swapchain; the skeleton overlay's
// pixels replace the image's where the film's surface is not nearer; the help text's band is
// dimmed and its ink drawn white.
#include "shared/preview.h"
#include "shared/wavefront.h"

layout(local_size_x = PREVIEW_GROUP_SIZE, local_size_y = PREVIEW_GROUP_SIZE) in;

layout(push_constant) uniform Push { PreviewPush pc; };

layout(std430, binding = PREVIEW_BINDING_FILM) readonly buffer FilmBuffer { FilmPixel film[]; };
layout(std430, binding = PREVIEW_BINDING_IMAGE) writeonly buffer ImageBuffer { uint image[]; };
layout(std430, binding = PREVIEW_BINDING_TEXT) readonly buffer TextBuffer { uint text[]; };
layout(std430, binding = PREVIEW_BINDING_OVERLAY) readonly buffer OverlayBuffer {
    OverlayPixel overlay[];
};

// The sRGB transfer curve (IEC 61966-2-1), as host/output_png applies it.
float srgb(float linear) {
    return linear <= 0.0031308f ? 12.92f * linear : 1.055f * pow(linear, 1.0f / 2.4f) - 0.055f;
}

void main() {
    uvec2 p = gl_GlobalInvocationID.xy;
    if (p.x >= pc.width || p.y >= pc.height) return;
    uint i = p.y * pc.width + p.x;
    vec4 sum = film[i].radiance;
    vec3 color = sum.w > 0.0f ? sum.rgb / sum.w : vec3(0.0f);
    color = clamp(color * pc.exposure, 0.0f, 1.0f);
    // The overlay, depth-tested against the film's mean first-hit distance.
    if ((pc.flags & PREVIEW_OVERLAY) != 0u) {
        float depth = sum.w > 0.0f ? film[i].albedo.w / sum.w : 0.0f;
        if (overlay_visible(overlay[i], depth)) color = overlay_color(overlay[i]);
    }
    if ((pc.flags & PREVIEW_SRGB_CURVE) != 0u)
        color = vec3(srgb(color.r), srgb(color.g), srgb(color.b));
    // The text band over the top rows.
    if (p.y < text[0]) color = text[1u + i] != 0u ? vec3(1.0f) : 0.35f * color;
    uvec3 c = uvec3(clamp(color, 0.0f, 1.0f) * 255.0f + 0.5f);
    if ((pc.flags & PREVIEW_SWAP_RB) != 0u) c = c.bgr;
    image[i] = c.r | (c.g << 8) | (c.b << 16) | (255u << 24);
}
