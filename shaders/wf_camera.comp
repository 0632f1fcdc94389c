#version 460
#extension GL_GOOGLE_include_directive : require
// Camera rays: one path per pixel of the wave, a jittered pinhole ray each, into the ray queue.
#include "wf_common.glsl"

vec3 camera_direction(uint pixel, vec2 jitter) {
    uint width = params.image.x;
    vec2 film = vec2(float(pixel % width), float(pixel / width)) + jitter;
    vec2 ndc = 2.0f * film / vec2(params.image.xy) - 1.0f;
    float tan_half = params.camera_position.w;
    float aspect = params.camera_forward.w;
    vec3 d = params.camera_forward.xyz + ndc.x * tan_half * aspect * params.camera_right.xyz -
             ndc.y * tan_half * params.camera_up.xyz;
    return normalize(d);
}

void main() {
    uint path = gl_GlobalInvocationID.x;
    if (path >= pc.wave_size) return;
    PathState state;
    state.origin = vec4(params.camera_position.xyz, 0.0f);
    vec3 direction = camera_direction(path_pixel(path), path_random2(path, DIM_PIXEL_JITTER));
    state.direction = vec4(direction, uintBitsToFloat(PATH_SPECULAR_BOUNCE));
    state.throughput = vec4(1.0f);
    state.radiance = vec4(0.0f);
    state.hit = vec4(-1.0f);
    state.albedo = vec4(0.0f);
    state.normal = vec4(0.0f);
    paths[path] = state;
    push_ray(path);
}
