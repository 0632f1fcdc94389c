#version 460
#extension GL_GOOGLE_include_directive : require
// Film: each path adds its radiance and first-hit features to its pixel. One path per pixel per
// wave, so the sums need no atomics and their order (by sample) is fixed.
#include "wf_common.glsl"

void main() {
    uint path = gl_GlobalInvocationID.x;
    if (path >= pc.wave_size) return;
    PathState state = paths[path];
    uint pixel = path_pixel(path);
    vec3 radiance = state.radiance.rgb;
    // A NaN or infinite sample would poison the pixel for good: drop it (and count nothing).
    if (any(isnan(radiance)) || any(isinf(radiance))) radiance = vec3(0.0f);
    film[pixel].radiance += vec4(radiance, 1.0f);
    film[pixel].radiance_sq.rgb += radiance * radiance;
    film[pixel].albedo += state.albedo;
    film[pixel].normal.xyz += state.normal.xyz;
    film[pixel].normal.w = state.normal.w;  // the skeleton node of the last sample's first hit
}
