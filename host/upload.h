#pragma once
// The upload of the GPU scene and the BVH into device buffers.
#include "host/buffer.h"
#include "host/gpu_scene.h"
#include "host/guide.h"

namespace vkskel {

struct SceneBuffers {
    Buffer bvh_nodes, bvh_triangles, shading, materials, lights;
    Buffer node_grid, importance;             // skeleton guidance (placeholders without it)
    Buffer texture_slots, texels, texturing;  // placeholders when the scene has none
    vk::raii::BufferView bvh_node_texels{nullptr}, bvh_triangle_texels{nullptr};
    // R32G32B32A32_UINT views of shading, materials, lights, the importance points, the texture
    // slots and the texturing (R32_UINT for the node grid), through which the kernels read them
    // (vector fetches on lavapipe, where storage buffers are read lane by lane).
    vk::raii::BufferView shading_texels{nullptr}, material_texels{nullptr}, light_texels{nullptr};
    vk::raii::BufferView node_grid_texels{nullptr}, importance_texels{nullptr};
    vk::raii::BufferView texture_slot_texels{nullptr}, texturing_texels{nullptr};
    vk::raii::BufferView texel_view{nullptr};  // R8G8B8A8_UNORM over `texels`
    // What the kernels need compiled in (specialization constants): the code of what a scene
    // lacks folds away, which lavapipe's SIMD code would otherwise execute masked.
    bool alpha_tested = false;     // some BVH triangle carries BVH_TRIANGLE_ALPHA
    bool textured = false;         // some material has a texture slot
    bool triangle_lights = false;  // some light is an emissive triangle
    bool punctual_lights = false;  // some light is a KHR_lights_punctual one
    bool transmissive = false;     // some material has a transmission factor > 0
};

// `guide` may be null (no skeleton guidance). Throws Error when the textures or the node grid do
// not fit the device's texel buffers.
SceneBuffers upload_scene(const Device& device, const GpuScene& gpu, const Bvh& bvh,
                          const Guide* guide);

}  // namespace vkskel
