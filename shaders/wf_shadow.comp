#version 460
#extension GL_GOOGLE_include_directive : require
// Shadow rays: an unoccluded one adds its light sample's contribution to its path.
#include "wf_common.glsl"

void main() {
    uint entry = queue_entry(QUEUE_SHADOW);
    if (entry == INVALID_INDEX) return;
    ShadowRay ray = load_shadow_ray(entry);
    uint path = floatBitsToUint(ray.direction.w);
    if (trace_occluded(path, ALPHA_RAY_SHADOW, ray.origin.xyz, ray.direction.xyz, ray.origin.w)) return;
    add_radiance(path, ray.contribution.rgb);
}
