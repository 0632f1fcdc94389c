#pragma once
// The scene in the form the kernels read: materials with their texture slots, every image in
// one RGBA8 texel array, per-triangle shading (and texturing) data in BVH order, and the lights
// (emissive triangles, then punctual lights) with power-proportional choice probabilities.
// Pure CPU work.
#include <cstdint>
#include <string>
#include <vector>

#include "host/bvh.h"
#include "host/scene.h"
#include "shared/scene_types.h"

namespace vkskel {

struct GpuScene {
    std::vector<shared::Material> materials;
    std::vector<shared::TriangleShading> shading;      // BVH triangle order
    std::vector<shared::TriangleTexturing> texturing;  // BVH order; empty when no material needs it
    std::vector<shared::Light> lights;                 // p1.w = choice probability, p2.w = CDF
    std::vector<shared::TextureSlot> texture_slots;    // one per (material, textureInfo)
    std::vector<uint8_t> texels;                       // RGBA8, every image a slot refers to

    uint64_t texel_count() const { return texels.size() / 4; }
};

GpuScene build_gpu_scene(const Scene& scene, const Bvh& bvh);

// Flags the BVH triangles whose material is alpha MASK or BLEND and may not be opaque
// (BVH_TRIANGLE_ALPHA in v0.w), so that traversal asks the alpha test about them only.
void mark_alpha_triangles(const Scene& scene, Bvh& bvh);

// Throws Error when the scene's texels exceed the device's maxTexelBufferElements (they are
// read through one texel buffer).
void check_texel_capacity(const GpuScene& gpu, uint64_t max_texels, const std::string& device);

}  // namespace vkskel
