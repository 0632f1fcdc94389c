#version 460
// Closest hits of a buffer of rays, the BVH and the rays in uniform texel buffers: bindings 0, 1
// and 2 are R32G32B32A32_UINT views of the node, triangle and ray buffers (see bvh_trace.glsl).
#extension GL_GOOGLE_include_directive : require

#define BVH_TEXEL_BUFFERS
#include "bvh_trace.glsl"
