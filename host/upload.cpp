#include "host/upload.h"

namespace vkskel {

SceneBuffers upload_scene(const Device& device, const GpuScene& gpu, const Bvh& bvh,
                          const Guide* guide) {
    SceneBuffers buffers;
    buffers.bvh_nodes = make_buffer(device, bvh.nodes);
    buffers.bvh_triangles = make_buffer(device, bvh.triangles);
    buffers.bvh_node_texels = make_uint4_view(device, buffers.bvh_nodes);
    buffers.bvh_triangle_texels = make_uint4_view(device, buffers.bvh_triangles);
    buffers.shading = make_buffer(device, gpu.shading);
    buffers.materials = make_buffer(device, gpu.materials);
    buffers.lights = make_buffer(device, gpu.lights);
    buffers.node_grid = make_buffer(device, guide ? guide->node_grid : std::vector<int32_t>{});
    buffers.importance = make_buffer(device, guide ? guide->importance : std::vector<glm::vec4>{});
    return buffers;
}

}  // namespace vkskel
