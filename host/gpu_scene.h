#pragma once
// The scene in the form the kernels read: materials, per-triangle shading data in BVH order,
// emissive triangles with their power-proportional choice probabilities. Pure CPU work.
#include <vector>

#include "host/bvh.h"
#include "host/scene.h"
#include "shared/scene_types.h"

namespace vkskel {

struct GpuScene {
    std::vector<shared::Material> materials;
    std::vector<shared::TriangleShading> shading;  // BVH triangle order
    std::vector<shared::EmissiveTriangle> lights;  // p1.w = choice probability, radiance.w = CDF
};

GpuScene build_gpu_scene(const Scene& scene, const Bvh& bvh);

}  // namespace vkskel
