#include "host/upload.h"

namespace vkskel {

SceneBuffers upload_scene(const Device& device, const GpuScene& gpu, const Bvh& bvh) {
    SceneBuffers buffers;
    buffers.bvh_nodes = make_buffer(device, bvh.nodes);
    buffers.bvh_triangles = make_buffer(device, bvh.triangles);
    buffers.shading = make_buffer(device, gpu.shading);
    buffers.materials = make_buffer(device, gpu.materials);
    buffers.lights = make_buffer(device, gpu.lights);
    return buffers;
}

}  // namespace vkskel
