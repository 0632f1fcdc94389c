#version 460
// Closest hits of a buffer of rays, the BVH in uniform texel buffers: bindings 0 and 1 are
// R32G32B32A32_UINT views of the node and triangle buffers (see bvh_trace.glsl).
#extension GL_GOOGLE_include_directive : require

#define BVH_TEXEL_BUFFERS
#include "bvh_trace.glsl"
