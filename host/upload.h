#pragma once
// The upload of the GPU scene and the BVH into device buffers.
#include "host/buffer.h"
#include "host/gpu_scene.h"

namespace vkskel {

struct SceneBuffers {
    Buffer bvh_nodes, bvh_triangles, shading, materials, lights;
};

SceneBuffers upload_scene(const Device& device, const GpuScene& gpu, const Bvh& bvh);

}  // namespace vkskel
