#version 460
// Closest hits of a buffer of rays, the BVH in storage buffers (see bvh_trace.glsl).
#extension GL_GOOGLE_include_directive : require

#include "bvh_trace.glsl"
