#include "host/upload.h"

#include <algorithm>

namespace vkskel {
namespace {

// Every image as one R8G8B8A8_UNORM uniform texel buffer (lavapipe has no descriptor
// indexing, so no array of images); the device's maxTexelBufferElements bounds it
// (checked by upload_scene). The buffer is at least 16 bytes: 4 texels when there is no image.
vk::raii::BufferView make_rgba8_view(const Device& device, const Buffer& texels) {
    return vk::raii::BufferView(
        device.device(),
        {{}, texels.handle(), vk::Format::eR8G8B8A8Unorm, 0, texels.size() / 4 * 4});
}

}  // namespace

SceneBuffers upload_scene(const Device& device, const GpuScene& gpu, const Bvh& bvh,
                          const Guide* guide) {
    check_texel_capacity(gpu, device.limits().maxTexelBufferElements, device.info().name);
    SceneBuffers buffers;
    buffers.bvh_nodes = make_buffer(device, bvh.nodes);
    buffers.bvh_triangles = make_buffer(device, bvh.triangles);
    buffers.bvh_node_texels = make_uint4_view(device, buffers.bvh_nodes);
    buffers.bvh_triangle_texels = make_uint4_view(device, buffers.bvh_triangles);
    buffers.shading = make_buffer(device, gpu.shading);
    buffers.materials = make_buffer(device, gpu.materials);
    buffers.lights = make_buffer(device, gpu.lights);
    buffers.shading_texels = make_uint4_view(device, buffers.shading);
    buffers.material_texels = make_uint4_view(device, buffers.materials);
    buffers.light_texels = make_uint4_view(device, buffers.lights);
    if (guide)
        check_node_grid_capacity(*guide, device.limits().maxTexelBufferElements,
                                 device.info().name);
    buffers.node_grid = make_buffer(device, guide ? guide->node_grid : std::vector<int32_t>{});
    buffers.importance = make_buffer(device, guide ? guide->importance : std::vector<glm::vec4>{});
    buffers.node_grid_texels = make_uint_view(device, buffers.node_grid);
    buffers.importance_texels = make_uint4_view(device, buffers.importance);
    buffers.textured = !gpu.texture_slots.empty();
    buffers.alpha_tested = std::any_of(bvh.triangles.begin(), bvh.triangles.end(), [](const auto& t) {
        return (glm::floatBitsToUint(t.v0.w) & shared::BVH_TRIANGLE_ALPHA) != 0u;
    });
    for (const shared::Light& light : gpu.lights) {
        const bool triangle = light.info.x == shared::LIGHT_TRIANGLE;
        buffers.triangle_lights |= triangle;
        buffers.punctual_lights |= !triangle;
    }
    buffers.transmissive = std::any_of(gpu.materials.begin(), gpu.materials.end(),
                                       [](const auto& m) { return m.transmission.x > 0.0f; });
    buffers.texture_slots = make_buffer(device, gpu.texture_slots);
    buffers.texels = make_buffer(device, gpu.texels);
    buffers.texel_view = make_rgba8_view(device, buffers.texels);
    buffers.texturing = make_buffer(device, gpu.texturing);
    buffers.texture_slot_texels = make_uint4_view(device, buffers.texture_slots);
    buffers.texturing_texels = make_uint4_view(device, buffers.texturing);
    return buffers;
}

}  // namespace vkskel
