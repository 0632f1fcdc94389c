// The scene as the kernels read it: light choice in proportion to power (emissive triangles,
// textured ones by their image's mean, and punctual lights), its CDF, the per-triangle links
// from shading data to materials and lights in BVH order, texture slots and texels, material
// flags, the texturing array, alpha flags on BVH triangles, the texel capacity check.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "host/error.h"
#include "host/gpu_scene.h"
#include "host/light_power.h"
#include "shared/bvh.h"
#include "shared/texture.h"

namespace vkskel {
namespace {

constexpr double PI = std::numbers::pi;

void add_triangle(Scene& scene, glm::vec3 a, glm::vec3 b, glm::vec3 c, uint32_t material) {
    scene.positions.insert(scene.positions.end(), {a, b, c});
    scene.normals.insert(scene.normals.end(), 3, glm::vec3(0, 0, 1));
    scene.uvs.insert(scene.uvs.end(),
                     {glm::vec2(0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)});
    scene.material_ids.push_back(material);
}

// Two emissive triangles (areas 0.5 and 2, radiance 1 and 3, the second two-sided) and one
// plain triangle.
Scene two_lights() {
    Scene scene;
    Material grey, dim, bright;
    dim.emission = glm::vec3(1.0f);
    bright.emission = glm::vec3(3.0f);
    bright.double_sided = true;
    scene.materials = {grey, dim, bright};
    add_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1);
    add_triangle(scene, {0, 0, 1}, {2, 0, 1}, {0, 2, 1}, 2);
    add_triangle(scene, {0, 0, 2}, {1, 0, 2}, {0, 1, 2}, 0);
    return scene;
}

GpuScene gpu_of(const Scene& scene) {
    return build_gpu_scene(scene, build_bvh(scene.positions));
}

TEST(GpuScene, LightChoiceFollowsPower) {
    GpuScene gpu = gpu_of(two_lights());
    ASSERT_EQ(gpu.lights.size(), 2u);
    // Power: area x luminance x pi (x 2 when two-sided): 0.5 x 1 and 2 x 3 x 2.
    double dim = 0.5, bright = 12.0;
    for (const auto& light : gpu.lights) {
        bool is_bright = light.radiance.x > 2.0f;
        EXPECT_EQ(light.info.x, shared::LIGHT_TRIANGLE);
        EXPECT_NEAR(light.p1.w, (is_bright ? bright : dim) / (dim + bright), 1e-6);
        EXPECT_NEAR(light.p0.w, is_bright ? 2.0f : 0.5f, 1e-6);
        EXPECT_EQ(light.info.y & shared::MATERIAL_DOUBLE_SIDED,
                  is_bright ? shared::MATERIAL_DOUBLE_SIDED : 0u);
        EXPECT_EQ(light.info.w, is_bright ? 2u : 1u);
    }
    EXPECT_NEAR(gpu.lights[0].p2.w, gpu.lights[0].p1.w, 1e-6);
    EXPECT_EQ(gpu.lights[1].p2.w, 1.0f);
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
            EXPECT_EQ(glm::vec3(gpu.lights[light].p0), scene.positions[3 * original]);
            EXPECT_EQ(gpu.lights[light].info.z, i);  // the light knows its BVH triangle
        }
    }
}

// A point, a spot and a directional light beside the two emitters: each chosen in proportion
// to its power (4 pi I; 2 pi I times the cone's cosine integral; E pi r^2 of the bounding
// sphere), with the fields the kernels read.
TEST(GpuScene, PunctualLightsJoinTheChoice) {
    Scene scene = two_lights();
    PunctualLight point, spot, sun;
    point.position = {1, 2, 3};
    point.intensity = 2.0f;
    point.color = {1.0f, 0.5f, 0.25f};
    spot.type = PunctualType::Spot;
    spot.direction = {0, -2, 0};
    spot.intensity = 3.0f;
    spot.inner_cone = 0.2f;
    spot.outer_cone = 0.6f;
    sun.type = PunctualType::Directional;
    sun.direction = {0, 0, -1};
    sun.intensity = 5.0f;
    scene.lights = {point, spot, sun};
    GpuScene gpu = gpu_of(scene);
    ASSERT_EQ(gpu.lights.size(), 5u);
    double co = std::cos(0.6), ci = std::cos(0.2);
    double radius = 0.5 * std::sqrt(2.0 * 2.0 + 2.0 * 2.0 + 2.0 * 2.0);  // bounds [0, 2]^3
    double powers[5] = {0.5 * PI, 12.0 * PI, 4 * PI * 2.0 * luminance_of(point.color),
                        2 * PI * 3.0 * (1.0 - ci + (ci - co) / 3.0), PI * radius * radius * 5.0};
    double total = 0;
    for (double p : powers) total += p;
    const shared::Light& p = gpu.lights[2];
    const shared::Light& s = gpu.lights[3];
    const shared::Light& d = gpu.lights[4];
    EXPECT_EQ(p.info.x, shared::LIGHT_POINT);
    EXPECT_EQ(s.info.x, shared::LIGHT_SPOT);
    EXPECT_EQ(d.info.x, shared::LIGHT_DIRECTIONAL);
    EXPECT_NEAR(p.p1.w, powers[2] / total, 1e-6);
    EXPECT_NEAR(s.p1.w, powers[3] / total, 1e-6);
    EXPECT_NEAR(d.p1.w, powers[4] / total, 1e-6);
    EXPECT_EQ(glm::vec3(p.p0), point.position);
    EXPECT_EQ(glm::vec3(p.radiance), glm::vec3(2.0f, 1.0f, 0.5f));
    EXPECT_EQ(glm::vec3(s.p1), glm::vec3(0, -1, 0));  // unit
    // Cone: clamp(cos scale + offset)^2 is 0 at the outer and 1 at the inner angle.
    EXPECT_NEAR(std::cos(0.6f) * s.p2.x + s.p2.y, 0.0f, 1e-5);
    EXPECT_NEAR(std::cos(0.2f) * s.p2.x + s.p2.y, 1.0f, 1e-5);
    EXPECT_EQ(glm::vec3(d.p1), glm::vec3(0, 0, -1));
    EXPECT_EQ(d.info.z, shared::INVALID_INDEX);
    EXPECT_EQ(gpu.lights.back().p2.w, 1.0f);
    EXPECT_NEAR(gpu.lights[3].p2.w, (powers[0] + powers[1] + powers[2] + powers[3]) / total, 1e-6);
}

// The spot's power integral, against the closed form and, for a cone spread below the
// extension's 0.001 minimum, against numerical integration of the clamped attenuation.
TEST(GpuScene, SpotPowerIntegratesItsAttenuation) {
    EXPECT_NEAR(spot_cosine_integral(0.0f, float(PI / 2)), 1.0 / 3.0, 1e-6);
    for (auto [inner, outer] :
         {std::pair{0.2f, 0.6f}, std::pair{0.3f, 0.30001f}, std::pair{0.0f, 0.01f}}) {
        glm::vec2 cone = spot_cone(inner, outer);
        double sum = 0;
        const int n = 2000000;
        for (int i = 0; i < n; ++i) {
            double c = -1.0 + 2.0 * (i + 0.5) / n;
            double a = std::clamp(c * cone.x + cone.y, 0.0, 1.0);
            sum += a * a * 2.0 / n;
        }
        EXPECT_NEAR(spot_cosine_integral(inner, outer), sum, 1e-3 * sum + 1e-12)
            << inner << " " << outer;
    }
}

TEST(GpuScene, OnlyPunctualLights) {
    Scene scene;
    scene.materials = {Material{}};
    add_triangle(scene, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 0);
    PunctualLight point;
    scene.lights = {point};
    GpuScene gpu = gpu_of(scene);
    ASSERT_EQ(gpu.lights.size(), 1u);
    EXPECT_EQ(gpu.lights[0].p1.w, 1.0f);
    EXPECT_EQ(gpu.lights[0].p2.w, 1.0f);
}

// A 2 x 1 image: black and white (sRGB), alpha 255 and 0.
TextureImage black_white() {
    TextureImage image;
    image.width = 2;
    image.height = 1;
    image.rgba = {0, 0, 0, 255, 255, 255, 255, 0};
    return image;
}

TEST(GpuScene, TexturedEmitterPowerUsesTheImageMean) {
    Scene scene = two_lights();
    scene.images = {black_white()};
    scene.materials[1].emissive_texture.image = 0;  // mean linear colour 0.5
    GpuScene gpu = gpu_of(scene);
    double dim = 0.5 * 0.5, bright = 12.0;
    for (const auto& light : gpu.lights)
        EXPECT_NEAR(light.p1.w, (light.radiance.x > 2.0f ? bright : dim) / (dim + bright), 1e-6);
}

TEST(GpuScene, TextureSlotsPerTextureInfo) {
    Scene scene = two_lights();
    TextureImage big;
    big.width = 3;
    big.height = 2;
    big.rgba.assign(3 * 2 * 4, 9);
    scene.images = {black_white(), big};
    Material& m = scene.materials[0];
    m.base_color_texture.image = 1;
    m.base_color_texture.sampler = {Wrap::MirroredRepeat, Wrap::ClampToEdge, true};
    m.base_color_texture.transform =
        glm::mat3(glm::vec3(2, 0, 0), glm::vec3(0, 3, 0), glm::vec3(0.5f, 0.25f, 1));
    m.metallic_roughness_texture.image = 0;
    m.emissive_texture.image = 1;
    m.emissive_texture.texcoord = 1;
    m.normal_texture.image = 0;
    m.transmission_texture.image = 0;
    GpuScene gpu = gpu_of(scene);
    const shared::Material& g = gpu.materials[0];
    ASSERT_EQ(gpu.texture_slots.size(), 5u);
    EXPECT_EQ(g.textures, glm::uvec4(0, 1, 2, 3));
    EXPECT_EQ(g.textures2.x, 4u);
    EXPECT_EQ(gpu.materials[1].textures, glm::uvec4(shared::INVALID_INDEX));
    // Each image copied once, in the order the slots first need them.
    EXPECT_EQ(gpu.texel_count(), 6u + 2u);
    EXPECT_EQ(gpu.texture_slots[0].image,
              glm::uvec4(0, 3, 2, 2u | (1u << 2) | shared::TEXTURE_NEAREST | shared::TEXTURE_SRGB));
    EXPECT_EQ(gpu.texture_slots[1].image, glm::uvec4(6, 2, 1, 0u));
    EXPECT_EQ(gpu.texture_slots[2].image,
              glm::uvec4(0, 3, 2, shared::TEXTURE_SRGB | shared::TEXTURE_TEXCOORD1));
    EXPECT_EQ(gpu.texture_slots[3].image.w, 0u);
    EXPECT_EQ(gpu.texels[6 * 4 + 4], 255);
    // The transform's rows: u' = 2u + 0.5, v' = 3v + 0.25.
    EXPECT_EQ(gpu.texture_slots[0].transform_u, glm::vec4(2, 0, 0.5f, 0));
    EXPECT_EQ(gpu.texture_slots[0].transform_v, glm::vec4(0, 3, 0.25f, 0));
    EXPECT_NE(glm::floatBitsToUint(g.params.w) & shared::MATERIAL_TEXCOORD1, 0u);
}

TEST(GpuScene, MaterialFields) {
    Scene scene = two_lights();
    Material& m = scene.materials[0];
    m.alpha_mode = AlphaMode::Mask;
    m.alpha_cutoff = 0.3f;
    m.alpha = 0.7f;
    m.normal_scale = 0.5f;
    m.transmission = 0.8f;
    m.attenuation_color = glm::vec3(0.5f, 1.0f, 1.0f);
    m.attenuation_distance = 2.0f;
    scene.materials[1].alpha_mode = AlphaMode::Blend;
    scene.materials[2].thickness = 1.0f;
    scene.materials[2].transmission = 1.0f;
    GpuScene gpu = gpu_of(scene);
    const shared::Material& g = gpu.materials[0];
    uint32_t flags = glm::floatBitsToUint(g.params.w);
    EXPECT_EQ(flags, shared::MATERIAL_ALPHA_MASK | shared::MATERIAL_THIN_WALLED);
    EXPECT_EQ(glm::floatBitsToUint(gpu.materials[1].params.w), shared::MATERIAL_ALPHA_BLEND);
    EXPECT_EQ(glm::floatBitsToUint(gpu.materials[2].params.w), shared::MATERIAL_DOUBLE_SIDED);
    EXPECT_FLOAT_EQ(g.base_color.w, 0.7f);
    EXPECT_FLOAT_EQ(g.transmission.x, 0.8f);
    EXPECT_FLOAT_EQ(g.transmission.y, 0.3f);
    EXPECT_FLOAT_EQ(g.emission.w, 0.5f);
    EXPECT_NEAR(g.attenuation.x, std::log(2.0) / 2.0, 1e-6);
    EXPECT_EQ(g.attenuation.y, 0.0f);
}

// The texturing array exists only when a material needs tangents or TEXCOORD_1, in BVH order.
TEST(GpuScene, TexturingOnlyWhenNeeded) {
    Scene scene = two_lights();
    EXPECT_TRUE(gpu_of(scene).texturing.empty());
    scene.images = {black_white()};
    scene.materials[0].normal_texture.image = 0;
    for (size_t v = 0; v < scene.positions.size(); ++v) {
        scene.tangents.push_back(glm::vec4(0, 1, 0, v % 2 ? -1.0f : 1.0f) * float(v + 1));
        scene.uvs1.push_back(glm::vec2(float(v), 0.5f));
    }
    Bvh bvh = build_bvh(scene.positions);
    GpuScene gpu = build_gpu_scene(scene, bvh);
    ASSERT_EQ(gpu.texturing.size(), 3u);
    for (uint32_t i = 0; i < 3; ++i) {
        uint32_t t = bvh.triangle_order[i];
        EXPECT_EQ(gpu.texturing[i].t1, scene.tangents[3 * t + 1]);
        EXPECT_EQ(gpu.texturing[i].uv1_2, glm::vec4(scene.uvs1[3 * t + 2], 0, 0));
    }
}

// MASK and BLEND triangles that may let rays through are flagged; opaque ones never.
TEST(GpuScene, AlphaFlagsOnBvhTriangles) {
    Scene scene;
    scene.images = {black_white()};
    Material opaque, mask_solid, mask_cut, blend_solid, blend_textured, opaque_textured, mask_above;
    mask_solid.alpha_mode = AlphaMode::Mask;  // alpha 1 >= 0.5
    mask_above.alpha_mode = AlphaMode::Mask;  // 0.7 >= 0.5: opaque too, though below 1
    mask_above.alpha = 0.7f;
    mask_cut.alpha_mode = AlphaMode::Mask;
    mask_cut.alpha = 0.4f;
    blend_solid.alpha_mode = AlphaMode::Blend;
    blend_textured.alpha_mode = AlphaMode::Blend;
    blend_textured.base_color_texture.image = 0;  // a texel with alpha 0
    opaque_textured.base_color_texture.image = 0;
    scene.materials = {opaque,         mask_solid,      mask_cut,  blend_solid,
                       blend_textured, opaque_textured, mask_above};
    for (uint32_t m = 0; m < scene.materials.size(); ++m)
        add_triangle(scene, {0, 0, float(m)}, {1, 0, float(m)}, {0, 1, float(m)}, m);
    Bvh bvh = build_bvh(scene.positions);
    mark_alpha_triangles(scene, bvh);
    for (uint32_t i = 0; i < bvh.triangles.size(); ++i) {
        uint32_t material = scene.material_ids[bvh.triangle_order[i]];
        bool expected = material == 2 || material == 4;
        EXPECT_EQ(glm::floatBitsToUint(bvh.triangles[i].v0.w),
                  expected ? shared::BVH_TRIANGLE_ALPHA : 0u)
            << "material " << material;
    }
}

TEST(GpuScene, TexelCapacity) {
    Scene scene = two_lights();
    scene.images = {black_white()};
    scene.materials[0].base_color_texture.image = 0;
    GpuScene gpu = gpu_of(scene);
    EXPECT_NO_THROW(check_texel_capacity(gpu, 2, "dev"));
    try {
        check_texel_capacity(gpu, 1, "dev");
        FAIL() << "no error";
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("2 texels"), std::string::npos) << what;
        EXPECT_NE(what.find("maxTexelBufferElements 1"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos);
    }
}

TEST(GpuScene, BadImageReferenceIsAnError) {
    Scene scene = two_lights();
    scene.materials[0].base_color_texture.image = 3;
    EXPECT_THROW(gpu_of(scene), Error);
}

}  // namespace
}  // namespace vkskel
