// Declarations every wavefront kernel shares: the descriptor set of shared/wavefront.h, the push
// constants, queue pushes, the alpha test of traversal, and the reconstruction of a surface hit
// (uv sets, normal map).

#define BVH_TEXEL_BUFFERS
#define BVH_ALPHA
// Set by the host per scene and render (kernel_constants in host/wavefront.cpp): false folds the
// code of the feature away at pipeline creation. lavapipe runs both sides of every branch under
// a mask, so code that no lane takes still costs there unless it is folded.
layout(constant_id = 0) const bool SCENE_ALPHA_TESTED = true;
layout(constant_id = 1) const bool SCENE_TEXTURED = true;
layout(constant_id = 2) const bool RENDER_GUIDED = true;  // the skeleton lobes (RENDER_GUIDE)
layout(constant_id = 3) const bool SCENE_TRIANGLE_LIGHTS = true;
layout(constant_id = 4) const bool SCENE_PUNCTUAL_LIGHTS = true;
layout(constant_id = 5) const bool SCENE_TRANSMISSIVE = true;
#define TRANSMISSION_ENABLED SCENE_TRANSMISSIVE
#define TEXTURES_ENABLED SCENE_TEXTURED
#include "shared/bvh.h"
#include "shared/direction.h"
#include "shared/rng.h"
#include "shared/sampling.h"
#include "shared/scene_types.h"
#include "shared/wavefront.h"

layout(local_size_x = WORKGROUP_SIZE) in;

layout(push_constant) uniform Push { WavefrontPush pc; };

layout(std140, binding = BINDING_PARAMS) uniform ParamsBuffer { RenderParams params; };
layout(binding = BINDING_SHADING) uniform usamplerBuffer shading_texels;
layout(binding = BINDING_MATERIALS) uniform usamplerBuffer material_texels;
layout(binding = BINDING_LIGHTS) uniform usamplerBuffer light_texels;
layout(std430, binding = BINDING_PATHS) buffer PathBuffer { PathState paths[]; };
layout(binding = BINDING_PATH_TEXELS) uniform usamplerBuffer path_texels;
layout(std430, binding = BINDING_QUEUES) coherent buffer QueueBuffer { Queues queues; };
// The queues and the film are written through storage buffers and read through texel views of
// the same bytes.
layout(std430, binding = BINDING_RAY_QUEUE) buffer RayQueue { uint ray_queue[]; };
layout(binding = BINDING_RAY_QUEUE_TEXELS) uniform usamplerBuffer ray_queue_texels;
layout(std430, binding = BINDING_MATERIAL_QUEUE) buffer MaterialQueue { uint material_queue[]; };
layout(binding = BINDING_MATERIAL_QUEUE_TEXELS) uniform usamplerBuffer material_queue_texels;
layout(std430, binding = BINDING_SHADOW_QUEUE) buffer ShadowQueue { ShadowRay shadow_queue[]; };
layout(binding = BINDING_SHADOW_TEXELS) uniform usamplerBuffer shadow_texels;
layout(std430, binding = BINDING_EMITTER_QUEUE) buffer EmitterQueue { uint emitter_queue[]; };
layout(binding = BINDING_EMITTER_QUEUE_TEXELS) uniform usamplerBuffer emitter_queue_texels;
layout(std430, binding = BINDING_FILM) buffer FilmBuffer { FilmPixel film[]; };
layout(binding = BINDING_FILM_TEXELS) uniform usamplerBuffer film_texels;
layout(binding = BINDING_NODE_GRID) uniform usamplerBuffer node_grid_texels;  // R32_UINT
layout(binding = BINDING_IMPORTANCE) uniform usamplerBuffer importance_texels;
layout(binding = BINDING_TEXTURE_SLOTS) uniform usamplerBuffer texture_slot_texels;
layout(binding = BINDING_TEXELS) uniform samplerBuffer texture_texels;
layout(binding = BINDING_TEXTURING) uniform usamplerBuffer texturing_texels;

// The scene's read-only arrays and the path state, a 16-byte texel per vec4 member (the
// *_TEXELS constants of shared/scene_types.h and shared/wavefront.h, asserted against sizeof).
vec4 texel_vec4(usamplerBuffer texels, uint i) { return uintBitsToFloat(texelFetch(texels, int(i))); }

TriangleShading load_shading(uint triangle) {
    uint first = TRIANGLE_SHADING_TEXELS * triangle;
    TriangleShading s;
    s.n0 = texel_vec4(shading_texels, first);
    s.n1 = texel_vec4(shading_texels, first + 1u);
    s.n2 = texel_vec4(shading_texels, first + 2u);
    s.uv01 = texel_vec4(shading_texels, first + 3u);
    s.uv2_ids = texel_vec4(shading_texels, first + 4u);
    return s;
}
// A triangle's TEXCOORD_0 at its vertices 0 and 1 (xy, zw), and at vertex 2 with its ids.
vec4 shading_uv01(uint triangle) {
    return texel_vec4(shading_texels, TRIANGLE_SHADING_TEXELS * triangle + 3u);
}
vec4 shading_uv2_ids(uint triangle) {
    return texel_vec4(shading_texels, TRIANGLE_SHADING_TEXELS * triangle + 4u);
}

Material load_material(uint index) {
    uint first = MATERIAL_TEXELS * index;
    Material m;
    m.base_color = texel_vec4(material_texels, first);
    m.emission = texel_vec4(material_texels, first + 1u);
    m.specular = texel_vec4(material_texels, first + 2u);
    m.params = texel_vec4(material_texels, first + 3u);
    m.transmission = texel_vec4(material_texels, first + 4u);
    m.attenuation = texel_vec4(material_texels, first + 5u);
    m.textures = texelFetch(material_texels, int(first + 6u));
    m.textures2 = texelFetch(material_texels, int(first + 7u));
    return m;
}

Light load_light(uint index) {
    uint first = LIGHT_TEXELS * index;
    Light l;
    l.p0 = texel_vec4(light_texels, first);
    l.p1 = texel_vec4(light_texels, first + 1u);
    l.p2 = texel_vec4(light_texels, first + 2u);
    l.radiance = texel_vec4(light_texels, first + 3u);
    l.info = texelFetch(light_texels, int(first + 4u));
    return l;
}
// The cumulative choice probability up to and including a light (its p2.w).
float light_cdf(uint index) { return texel_vec4(light_texels, LIGHT_TEXELS * index + 2u).w; }

TextureSlot load_texture_slot(uint index) {
    uint first = TEXTURE_SLOT_TEXELS * index;
    TextureSlot t;
    t.image = texelFetch(texture_slot_texels, int(first));
    t.transform_u = texel_vec4(texture_slot_texels, first + 1u);
    t.transform_v = texel_vec4(texture_slot_texels, first + 2u);
    return t;
}

TriangleTexturing load_texturing(uint triangle) {
    uint first = TRIANGLE_TEXTURING_TEXELS * triangle;
    TriangleTexturing t;
    t.t0 = texel_vec4(texturing_texels, first);
    t.t1 = texel_vec4(texturing_texels, first + 1u);
    t.t2 = texel_vec4(texturing_texels, first + 2u);
    t.uv1_01 = texel_vec4(texturing_texels, first + 3u);
    t.uv1_2 = texel_vec4(texturing_texels, first + 4u);
    return t;
}

// A path's state as the kernels before this one left it, through the texel view of the paths
// buffer (the kernels write it through the storage buffer; each dispatch's barrier makes the
// writes visible to the next one's reads).
PathState load_path(uint path) {
    uint first = PATH_STATE_TEXELS * path;
    PathState p;
    p.origin = texel_vec4(path_texels, first);
    p.direction = texel_vec4(path_texels, first + 1u);
    p.throughput = texel_vec4(path_texels, first + 2u);
    p.radiance = texel_vec4(path_texels, first + 3u);
    p.hit = texel_vec4(path_texels, first + 4u);
    p.albedo = texel_vec4(path_texels, first + 5u);
    p.normal = texel_vec4(path_texels, first + 6u);
    return p;
}

// Adds to a path's radiance, reading it through the texel view (as load_path) where a `+=` on
// the storage buffer would load it lane by lane.
void add_radiance(uint path, vec3 radiance) {
    vec3 so_far = texel_vec4(path_texels, PATH_STATE_TEXELS * path + 3u).rgb;
    paths[path].radiance.rgb = so_far + radiance;
}

// A queued shadow ray, through the texel view of the shadow queue (as load_path).
ShadowRay load_shadow_ray(uint entry) {
    uint first = SHADOW_RAY_TEXELS * entry;
    ShadowRay r;
    r.origin = texel_vec4(shadow_texels, first);
    r.direction = texel_vec4(shadow_texels, first + 1u);
    r.contribution = texel_vec4(shadow_texels, first + 2u);
    return r;
}

#include "shared/texture.h"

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
void push_emitter(uint path) { emitter_queue[atomicAdd(queues.count[QUEUE_EMITTER], 1u)] = path; }

// The index of this invocation's entry in `queue`, or INVALID_INDEX past its snapshot.
uint queue_entry(uint queue) {
    uint i = gl_GlobalInvocationID.x;
    return i < queues.snapshot[queue] ? i : INVALID_INDEX;
}

// The path at `entry` of a path queue (ray, material or emitter), through its texel view.
uint queued_path(uint queue, uint entry) {
    if (queue == QUEUE_MATERIAL) return texelFetch(material_queue_texels, int(entry)).x;
    if (queue == QUEUE_EMITTER) return texelFetch(emitter_queue_texels, int(entry)).x;
    return texelFetch(ray_queue_texels, int(entry)).x;
}

BvhRay make_ray(vec3 origin, vec3 direction, float tmax) {
    BvhRay ray;
    ray.origin = origin;
    ray.tmin = 0.0f;
    ray.direction = direction;
    ray.tmax = tmax;
    return ray;
}

// ---- Texture coordinates ----------------------------------------------------------------------

// Barycentric interpolation, (u, v) weighting vertices 1 and 2 (as bvh.h reports hits).
vec2 interpolate2(vec2 a, vec2 b, vec2 c, vec2 uv) { return (1.0f - uv.x - uv.y) * a + uv.x * b + uv.y * c; }
vec4 interpolate4(vec4 a, vec4 b, vec4 c, vec2 uv) { return (1.0f - uv.x - uv.y) * a + uv.x * b + uv.y * c; }

vec2 triangle_uv0(uint triangle, vec2 b) {
    vec4 uv01 = shading_uv01(triangle);
    return interpolate2(uv01.xy, uv01.zw, shading_uv2_ids(triangle).xy, b);
}

// TEXCOORD_1, for materials with MATERIAL_TEXCOORD1 (the array is a placeholder otherwise).
vec2 triangle_uv1(uint triangle, vec2 b) {
    uint first = TRIANGLE_TEXTURING_TEXELS * triangle;
    vec4 uv1_01 = texel_vec4(texturing_texels, first + 3u);
    vec4 uv1_2 = texel_vec4(texturing_texels, first + 4u);
    return interpolate2(uv1_01.xy, uv1_01.zw, uv1_2.xy, b);
}

uint material_flags(Material m) { return floatBitsToUint(m.params.w); }

vec2 material_uv1(Material m, uint triangle, vec2 b) {
    bool reads_uv1 = SCENE_TEXTURED && (material_flags(m) & MATERIAL_TEXCOORD1) != 0u;
    return reads_uv1 ? triangle_uv1(triangle, b) : vec2(0.0f);
}

// ---- Alpha in traversal -----------------------------------------------------------------------

// The ray being traced (its path's pixel, its kind), for the stochastic opacity of
// alpha-blended triangles; set by trace_closest and trace_occluded.
uint g_alpha_pixel = 0u;
uint g_alpha_kind = ALPHA_RAY_EXTENSION;

// bvh.h's alpha hook: MASK and BLEND at the hit's uv; BLEND's number is a hash of the ray's
// (pixel, sample, bounce, kind) and the triangle, so the decision is deterministic per ray.
bool bvh_alpha_accept(uint triangle, vec2 barycentrics) {
    if (!SCENE_ALPHA_TESTED) return true;
    Material m = load_material(floatBitsToUint(shading_uv2_ids(triangle).z));
    float alpha = material_alpha(m, triangle_uv0(triangle, barycentrics),
                                 material_uv1(m, triangle, barycentrics));
    uint dimension = DIM_ALPHA | (g_alpha_kind << ALPHA_KIND_SHIFT) | triangle;
    float u = rng_float(params.image.z, g_alpha_pixel, pc.sample_index, pc.bounce, dimension);
    return material_alpha_accepts(m, alpha, u);
}

// The closest hit along path `path`'s next ray: (t, bits(triangle), barycentrics), t = -1 for a
// miss.
vec4 trace_closest(uint path, vec3 origin, vec3 direction, float tmax) {
    g_alpha_pixel = path_pixel(path);
    g_alpha_kind = ALPHA_RAY_EXTENSION;
    BvhHit hit;
    if (!bvh_intersect_closest(make_ray(origin, direction, tmax), hit)) return vec4(-1.0f);
    return vec4(hit.t, uintBitsToFloat(hit.triangle), hit.barycentrics);
}

// Whether anything lies along a ray of path `path` (an ALPHA_RAY_* kind) before tmax (in units
// of `direction`).
bool trace_occluded(uint path, uint kind, vec3 origin, vec3 direction, float tmax) {
    g_alpha_pixel = path_pixel(path);
    g_alpha_kind = kind;
    return bvh_occluded(make_ray(origin, direction, tmax));
}

void triangle_positions(uint triangle, OUT(vec3) p0, OUT(vec3) p1, OUT(vec3) p2) {
    BvhTriangle t = BVH_TRIANGLE(triangle);
    p0 = t.v0.xyz;
    p1 = t.v1.xyz;
    p2 = t.v2.xyz;
}

// ---- Surface hits -----------------------------------------------------------------------------

// A surface hit rebuilt from the path's (t, triangle, barycentrics).
struct SurfaceHit {
    vec3 position;
    vec3 geometric_normal;  // unit, on the counter-clockwise (front) side
    bool front_face;        // the ray arrived on the front side
    uint triangle;
    vec2 barycentrics;
    uint material;
    uint light;             // emissive triangle index, or INVALID_INDEX
    vec2 uv0;               // TEXCOORD_0
    vec2 uv1;               // TEXCOORD_1 where the material reads it, else 0
};

// The interpolated normal, normal-mapped where the material has a normal texture; unit, on
// the side of the vertex normals. A mapped normal that would lie below the geometric surface
// (on the side the interpolated normal is flipped to) is not used.
vec3 shading_normal_of(uint triangle, vec2 b, Material m, vec2 uv0, vec2 uv1, vec3 ng) {
    TriangleShading s = load_shading(triangle);
    vec3 n = interpolate4(s.n0, s.n1, s.n2, b).xyz;
    n = dot(n, n) > 0.0f ? normalize(n) : ng;
    float side = dot(n, ng) < 0.0f ? -1.0f : 1.0f;
    if (!SCENE_TEXTURED || m.textures.w == INVALID_INDEX) return side * n;
    TriangleTexturing x = load_texturing(triangle);
    vec4 tangent = interpolate4(x.t0, x.t1, x.t2, b);
    vec3 texel = texture_sample(load_texture_slot(m.textures.w), uv0, uv1).rgb;
    vec3 mapped = normal_mapped(n, tangent, texel, m.emission.w);
    return side * (side * dot(mapped, ng) >= TEXTURE_MIN_NORMAL_COS ? mapped : n);
}

// The hit a path's closest-hit record describes, and (in m) the material of its triangle.
SurfaceHit surface_hit(PathState state, out Material m) {
    uint triangle = floatBitsToUint(state.hit.y);
    vec2 b = state.hit.zw;
    vec3 p0, p1, p2;
    triangle_positions(triangle, p0, p1, p2);
    SurfaceHit hit;
    hit.position = (1.0f - b.x - b.y) * p0 + b.x * p1 + b.y * p2;
    hit.geometric_normal = normalize(cross(p1 - p0, p2 - p0));
    hit.front_face = dot(state.direction.xyz, hit.geometric_normal) < 0.0f;
    vec4 ids = shading_uv2_ids(triangle);
    hit.material = floatBitsToUint(ids.z);
    hit.light = floatBitsToUint(ids.w);
    m = load_material(hit.material);
    hit.uv0 = triangle_uv0(triangle, b);
    hit.uv1 = material_uv1(m, triangle, b);
    hit.triangle = triangle;
    hit.barycentrics = b;
    return hit;
}

// The hit's shading normal (interpolated, normal-mapped), unit, on the side of its geometric
// normal; m is the hit's material. Only the kernels that shade pay for it.
vec3 shading_normal_at(SurfaceHit hit, Material m) {
    return shading_normal_of(hit.triangle, hit.barycentrics, m, hit.uv0, hit.uv1, hit.geometric_normal);
}

// The skeleton node of the first void voxel off the surface, on the side the ray came from; -1
// when there is none. The voxels a surface touches are solid, and the band they form reaches up
// to sqrt(3) voxels along the normal, so the lookup steps out by half a voxel up to two voxels.
int guide_node(vec3 position, vec3 side_normal) {
    if (params.guide_dims.x == 0u) return -1;  // no skeleton
    float voxel = params.guide_origin.w;
    for (int step = 1; step <= 4; ++step) {
        vec3 p = position + (0.5f * float(step) * voxel) * side_normal;
        ivec3 v = ivec3(floor((p - params.guide_origin.xyz) / voxel));
        if (any(lessThan(v, ivec3(0))) || any(greaterThanEqual(v, ivec3(params.guide_dims.xyz)))) return -1;
        uint voxel_index = uint(v.x) + params.guide_dims.x * (uint(v.y) + params.guide_dims.y * uint(v.z));
        int node = int(texelFetch(node_grid_texels, int(voxel_index)).x);
        if (node >= 0) return node;
    }
    return -1;
}

// Absorption inside a volume (KHR_materials_volume) along the segment that ends on its surface
// from inside, by Beer's law.
vec3 segment_transmittance(SurfaceHit hit, Material m, float distance) {
    if (hit.front_face || material_thin_walled(m)) return vec3(1.0f);
    return exp(-m.attenuation.rgb * distance);
}

// A ray origin off the surface on the side of `side`, far enough to escape self-intersection.
vec3 offset_origin(vec3 p, vec3 geometric_normal, vec3 side) {
    float scale = 1e-4f * max(1.0f, max3(abs(p)));
    return p + (dot(side, geometric_normal) >= 0.0f ? scale : -scale) * geometric_normal;
}
