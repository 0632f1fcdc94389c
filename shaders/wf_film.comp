#version 460
#extension GL_GOOGLE_include_directive : require
// Film: each path adds its radiance and first-hit features to its pixel. One path per pixel per
// wave, so the sums need no atomics and their order (by sample) is fixed.
#include "wf_common.glsl"

FilmPixel load_film_pixel(uint pixel) {
    uint first = FILM_PIXEL_TEXELS * pixel;
    FilmPixel p;
    p.radiance = texel_vec4(film_texels, first);
    p.radiance_sq = texel_vec4(film_texels, first + 1u);
    p.albedo = texel_vec4(film_texels, first + 2u);
    p.normal = texel_vec4(film_texels, first + 3u);
    return p;
}

void main() {
    uint path = gl_GlobalInvocationID.x;
    if (path >= pc.wave_size) return;
    PathState state = load_path(path);
    uint pixel = path_pixel(path) - pc.film_start;  // in the film's bound window
    vec3 radiance = state.radiance.rgb;
    // A NaN or infinite sample would poison the pixel for good: drop it (and count nothing).
    if (any(isnan(radiance)) || any(isinf(radiance))) radiance = vec3(0.0f);
    // The sums so far through the film's texel view, which lavapipe fetches with vector gathers.
    FilmPixel sums = load_film_pixel(pixel);
    sums.radiance += vec4(radiance, 1.0f);
    sums.radiance_sq.rgb += radiance * radiance;
    sums.albedo += state.albedo;
    sums.normal.xyz += state.normal.xyz;
    sums.normal.w = state.normal.w;  // the skeleton node of the last sample's first hit
    film[pixel] = sums;
}
