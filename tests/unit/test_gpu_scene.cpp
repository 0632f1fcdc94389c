// The scene as the kernels read it: light choice in proportion to power, its CDF, and the
// per-triangle links from shading data to materials and lights, in BVH order.
#include <gtest/gtest.h>

#include "host/gpu_scene.h"

namespace vkskel {
namespace {

// Two emissive triangles (areas 0.5 and 2, radiance 1 and 3, the second two-sided) and one
// plain triangle.
Scene two_lights() {
    Scene scene;
    Material grey, dim, bright;
    dim.emission = glm::vec3(1.0f);
    bright.emission = glm::vec3(3.0f);
    bright.double_sided = true;
    scene.materials = {grey, dim, bright};
    auto add = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
        scene.positions.insert(scene.positions.end(), {a, b, c});
        scene.normals.insert(scene.normals.end(), 3, glm::vec3(0, 0, 1));
        scene.uvs.insert(scene.uvs.end(), 3, glm::vec2(0.0f));
        scene.material_ids.push_back(material);
    };
    add({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1);
    add({0, 0, 1}, {2, 0, 1}, {0, 2, 1}, 2);
    add({0, 0, 2}, {1, 0, 2}, {0, 1, 2}, 0);
    return scene;
}

TEST(GpuScene, LightChoiceFollowsPower) {
    Scene scene = two_lights();
    Bvh bvh = build_bvh(scene.positions);
    GpuScene gpu = build_gpu_scene(scene, bvh);
    ASSERT_EQ(gpu.lights.size(), 2u);
    // Power: area x luminance x pi (x 2 when two-sided): 0.5 x 1 and 2 x 3 x 2.
    double dim = 0.5, bright = 12.0;
    for (const auto& light : gpu.lights) {
        bool is_bright = light.radiance.x > 2.0f;
        EXPECT_NEAR(light.p1.w, (is_bright ? bright : dim) / (dim + bright), 1e-6);
        EXPECT_NEAR(light.p0.w, is_bright ? 2.0f : 0.5f, 1e-6);
    }
    EXPECT_NEAR(gpu.lights[0].radiance.w, gpu.lights[0].p1.w, 1e-6);
    EXPECT_EQ(gpu.lights[1].radiance.w, 1.0f);
}

TEST(GpuScene, ShadingLinksMaterialsAndLightsInBvhOrder) {
    Scene scene = two_lights();
    Bvh bvh = build_bvh(scene.positions);
    GpuScene gpu = build_gpu_scene(scene, bvh);
    ASSERT_EQ(gpu.shading.size(), 3u);
    for (uint32_t i = 0; i < 3; ++i) {
        uint32_t original = bvh.triangle_order[i];
        uint32_t material = glm::floatBitsToUint(gpu.shading[i].uv2_ids.z);
        uint32_t light = glm::floatBitsToUint(gpu.shading[i].uv2_ids.w);
        EXPECT_EQ(material, scene.material_ids[original]);
        EXPECT_EQ(light == shared::INVALID_INDEX, material == 0u);
        if (light != shared::INVALID_INDEX) {
            glm::vec3 p0 = gpu.lights[light].p0;
            EXPECT_EQ(p0, scene.positions[3 * original]);
        }
    }
}

}  // namespace
}  // namespace vkskel
