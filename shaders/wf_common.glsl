// Declarations every wavefront kernel shares: the descriptor set of shared/wavefront.h, the push
// constants, queue pushes, and the reconstruction of a surface hit.

#define BVH_TEXEL_BUFFERS
#include "shared/bvh.h"
#include "shared/direction.h"
#include "shared/rng.h"
#include "shared/sampling.h"
#include "shared/scene_types.h"
#include "shared/wavefront.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(push_constant) uniform Push { WavefrontPush pc; };

layout(std430, binding = BINDING_PARAMS) readonly buffer ParamsBuffer { RenderParams params; };
layout(std430, binding = BINDING_SHADING) readonly buffer ShadingBuffer { TriangleShading shading[]; };
layout(std430, binding = BINDING_MATERIALS) readonly buffer MaterialBuffer { Material materials[]; };
layout(std430, binding = BINDING_LIGHTS) readonly buffer LightBuffer { EmissiveTriangle lights[]; };
layout(std430, binding = BINDING_PATHS) buffer PathBuffer { PathState paths[]; };
layout(std430, binding = BINDING_QUEUES) coherent buffer QueueBuffer { Queues queues; };
layout(std430, binding = BINDING_RAY_QUEUE) buffer RayQueue { uint ray_queue[]; };
layout(std430, binding = BINDING_MATERIAL_QUEUE) buffer MaterialQueue { uint material_queue[]; };
layout(std430, binding = BINDING_SHADOW_QUEUE) buffer ShadowQueue { ShadowRay shadow_queue[]; };
layout(std430, binding = BINDING_FILM) buffer FilmBuffer { FilmPixel film[]; };
layout(std430, binding = BINDING_NODE_GRID) readonly buffer NodeGrid { int node_grid[]; };
layout(std430, binding = BINDING_IMPORTANCE) readonly buffer Importance { vec4 importance[]; };

// The path's pixel, and its random numbers for this bounce.
uint path_pixel(uint path) { return pc.wave_start + path; }

float path_random(uint path, uint dimension) {
    return rng_float(params.image.z, path_pixel(path), pc.sample_index, pc.bounce, dimension);
}

vec2 path_random2(uint path, uint dimension) {
    return vec2(path_random(path, dimension), path_random(path, dimension + 1u));
}

void push_ray(uint path) { ray_queue[atomicAdd(queues.count[QUEUE_RAY], 1u)] = path; }
void push_material(uint path) { material_queue[atomicAdd(queues.count[QUEUE_MATERIAL], 1u)] = path; }
void push_shadow(ShadowRay ray) { shadow_queue[atomicAdd(queues.count[QUEUE_SHADOW], 1u)] = ray; }

// The index of this invocation's entry in `queue`, or INVALID_INDEX past its snapshot.
uint queue_entry(uint queue) {
    uint i = gl_GlobalInvocationID.x;
    return i < queues.snapshot[queue] ? i : INVALID_INDEX;
}

BvhRay make_ray(vec3 origin, vec3 direction, float tmax) {
    BvhRay ray;
    ray.origin = origin;
    ray.tmin = 0.0f;
    ray.direction = direction;
    ray.tmax = tmax;
    return ray;
}

// The closest hit along a ray: (t, bits(triangle), barycentrics), t = -1 for a miss.
vec4 trace_closest(vec3 origin, vec3 direction, float tmax) {
    BvhHit hit;
    if (!bvh_intersect_closest(make_ray(origin, direction, tmax), hit)) return vec4(-1.0f);
    return vec4(hit.t, uintBitsToFloat(hit.triangle), hit.barycentrics);
}

// Whether anything lies along the ray before tmax (in units of `direction`).
bool trace_occluded(vec3 origin, vec3 direction, float tmax) {
    return bvh_occluded(make_ray(origin, direction, tmax));
}

void triangle_positions(uint triangle, OUT(vec3) p0, OUT(vec3) p1, OUT(vec3) p2) {
    BvhTriangle t = BVH_TRIANGLE(triangle);
    p0 = t.v0.xyz;
    p1 = t.v1.xyz;
    p2 = t.v2.xyz;
}

// A surface hit rebuilt from the path's (t, triangle, barycentrics).
struct SurfaceHit {
    vec3 position;
    vec3 geometric_normal;  // unit, on the counter-clockwise (front) side
    vec3 shading_normal;    // interpolated, unit, on the side of geometric_normal
    bool front_face;        // the ray arrived on the front side
    uint material;
    uint light;             // emissive triangle index, or INVALID_INDEX
};

SurfaceHit surface_hit(PathState state) {
    uint triangle = floatBitsToUint(state.hit.y);
    vec2 b = state.hit.zw;
    vec3 p0, p1, p2;
    triangle_positions(triangle, p0, p1, p2);
    TriangleShading s = shading[triangle];
    SurfaceHit hit;
    hit.position = (1.0f - b.x - b.y) * p0 + b.x * p1 + b.y * p2;
    hit.geometric_normal = normalize(cross(p1 - p0, p2 - p0));
    vec3 n = (1.0f - b.x - b.y) * s.n0.xyz + b.x * s.n1.xyz + b.y * s.n2.xyz;
    n = dot(n, n) > 0.0f ? normalize(n) : hit.geometric_normal;
    hit.shading_normal = dot(n, hit.geometric_normal) < 0.0f ? -n : n;
    hit.front_face = dot(state.direction.xyz, hit.geometric_normal) < 0.0f;
    hit.material = floatBitsToUint(s.uv2_ids.z);
    hit.light = floatBitsToUint(s.uv2_ids.w);
    return hit;
}

// The skeleton node of the void voxel just off the surface, on the side the ray came from;
// -1 when there is none.
int guide_node(vec3 position, vec3 side_normal) {
    if ((params.image.w & RENDER_GUIDE) == 0u) return -1;
    float voxel = params.guide_origin.w;
    vec3 p = position + 0.5f * voxel * side_normal;
    ivec3 v = ivec3(floor((p - params.guide_origin.xyz) / voxel));
    if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, ivec3(params.guide_dims.xyz)))) return -1;
    return node_grid[uint(v.x) + params.guide_dims.x * (uint(v.y) + params.guide_dims.y * uint(v.z))];
}

// A ray origin off the surface on the side of `side`, far enough to escape self-intersection.
vec3 offset_origin(vec3 p, vec3 geometric_normal, vec3 side) {
    float scale = 1e-4f * max(1.0f, max3(abs(p)));
    return p + (dot(side, geometric_normal) >= 0.0f ? scale : -scale) * geometric_normal;
}
