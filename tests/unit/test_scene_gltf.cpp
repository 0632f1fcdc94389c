// The glTF loader: sample models, small scenes written here (JSON with data: URI buffers, or
// GLB), every bad-input case of issue 2 (one-line errors) and the warnings (one line each).
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <functional>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "host/scene_gltf.h"
#include "support/gltf_builder.h"

namespace vkskel {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace gltf_test;

// ---- Sample models ------------------------------------------------------------------------------

class Samples : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::is_directory(VKSKEL_SAMPLES_DIR))
            GTEST_SKIP() << "sample models not found at " << VKSKEL_SAMPLES_DIR;
    }
    Scene load_sample(const std::string& name) {
        return load_scene(std::string(VKSKEL_SAMPLES_DIR) + "/" + name, warnings.options());
    }
    Warnings warnings;
};

TEST_F(Samples, Triangle) {
    const Scene s = load_sample("Triangle.gltf");
    expect_consistent(s);
    ASSERT_EQ(s.triangle_count(), 1u);
    expect_near(s.bounds.min, {0, 0, 0});
    expect_near(s.bounds.max, {1, 1, 0});
    ASSERT_EQ(s.materials.size(), 1u);  // the default material
    EXPECT_EQ(s.materials[0].name, "default");
    EXPECT_FLOAT_EQ(s.materials[0].metallic, 1.0f);
    for (int v = 0; v < 3; ++v) expect_near(s.normals[size_t(v)], {0, 0, 1});
    EXPECT_EQ(warnings.lines.size(), 1u);
    EXPECT_EQ(warnings.count("no emissive material and no light"), 1u);
}

TEST_F(Samples, TriangleWithoutIndices) {
    const Scene s = load_sample("TriangleWithoutIndices.gltf");
    expect_consistent(s);
    ASSERT_EQ(s.triangle_count(), 1u);
    expect_near(s.positions[1], {1, 0, 0});
    expect_near(s.positions[2], {0, 1, 0});
    for (int v = 0; v < 3; ++v) expect_near(s.normals[size_t(v)], {0, 0, 1});  // flat
}

TEST_F(Samples, SimpleMeshesInstancesOneMeshTwice) {
    const Scene s = load_sample("SimpleMeshes.gltf");
    expect_consistent(s);
    ASSERT_EQ(s.triangle_count(), 2u);
    expect_near(s.bounds.min, {0, 0, 0});
    expect_near(s.bounds.max, {2, 1, 0});
    expect_near(s.positions[3], {1, 0, 0});  // the translated instance
    for (const glm::vec3& n : s.normals) expect_near(n, {0, 0, 1});
}

// Box and BoxInterleaved hold the same box: a parent matrix rotating -90 degrees about X.
void expect_box(const Scene& s) {
    expect_consistent(s);
    ASSERT_EQ(s.triangle_count(), 12u);
    expect_near(s.bounds.min, {-0.5f, -0.5f, -0.5f});
    expect_near(s.bounds.max, {0.5f, 0.5f, 0.5f});
    ASSERT_EQ(s.materials.size(), 1u);
    expect_near(s.materials[0].base_color, {0.8f, 0.0f, 0.0f});
    EXPECT_FLOAT_EQ(s.materials[0].metallic, 1.0f);
    for (size_t t = 0; t < s.triangle_count(); ++t) {
        const glm::vec3 g = winding_normal(s, t);
        const glm::vec3 centroid =
            (s.positions[3 * t] + s.positions[3 * t + 1] + s.positions[3 * t + 2]) / 3.0f;
        EXPECT_GT(glm::dot(g, centroid), 0.0f) << "triangle " << t << " faces inwards";
        for (int v = 0; v < 3; ++v) expect_near(s.normals[3 * t + size_t(v)], g, 1e-4f);
    }
}

TEST_F(Samples, Box) {
    expect_box(load_sample("Box.gltf"));
}

TEST_F(Samples, BoxInterleavedGlb) {
    expect_box(load_sample("BoxInterleaved.glb"));
}

TEST_F(Samples, CornellBox) {
    const Scene s = load_sample("CornellBox.glb");
    expect_consistent(s);
    EXPECT_EQ(s.triangle_count(), 36u);
    EXPECT_EQ(s.degenerate_triangles, 0u);
    expect_near(s.bounds.min, {-556.0f, 0.0f, -559.2f}, 0.01f);
    expect_near(s.bounds.max, {0.0f, 548.8f, 0.0f}, 0.01f);
    ASSERT_EQ(s.materials.size(), 5u);
    EXPECT_EQ(s.materials[0].name, "Emitter_Light_temp");
    expect_near(s.materials[0].emission, {100, 100, 100});
    EXPECT_TRUE(s.materials[0].double_sided);
    expect_near(s.materials[3].base_color, {0.5f, 0, 0});
    EXPECT_FLOAT_EQ(s.materials[3].roughness, 0.5f);
    EXPECT_FLOAT_EQ(s.materials[3].metallic, 0.0f);
    size_t emissive = 0;
    for (size_t t = 0; t < s.triangle_count(); ++t) {
        if (!s.materials[s.material_ids[t]].is_emissive()) continue;
        ++emissive;
        EXPECT_NEAR(s.positions[3 * t].y, 547.91f, 0.01f);
    }
    EXPECT_EQ(emissive, 2u);
    bool any_uv = false, any_uv1 = false;
    for (const glm::vec2& uv : s.uvs) any_uv |= uv != glm::vec2(0.0f);
    for (const glm::vec2& uv : s.uvs1) any_uv1 |= uv != glm::vec2(0.0f) && uv != glm::vec2(1.0f);
    EXPECT_TRUE(any_uv);
    EXPECT_TRUE(any_uv1);  // TEXCOORD_1 (bevy's lightmap uvs)
    EXPECT_NE(s.uvs1, s.uvs);
    EXPECT_TRUE(s.images.empty());
    EXPECT_TRUE(s.cameras.empty());
    EXPECT_TRUE(warnings.lines.empty()) << warnings.lines[0];
}

TEST_F(Samples, CubesPointLight) {
    const Scene s = load_sample("Cubes.glb");
    expect_consistent(s);
    EXPECT_EQ(s.triangle_count(), 36u);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].type, PunctualType::Point);
    EXPECT_NEAR(s.lights[0].intensity, 79.5775f, 1e-3f);
    expect_near(s.lights[0].position, {-0.516229f, 3.767189f, -0.831841f});
    EXPECT_TRUE(warnings.lines.empty());
}

// The uv of a point (x, y) in the frame of a TextureTransformTest quad ([-0.5, 0.5]^2, uv (0, 0)
// at the top left), and where the arrow's tip is in Arrow.png (the "not supported" marker).
glm::vec3 transform_test_uv(float x, float y) {
    return {x + 0.5f, 0.5f - y, 1.0f};
}
const glm::vec2 kArrowTip(0.5f + 0.2778175f, 0.5f + 0.2778175f);

// The uv that the material's base colour texture samples at the point (x, y) of its quad.
glm::vec2 sampled_uv(const Material& m, float x, float y) {
    return glm::vec2(m.base_color_texture.transform * transform_test_uv(x, y));
}

TEST_F(Samples, TextureTransformTestExternalImagesAndTransforms) {
    const Scene s = load_sample("TextureTransformTest/TextureTransformTest.gltf");
    expect_consistent(s);
    EXPECT_GT(s.triangle_count(), 0u);
    ASSERT_EQ(warnings.lines.size(), 1u);  // KHR_texture_transform is supported now
    EXPECT_EQ(warnings.count("no emissive material and no light"), 1u);
    ASSERT_EQ(s.images.size(), 5u);
    for (const TextureImage& image : s.images) {
        const uint32_t side = image.name == "UV.png" ? 256 : 128;
        EXPECT_EQ(image.width, side) << image.name;
        EXPECT_EQ(image.height, side) << image.name;
        EXPECT_EQ(image.rgba.size(), 4u * side * side) << image.name;
    }
    const auto material = [&s](const std::string& name) -> const Material& {
        for (const Material& m : s.materials)
            if (m.name == name) return m;
        throw std::runtime_error("no material " + name);
    };
    EXPECT_EQ(s.images[size_t(material("Rotation").base_color_texture.image)].name, "Arrow.png");
    EXPECT_EQ(material("Rotation").base_color_texture.sampler.wrap_s, Wrap::ClampToEdge);
    EXPECT_EQ(material("Correct").base_color_texture.sampler.wrap_s, Wrap::Repeat);
    const glm::vec2 offset_u = sampled_uv(material("Offset U"), -0.5f, 0.5f);
    EXPECT_NEAR(offset_u.x, 0.5f, 1e-6f);
    EXPECT_NEAR(offset_u.y, 0.0f, 1e-6f);
    // The model's own check: at its green marker each transformed quad shows the arrow's tip.
    const glm::vec2 rotation = sampled_uv(material("Rotation"), -0.0790482f, -0.5162675f);
    EXPECT_NEAR(rotation.x, kArrowTip.x, 1e-4f);
    EXPECT_NEAR(rotation.y, kArrowTip.y, 1e-4f);
    // ... and at its red marker (rotation the wrong way round) it does not.
    const glm::vec2 wrong_way = sampled_uv(material("Rotation"), 0.5162675f, 0.0790482f);
    EXPECT_GT(glm::distance(wrong_way, kArrowTip), 0.3f);
    const glm::vec2 scale = sampled_uv(material("Scale"), 0.0185450f, -0.0185450f);
    EXPECT_NEAR(scale.x, kArrowTip.x, 1e-4f);
    EXPECT_NEAR(scale.y, kArrowTip.y, 1e-4f);
    // The "All" marker is given to 2 decimals, about a third of its size.
    const glm::vec2 all = sampled_uv(material("All"), -0.07f, -0.25f);
    EXPECT_LT(glm::distance(all, kArrowTip), 0.04f);
}

TEST_F(Samples, TextureCoordinateTestGlbImage) {
    const Scene s = load_sample("TextureCoordinateTest.glb");
    expect_consistent(s);
    EXPECT_GT(s.triangle_count(), 0u);
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].width, 512u);
    EXPECT_EQ(s.images[0].height, 512u);
    EXPECT_EQ(s.images[0].rgba.size(), 512u * 512u * 4u);
    size_t textured = 0;
    for (const Material& m : s.materials) textured += m.base_color_texture.image == 0;
    EXPECT_EQ(textured, 4u);
    EXPECT_EQ(warnings.lines.size(), 1u);
    EXPECT_EQ(warnings.count("no emissive material and no light"), 1u);
}

TEST_F(Samples, BoxTexturedPalettePngInTheBinChunk) {
    const Scene s = load_sample("BoxTextured.glb");
    expect_consistent(s);
    EXPECT_EQ(s.triangle_count(), 12u);
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].width, 211u);  // not a power of two, indexed colour
    EXPECT_EQ(s.images[0].height, 211u);
    EXPECT_EQ(s.images[0].rgba.size(), 211u * 211u * 4u);
    const TextureRef& t = s.materials[0].base_color_texture;
    EXPECT_EQ(t.image, 0);
    EXPECT_EQ(t.texcoord, 0u);
    EXPECT_EQ(t.sampler.wrap_s, Wrap::Repeat);
    EXPECT_FALSE(t.sampler.nearest);
    EXPECT_EQ(warnings.lines.size(), 1u);
    EXPECT_EQ(warnings.count("no emissive material and no light"), 1u);
}

TEST(ProjectScenes, LoadWithoutWarnings) {
    if (!fs::is_directory(VKSKEL_SCENES_DIR)) GTEST_SKIP() << "no " << VKSKEL_SCENES_DIR;
    size_t loaded = 0;
    for (const auto& entry : fs::directory_iterator(VKSKEL_SCENES_DIR)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        Warnings w;
        const Scene s = load_scene(entry.path().string(), w.options());
        EXPECT_GT(s.triangle_count(), 0u) << entry.path();
        for (const std::string& line : w.lines) ADD_FAILURE() << line;
        ++loaded;
    }
    if (loaded == 0) GTEST_SKIP() << "no scenes in " << VKSKEL_SCENES_DIR;
}

// ---- Scenes written by the tests ----------------------------------------------------------------

TEST(SceneGltf, HierarchyComposesTrsAndMatrix) {
    Gltf g;
    const int material = emissive_material(g);
    const int mesh = g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, material);
    // child: rotate +90 degrees about Z; parent: translate (1, 2, 3), scale 2 (column-major).
    const double h = std::sqrt(0.5);
    const int child = g.node({{"mesh", mesh}, {"rotation", {0, 0, h, h}}});
    const int parent = g.node(
        {{"children", {child}}, {"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1}}});
    g.scene({parent});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.triangle_count(), 1u);
    expect_near(s.positions[0], {1, 2, 3});
    expect_near(s.positions[1], {1, 4, 3});  // (1,0,0) -> (0,1,0) -> x2 -> +T
    expect_near(s.positions[2], {-1, 2, 3});
    expect_near(s.normals[0], {0, 0, 1});
    EXPECT_TRUE(w.lines.empty());
}

TEST(SceneGltf, TrsOrderIsTranslateRotateScale) {
    const double h = std::sqrt(0.5);
    Gltf g = lit_triangle(
        {{"translation", {10, 0, 0}}, {"rotation", {0, 0, h, h}}, {"scale", {3, 1, 1}}});
    Warnings w;
    const Scene s = load(g, w);
    expect_near(s.positions[1], {10, 3, 0});  // scale x first, then rotate to +Y, then translate
}

TEST(SceneGltf, DefaultSceneAndRootNodes) {
    Gltf g;
    const int material = emissive_material(g);
    const int mesh = g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, material);
    const int a = g.node({{"mesh", mesh}});
    const int b = g.node({{"mesh", mesh}, {"translation", {5, 0, 0}}});
    g.scene({a});
    g.scene({b});
    g.doc()["scene"] = 1;
    Warnings w;
    EXPECT_NEAR(load(g, w).bounds.min.x, 5.0f, 1e-6f);  // "scene": 1 wins over scenes[0]
    g.doc().erase("scene");
    EXPECT_NEAR(load(g, w).bounds.min.x, 0.0f, 1e-6f);  // scenes[0]
    g.doc().erase("scenes");
    EXPECT_EQ(load(g, w).triangle_count(), 2u);  // no scenes: every root node
}

TEST(SceneGltf, FlatNormalsWhenAbsent) {
    Gltf g;
    const int material = emissive_material(g);
    const std::vector<glm::vec3> tilted = {{0, 0, 0}, {1, 0, 1}, {0, 1, 0}};
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(tilted)}}, -1, material)}})});
    Warnings w;
    const Scene s = load(g, w);
    const glm::vec3 expected = glm::normalize(glm::vec3(-1, 0, 1));
    for (int v = 0; v < 3; ++v) expect_near(s.normals[size_t(v)], expected);
}

TEST(SceneGltf, NormalsUseTheInverseTranspose) {
    Gltf g;
    const int material = emissive_material(g);
    // A triangle in the plane x + y = 1 with its true normal; non-uniform scale (1, 2, 1).
    const std::vector<glm::vec3> p = {{1, 0, 0}, {0, 1, 0}, {1, 0, 1}};
    const glm::vec3 n = glm::normalize(glm::vec3(1, 1, 0));
    const int mesh =
        g.mesh({{"POSITION", g.vec3s(p)}, {"NORMAL", g.vec3s({n, n, n})}}, -1, material);
    g.scene({g.node({{"mesh", mesh}, {"scale", {1, 2, 1}}})});
    Warnings w;
    const Scene s = load(g, w);
    const glm::vec3 expected = glm::normalize(glm::vec3(1, 0.5f, 0));
    expect_near(s.normals[0], expected);
    EXPECT_NEAR(glm::dot(s.normals[0], s.positions[1] - s.positions[0]), 0.0f, 1e-5f);
}

TEST(SceneGltf, DegenerateNormalsAreReplacedByFlatOnes) {
    Gltf g;
    const int material = emissive_material(g);
    const float nan = std::nanf("");
    const std::vector<glm::vec3> normals = {{0, 0, 0}, {nan, 0, 0}, {0, 0, 1}};
    const int mesh =
        g.mesh({{"POSITION", g.vec3s(kTriangle)}, {"NORMAL", g.vec3s(normals)}}, -1, material);
    g.scene({g.node({{"mesh", mesh}, {"rotation", {1, 0, 0, 0}}})});  // 180 degrees about X
    Warnings w;
    const Scene s = load(g, w);
    for (int v = 0; v < 3; ++v) expect_near(s.normals[size_t(v)], {0, 0, -1});
}

TEST(SceneGltf, MirroringTransformFlipsWinding) {
    Gltf g;
    const int material = emissive_material(g);
    const glm::vec3 n(0, 0, 1);
    const int mesh =
        g.mesh({{"POSITION", g.vec3s(kTriangle)}, {"NORMAL", g.vec3s({n, n, n})}}, -1, material);
    g.scene({g.node({{"mesh", mesh}, {"scale", {-1, 1, 1}}})});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.triangle_count(), 1u);
    expect_near(winding_normal(s, 0), {0, 0, 1});  // the front still faces +Z
    expect_near(s.normals[0], {0, 0, 1});
    expect_near(s.bounds.min, {-1, 0, 0});
}

TEST(SceneGltf, StripsAndFans) {
    Gltf g;
    const int material = emissive_material(g);
    const std::vector<glm::vec3> strip = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
    const int positions = g.vec3s(strip);
    g.mesh({{"POSITION", positions}}, -1, material, 5);
    const std::vector<glm::vec3> fan = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    g.mesh({{"POSITION", g.vec3s(fan)}}, -1, material, 6);
    g.scene({g.node({{"mesh", 0}}), g.node({{"mesh", 1}})});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.triangle_count(), 5u);  // 3 from the strip, 2 from the fan
    for (size_t t = 0; t < 5; ++t) expect_near(winding_normal(s, t), {0, 0, 1});
}

TEST(SceneGltf, InterleavedNormalizedAndIndexTypes) {
    Gltf g;
    const int material = emissive_material(g);
    // Interleaved: position (12 bytes), u16 normalized uv (4 bytes), padding -> stride 20.
    std::string interleaved;
    for (int v = 0; v < 3; ++v) {
        interleaved.append(reinterpret_cast<const char*>(&kTriangle[size_t(v)]), 12);
        const uint16_t uv[2] = {uint16_t(v == 1 ? 65535 : 0), uint16_t(v == 2 ? 32768 : 0)};
        interleaved.append(reinterpret_cast<const char*>(uv), 4);
        interleaved.append(4, '\x7f');
    }
    const int view = g.view(interleaved.data(), interleaved.size(), 20);
    const int position = g.accessor(view, kFloat, 3, "VEC3");
    const int uv = g.accessor(view, kUnsignedShort, 3, "VEC2", 12, true);
    const uint8_t small[3] = {0, 1, 2};
    const uint32_t large[3] = {0, 1, 2};
    const int i8 = g.accessor(g.view(small, 3), kUnsignedByte, 3, "SCALAR");
    const int i32 = g.accessor(g.view(large, 12), kUnsignedInt, 3, "SCALAR");
    const int m1 = g.mesh({{"POSITION", position}, {"TEXCOORD_0", uv}}, i8, material);
    const int m2 = g.mesh({{"POSITION", position}}, i32, material);
    g.scene({g.node({{"mesh", m1}}), g.node({{"mesh", m2}})});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.triangle_count(), 2u);
    for (int v = 0; v < 3; ++v) expect_near(s.positions[size_t(v)], kTriangle[size_t(v)]);
    EXPECT_FLOAT_EQ(s.uvs[1].x, 1.0f);
    EXPECT_NEAR(s.uvs[2].y, 32768.0f / 65535.0f, 1e-6f);
    EXPECT_EQ(s.uvs[3], glm::vec2(0.0f));  // no TEXCOORD_0 on the second mesh
}

TEST(SceneGltf, SparseAccessorSubstitutesValues) {
    Gltf g;
    const int material = emissive_material(g);
    const int base = g.vec3s({{0, 0, 0}, {1, 0, 0}, {7, 7, 7}});
    const uint16_t which[1] = {2};
    const glm::vec3 value(0, 1, 0);
    g.doc()["accessors"][size_t(base)]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", g.view(which, 2)}, {"componentType", kUnsignedShort}}},
        {"values", {{"bufferView", g.view(&value, 12)}}}};
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", base}}, -1, material)}})});
    Warnings w;
    expect_near(load(g, w).positions[2], {0, 1, 0});
}

TEST(SceneGltf, MaterialFactorsAndExtensions) {
    Gltf g;
    g.push("materials", {{"name", "lamp"},
                         {"doubleSided", true},
                         {"emissiveFactor", {1, 0.5, 0.25}},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.1, 0.2, 0.3, 0.4}},
                           {"metallicFactor", 0.25},
                           {"roughnessFactor", 0.75}}},
                         {"extensions",
                          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8}}},
                           {"KHR_materials_specular",
                            {{"specularFactor", 0.5}, {"specularColorFactor", {0.9, 0.8, 0.7}}}},
                           {"KHR_materials_ior", {{"ior", 1.33}}}}}});
    g.doc()["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_specular",
                                 "KHR_materials_ior"};
    g.doc()["extensionsRequired"] = {"KHR_materials_specular"};
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, 0)}})});
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.name, "lamp");
    EXPECT_TRUE(m.double_sided);
    expect_near(m.base_color, {0.1f, 0.2f, 0.3f});
    EXPECT_FLOAT_EQ(m.alpha, 0.4f);
    EXPECT_FLOAT_EQ(m.metallic, 0.25f);
    EXPECT_FLOAT_EQ(m.roughness, 0.75f);
    expect_near(m.emission, {8, 4, 2});
    EXPECT_FLOAT_EQ(m.specular, 0.5f);
    expect_near(m.specular_color, {0.9f, 0.8f, 0.7f});
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
}

TEST(SceneGltf, MaterialDefaultsAndClamping) {
    Gltf g;
    g.push("materials", json::object());
    g.push("materials", {{"pbrMetallicRoughness", {{"baseColorFactor", {2, 0.5, 0.5, 1}}}},
                         {"emissiveFactor", {1, 1, 1}}});
    const int mesh = g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, 0);
    const int lit = g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, 1);
    g.scene({g.node({{"mesh", mesh}}), g.node({{"mesh", lit}})});
    Warnings w;
    const Scene s = load(g, w);
    const Material& m = s.materials[0];
    expect_near(m.base_color, {1, 1, 1});
    EXPECT_FLOAT_EQ(m.metallic, 1.0f);
    EXPECT_FLOAT_EQ(m.roughness, 1.0f);
    EXPECT_FLOAT_EQ(m.specular, 1.0f);
    EXPECT_FLOAT_EQ(m.ior, 1.5f);
    EXPECT_FALSE(m.double_sided);
    EXPECT_FALSE(m.is_emissive());
    EXPECT_FLOAT_EQ(s.materials[1].base_color.x, 1.0f);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("baseColorFactor"), std::string::npos) << w.lines[0];
}

// A camera node at (1, 2, 3) turned 90 degrees about +Y: it looks down -X.
Gltf camera_scene() {
    const double h = std::sqrt(0.5);
    Gltf g = lit_triangle();
    g.push("cameras", {{"name", "lens"},
                       {"type", "perspective"},
                       {"perspective", {{"yfov", 0.5}, {"aspectRatio", 1.5}, {"znear", 0.01}}}});
    g.push("cameras", {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.1}}}});
    const int a = g.node(
        {{"name", "Main"}, {"camera", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, h, 0, h}}});
    const int b = g.node({{"camera", 1}, {"scale", {2, 2, 2}}});
    g.doc()["scenes"][0]["nodes"].push_back(a);
    g.doc()["scenes"][0]["nodes"].push_back(b);
    return g;
}

TEST(SceneGltf, CamerasInWorldSpace) {
    Warnings w;
    const Scene s = load(camera_scene(), w);
    ASSERT_EQ(s.cameras.size(), 2u);
    const Camera& c = s.cameras[0];
    EXPECT_EQ(c.name, "Main");
    EXPECT_EQ(c.camera_name, "lens");
    expect_near(c.position, {1, 2, 3});
    expect_near(c.forward, {-1, 0, 0});
    expect_near(c.up, {0, 1, 0});
    EXPECT_FLOAT_EQ(c.yfov, 0.5f);
    EXPECT_FLOAT_EQ(c.aspect, 1.5f);
    EXPECT_EQ(s.cameras[1].name, "camera 1");
    EXPECT_FLOAT_EQ(s.cameras[1].aspect, 0.0f);
    expect_near(s.cameras[1].forward, {0, 0, -1});  // unit despite the node's scale
}

TEST(SceneGltf, ChooseCameraByIndexOrName) {
    Warnings w;
    const Scene s = load(camera_scene(), w);
    EXPECT_EQ(&choose_camera(s, "0"), &s.cameras[0]);
    EXPECT_EQ(&choose_camera(s, "1"), &s.cameras[1]);
    EXPECT_EQ(&choose_camera(s, "Main"), &s.cameras[0]);
    EXPECT_EQ(&choose_camera(s, "lens"), &s.cameras[0]);
    EXPECT_EQ(&choose_camera(s, "camera 1"), &s.cameras[1]);
    for (const char* bad : {"2", "nope", "", "99999999999999999999999"}) {
        try {
            choose_camera(s, bad);
            ADD_FAILURE() << "no error for --camera '" << bad << "'";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("Main"), std::string::npos) << e.what();
        }
    }
    Scene empty;
    EXPECT_THROW(choose_camera(empty, "0"), Error);
}

TEST(SceneGltf, DefaultCameraFramesTheBounds) {
    Scene s;
    s.bounds.extend({-2, -1, -4});
    s.bounds.extend({6, 3, 0});
    const Camera c = default_camera(s);
    expect_near(c.forward, {0, 0, -1});
    expect_near(c.up, {0, 1, 0});
    const float tan_half = std::tan(0.5f * c.yfov);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? 6 : -2, i & 2 ? 3 : -1, i & 4 ? 0 : -4);
        const glm::vec3 d = corner - c.position;
        const float depth = -d.z;
        ASSERT_GT(depth, 0.0f);
        EXPECT_LE(std::abs(d.y), depth * tan_half) << "corner " << i;
        EXPECT_LE(std::abs(d.x), depth * tan_half) << "corner " << i;  // also for aspect 1
    }
    EXPECT_TRUE(std::isfinite(default_camera(Scene{}).position.z));
}

TEST(SceneGltf, PunctualLights) {
    const double h = std::sqrt(0.5);
    Gltf g;
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(kTriangle)}})}})});
    g.doc()["extensionsUsed"] = {"KHR_lights_punctual"};
    g.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"},
         {"name", "bulb"},
         {"color", {1, 0.5, 0}},
         {"intensity", 20},
         {"range", 3}},
        {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}},
        {{"type", "directional"}, {"intensity", 3}}};
    auto light = [](int i) { return json{{"KHR_lights_punctual", {{"light", i}}}}; };
    g.doc()["scenes"][0]["nodes"] = {
        0, g.node({{"extensions", light(0)}, {"translation", {0, 5, 0}}}),
        g.node({{"name", "spotnode"}, {"extensions", light(1)}, {"rotation", {-h, 0, 0, h}}}),
        g.node({{"extensions", light(2)}})};
    Warnings w;
    const Scene s = load(g, w);
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].type, PunctualType::Point);
    EXPECT_EQ(s.lights[0].name, "bulb");
    expect_near(s.lights[0].position, {0, 5, 0});
    expect_near(s.lights[0].color, {1, 0.5f, 0});
    EXPECT_FLOAT_EQ(s.lights[0].intensity, 20.0f);
    EXPECT_EQ(s.lights[1].type, PunctualType::Spot);
    EXPECT_EQ(s.lights[1].name, "spotnode");
    expect_near(s.lights[1].direction, {0, -1, 0});  // -Z turned -90 degrees about X
    EXPECT_FLOAT_EQ(s.lights[1].inner_cone, 0.1f);
    EXPECT_FLOAT_EQ(s.lights[1].outer_cone, 0.5f);
    EXPECT_EQ(s.lights[2].type, PunctualType::Directional);
    expect_near(s.lights[2].direction, {0, 0, -1});
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];  // a light is enough: no "black" warning
}

TEST(SceneGltf, GlbWithBinChunk) {
    Gltf g = lit_triangle({{"translation", {0, 0, 2}}});
    Warnings w;
    const Scene s = load_text(g.glb(), w, "s.glb");
    ASSERT_EQ(s.triangle_count(), 1u);
    expect_near(s.positions[1], {1, 0, 2});
}

TEST(SceneGltf, ExternalBuffer) {
    TempDir dir;
    Gltf g = lit_triangle();
    json doc = json::parse(g.text());
    doc["buffers"][0]["uri"] = "tri.bin";
    dir.write("tri.bin", g.bin());
    Warnings w;
    EXPECT_EQ(load_scene(dir.write("s.gltf", doc.dump()), w.options()).triangle_count(), 1u);
    fs::remove(dir.path("tri.bin"));
    expect_error(dir.path("s.gltf"), "tri.bin");
}

// ---- Bad input: one line naming the problem -----------------------------------------------------

TEST(SceneGltfBadInput, MissingFile) {
    TempDir dir;
    expect_error(dir.path("nothing.gltf"), "not found");
}

TEST(SceneGltfBadInput, EmptyFile) {
    TempDir dir;
    expect_error(dir.write("empty.gltf", ""), "empty");
    expect_error(dir.write("empty.glb", ""), "empty");
}

TEST(SceneGltfBadInput, UnreadableFiles) {
    TempDir dir;
    expect_error(dir.path(""), "directory");
    const std::string fifo = dir.path("fifo.gltf");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    expect_error(fifo, "not a regular file");  // and no hang waiting for a writer
}

TEST(SceneGltfBadInput, PermissionDenied) {
    TempDir dir;
    const std::string locked = dir.write("locked.gltf", lit_triangle().text());
    chmod(locked.c_str(), 0);
    if (access(locked.c_str(), R_OK) == 0) GTEST_SKIP() << "running as root: mode 000 is readable";
    expect_error(locked, "cannot open");
}

TEST(SceneGltfBadInput, MalformedJson) {
    TempDir dir;
    expect_error(dir.write("a.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ }"), "");
    expect_error(dir.write("b.gltf", "[1, 2, 3]"), "not a JSON object");
    expect_error(dir.write("c.gltf", "{\"nodes\": []}"), "asset");
    expect_error(dir.write("d.gltf", "{\"asset\": {\"version\": \"1.0\"}}"), "version '1.0'");
}

TEST(SceneGltfBadInput, DeeplyNestedJson) {
    TempDir dir;
    const std::string deep =
        "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(100000, '[') +
        std::string(100000, ']') + "}";
    expect_error(dir.write("deep.gltf", deep), "nested deeper");
}

TEST(SceneGltf, BracketsInsideStringsAreNotNesting) {
    Gltf g = lit_triangle({{"name", "a\\\"" + std::string(1000, '[') + "\\"}});
    Warnings w;
    const Scene s = load(g, w);
    EXPECT_EQ(s.triangle_count(), 1u);
}

TEST(SceneGltfBadInput, GlbBadMagic) {
    TempDir dir;
    expect_error(dir.write("a.glb", "GLTF" + std::string(40, '\0')), "bad magic");
    expect_error(dir.write("b.glb", lit_triangle().text()), "bad magic");
}

TEST(SceneGltfBadInput, GlbBadVersion) {
    TempDir dir;
    std::string glb = lit_triangle().glb();
    glb.replace(4, 4, u32(1));
    expect_error(dir.write("v1.glb", glb), "version 1");
}

TEST(SceneGltfBadInput, GlbTruncated) {
    TempDir dir;
    const std::string glb = lit_triangle().glb();
    expect_error(dir.write("a.glb", glb.substr(0, glb.size() - 8)), "truncated");
    expect_error(dir.write("b.glb", glb.substr(0, 10)), "truncated");
    expect_error(dir.write("c.glb", glb.substr(0, 16)), "truncated");
}

TEST(SceneGltfBadInput, GlbLyingLengths) {
    TempDir dir;
    const std::string glb = lit_triangle().glb();
    // Total length smaller than the file.
    std::string shorter = glb;
    shorter.replace(8, 4, u32(uint32_t(glb.size() - 4)));
    expect_error(dir.write("total.glb", shorter), "file has");
    // JSON chunk longer than the file.
    std::string json_chunk = glb;
    json_chunk.replace(12, 4, u32(uint32_t(glb.size())));
    expect_error(dir.write("json.glb", json_chunk), "past the end");
    // BIN chunk length counting its own header in: tinygltf would read 8 bytes past the end.
    const uint32_t json_length = uint8_t(glb[12]) | uint8_t(glb[13]) << 8;
    const size_t bin_header = 20 + json_length;
    std::string bin = glb;
    bin.replace(bin_header, 4, u32(uint32_t(glb.size() - bin_header)));
    expect_error(dir.write("bin.glb", bin), "past the end");
    // BIN chunk length not a multiple of 4.
    std::string odd = glb;
    odd.replace(bin_header, 4, u32(uint32_t(glb.size() - bin_header - 8 - 1)));
    expect_error(dir.write("odd.glb", odd), "multiple of 4");
    // BIN chunk shorter than the buffer's byteLength.
    std::string small = glb;
    small.replace(bin_header, 4, u32(4));
    small.resize(bin_header + 8 + 4);
    small.replace(8, 4, u32(uint32_t(small.size())));
    expect_error(dir.write("small.glb", small), "byteLength");
}

TEST(SceneGltfBadInput, BufferShorterThanByteLength) {
    Gltf g = lit_triangle();
    json doc = json::parse(g.text());
    doc["buffers"][0]["byteLength"] = g.bin().size() + 4;
    TempDir dir;
    const std::string message =
        expect_error(dir.write("short.gltf", doc.dump()), "does not decode to its byteLength");
    EXPECT_EQ(message.find("AAAAAAAA"), std::string::npos) << "the URI's payload is quoted";
}

TEST(SceneGltfBadInput, BufferViewPastItsBuffer) {
    Gltf g = lit_triangle();
    g.doc()["bufferViews"][0]["byteOffset"] = 4;
    expect_gltf_error(g, "past the end of buffer 0");
    g.doc()["bufferViews"][0]["byteOffset"] = 0;
    g.doc()["bufferViews"][0]["byteLength"] = 40;
    expect_gltf_error(g, "past the end of buffer 0");
    g.doc()["bufferViews"][0]["byteLength"] = 36;
    g.doc()["bufferViews"][0]["buffer"] = 3;
    expect_gltf_error(g, "buffer 3");
}

TEST(SceneGltfBadInput, AccessorPastItsView) {
    Gltf g = lit_triangle();
    g.doc()["accessors"][0]["byteOffset"] = 4;
    expect_gltf_error(g, "past the end of bufferView 0");
    g.doc()["accessors"][0]["byteOffset"] = 0;
    g.doc()["accessors"][0]["count"] = 4;
    expect_gltf_error(g, "past the end of bufferView 0");
    g.doc()["accessors"][0]["count"] = 3;
    g.doc()["bufferViews"][0]["byteStride"] = 16;  // 2 x 16 + 12 = 44 > 36
    expect_gltf_error(g, "past the end of bufferView 0");
    g.doc()["bufferViews"][0]["byteStride"] = 8;
    expect_gltf_error(g, "smaller than its element");
    g.doc()["bufferViews"][0].erase("byteStride");
    g.doc()["accessors"][0]["bufferView"] = 5;
    expect_gltf_error(g, "bufferView 5");
}

TEST(SceneGltfBadInput, WrongAccessorTypes) {
    Gltf g = lit_triangle();
    g.doc()["accessors"][0]["type"] = "VEC2";
    expect_gltf_error(g, "must be VEC3");
    Gltf h = lit_triangle();
    const float floats[3] = {0, 1, 2};
    h.doc()["meshes"][0]["primitives"][0]["indices"] =
        h.accessor(h.view(floats, 12), kFloat, 3, "SCALAR");
    expect_gltf_error(h, "unsigned 8-, 16- or 32-bit");
}

TEST(SceneGltfBadInput, IndexOutOfRange) {
    Gltf g;
    const int material = emissive_material(g);
    g.scene({g.node(
        {{"mesh", g.mesh({{"POSITION", g.vec3s(kTriangle)}}, g.indices({0, 1, 3}), material)}})});
    expect_gltf_error(g, "index 3");
}

TEST(SceneGltfBadInput, AccessorReferenceOutOfRange) {
    Gltf g = lit_triangle();
    g.doc()["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
    expect_gltf_error(g, "accessor 9");
    Gltf h = lit_triangle();
    h.doc()["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 7;
    expect_gltf_error(h, "accessor 7");
    Gltf k = lit_triangle();
    k.doc()["meshes"][0]["primitives"][0]["indices"] = 8;
    expect_gltf_error(k, "accessor");
}

TEST(SceneGltfBadInput, AttributeCountMismatch) {
    Gltf g = lit_triangle();
    g.doc()["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = g.vec3s({{0, 0, 1}});
    expect_gltf_error(g, "NORMAL");
}

TEST(SceneGltfBadInput, MaterialReferenceOutOfRange) {
    Gltf g = lit_triangle();
    g.doc()["meshes"][0]["primitives"][0]["material"] = 4;
    expect_gltf_error(g, "material 4");
}

TEST(SceneGltfBadInput, MeshReferenceOutOfRange) {
    Gltf g = lit_triangle();
    g.doc()["nodes"][0]["mesh"] = 2;
    expect_gltf_error(g, "mesh 2");
}

TEST(SceneGltfBadInput, NodeReferenceOutOfRange) {
    Gltf g = lit_triangle({{"children", {5}}});
    expect_gltf_error(g, "child 5");
    Gltf h = lit_triangle();
    h.doc()["scenes"][0]["nodes"] = {0, 3};
    expect_gltf_error(h, "node 3");
    h.doc()["scenes"][0]["nodes"] = {0, 0};
    expect_gltf_error(h, "twice");
    h.doc()["scenes"][0]["nodes"] = {0};
    h.doc()["scene"] = 2;
    expect_gltf_error(h, "scene 2");
}

TEST(SceneGltfBadInput, CameraReferenceOutOfRange) {
    expect_gltf_error(lit_triangle({{"camera", 0}}), "camera 0");
}

TEST(SceneGltfBadInput, LightReferenceOutOfRange) {
    Gltf g = lit_triangle({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    expect_gltf_error(g, "light");
    Gltf h = lit_triangle({{"extensions", {{"KHR_lights_punctual", {{"light", "zero"}}}}}});
    expect_gltf_error(h, "light");
}

TEST(SceneGltfBadInput, NodeCycle) {
    Gltf g = lit_triangle({{"children", {1}}});
    g.node({{"children", {2}}});
    g.node({{"children", {1}}});
    expect_gltf_error(g, "cycle");
    Gltf self = lit_triangle({{"children", {0}}});
    expect_gltf_error(self, "cycle through node 0");
    Gltf loop;  // no scenes: a cycle with no root at all
    loop.node({{"children", {1}}});
    loop.node({{"children", {0}}});
    expect_gltf_error(loop, "cycle");
}

TEST(SceneGltfBadInput, NodeWithTwoParents) {
    Gltf g = lit_triangle({{"children", {1, 2}}});
    g.node({{"children", {3}}});
    g.node({{"children", {3}}});
    g.node({{"mesh", 0}});
    expect_gltf_error(g, "two parents");
    Gltf h = lit_triangle({{"children", {1}}});
    h.node({{"mesh", 0}});
    h.doc()["scenes"][0]["nodes"] = {0, 1};
    expect_gltf_error(h, "child of node 0");
}

TEST(SceneGltfBadInput, BadTransforms) {
    expect_gltf_error(lit_triangle({{"matrix", {1, 0, 0, 1}}}), "16 numbers");
    expect_gltf_error(lit_triangle({{"rotation", {0, 0, 0, 0}}}), "zero quaternion");
    expect_gltf_error(lit_triangle({{"scale", {1e300, 1e300, 1e300}}}), "not finite");
}

// A triangle whose second vertex has coordinate `bad`.
Gltf triangle_with(float bad) {
    Gltf g;
    const int material = emissive_material(g);
    const std::vector<glm::vec3> p = {{0, 0, 0}, {bad, 0, 0}, {0, 1, 0}};
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(p)}}, -1, material)}})});
    return g;
}

TEST(SceneGltfBadInput, NanOrInfinitePositions) {
    expect_gltf_error(triangle_with(std::nanf("")), "vertex 1 is not finite");
    expect_gltf_error(triangle_with(INFINITY), "vertex 1 is not finite");
    expect_gltf_error(triangle_with(-INFINITY), "not finite");
    Gltf g = triangle_with(3e38f);
    g.doc()["nodes"][0]["scale"] = {10, 1, 1};
    expect_gltf_error(g, "not finite after the node's transform");
}

TEST(SceneGltfBadInput, CountsThatOverflowOrDoNotFit) {
    // count x stride wraps around 2^64: must not pass the bounds check.
    Gltf g = lit_triangle();
    g.doc()["accessors"][0]["count"] = uint64_t(1) << 62;
    expect_gltf_error(g, "past the end of bufferView");
    // No bufferView means zeros: nothing bounds the count but memory.
    Gltf h = lit_triangle();
    h.doc()["accessors"][0].erase("bufferView");
    h.doc()["accessors"][0]["count"] = uint64_t(1) << 40;
    expect_gltf_error(h, "memory limit");
    // Instancing multiplies: 64 nodes x 1000 triangles under a 1 MiB limit.
    Gltf k;
    const int material = emissive_material(k);
    std::vector<glm::vec3> many;
    for (int t = 0; t < 1000; ++t)
        many.insert(many.end(), {{float(t), 0, 0}, {float(t) + 1, 0, 0}, {float(t), 1, 0}});
    const int mesh = k.mesh({{"POSITION", k.vec3s(many)}}, -1, material);
    std::vector<int> roots;
    for (int i = 0; i < 64; ++i) roots.push_back(k.node({{"mesh", mesh}}));
    k.scene(roots);
    LoadOptions small;
    small.max_bytes = 1 << 20;
    expect_gltf_error(k, "memory limit", small);
    Warnings w;
    EXPECT_EQ(load(k, w).triangle_count(), 64000u);  // fits the default limit
}

TEST(SceneGltfBadInput, NoTriangles) {
    Gltf g;
    g.doc()["scenes"] = {{{"nodes", json::array()}}};
    expect_gltf_error(g, "no triangles");
    Gltf zeros = lit_triangle();
    zeros.doc()["accessors"][0].erase("bufferView");
    expect_gltf_error(zeros, "all 1 are degenerate");
    Gltf empty_scene = lit_triangle();
    empty_scene.doc()["scenes"][0]["nodes"] = json::array();
    expect_gltf_error(empty_scene, "no triangles");
}

TEST(SceneGltfBadInput, InvalidCameras) {
    for (double yfov : {0.0, -0.5, 3.5}) {
        Gltf g = lit_triangle({{"camera", 0}});
        g.push("cameras",
               {{"type", "perspective"}, {"perspective", {{"yfov", yfov}, {"znear", 0.1}}}});
        expect_gltf_error(g, "yfov");
    }
    Gltf g = lit_triangle({{"camera", 0}});
    g.push("cameras", {{"type", "perspective"},
                       {"perspective", {{"yfov", 0.5}, {"znear", 0.1}, {"aspectRatio", -1}}}});
    expect_gltf_error(g, "aspectRatio");
    Gltf singular = lit_triangle();
    singular.push("cameras",
                  {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}});
    singular.doc()["scenes"][0]["nodes"].push_back(
        singular.node({{"camera", 0}, {"scale", {0, 0, 0}}}));
    expect_gltf_error(singular, "singular");
}

TEST(SceneGltfBadInput, InvalidLights) {
    Gltf g = lit_triangle();
    g.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}}};
    expect_gltf_error(g, "cone");
    g.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "area"}}};
    expect_gltf_error(g, "type");
}

TEST(SceneGltfBadInput, UnsupportedRequiredExtensions) {
    Gltf g = lit_triangle();
    g.doc()["extensionsUsed"] = {"KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                 "KHR_materials_specular"};
    g.doc()["extensionsRequired"] = g.doc()["extensionsUsed"];
    expect_gltf_error(g,
                      "unsupported glTF extensions: KHR_draco_mesh_compression, "
                      "EXT_meshopt_compression");
}

TEST(SceneGltfBadInput, InvalidPrimitiveMode) {
    Gltf g = lit_triangle();
    g.doc()["meshes"][0]["primitives"][0]["mode"] = 7;
    expect_gltf_error(g, "mode 7");
}

TEST(SceneGltfBadInput, MalformedMaterialFactors) {
    Gltf g = lit_triangle();
    g.doc()["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {1, 1, 1};
    expect_gltf_error(g, "baseColorFactor");
    Gltf h = lit_triangle();
    h.doc()["materials"][0]["extensions"]["KHR_materials_emissive_strength"] = {
        {"emissiveStrength", "bright"}};
    expect_gltf_error(h, "emissiveStrength is not a number");
}

// Integer properties are checked before tinygltf reads them: it casts references to int
// ("mesh": 2^32 would be mesh 0), reads negative sizes as 0, ignores values of the wrong type,
// and threw std::out_of_range on a GLB buffer of byteLength 0.
TEST(SceneGltfBadInput, IntegersOutOfRangeOrOfTheWrongType) {
    const auto expect = [](const std::function<void(json&)>& edit, const std::string& needle) {
        Gltf g = lit_triangle();
        edit(g.doc());
        expect_gltf_error(g, needle);
    };
    expect([](json& d) { d["nodes"][0]["mesh"] = uint64_t(1) << 32; },
           "nodes[0].mesh is 4294967296, not an integer in [0, 2147483647]");
    expect([](json& d) { d["nodes"][0]["mesh"] = "0"; }, "nodes[0].mesh is a string");
    expect([](json& d) { d["scene"] = -5; }, "scene is -5, not an integer");
    expect([](json& d) { d["accessors"][0]["byteOffset"] = -12; },
           "accessors[0].byteOffset is -12");
    expect([](json& d) { d["bufferViews"][0]["byteStride"] = 256; },
           "bufferViews[0].byteStride is 256, not an integer in [4, 252]");
    expect([](json& d) { d["meshes"][0]["primitives"][0]["mode"] = "POINTS"; },
           "meshes[0].primitives[0].mode is a string");
    expect([](json& d) { d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 0.5; },
           "meshes[0].primitives[0].attributes.POSITION is 0.5, not an integer");
    expect([](json& d) { d["scenes"][0]["nodes"][0] = 0.0; },  // tinygltf would drop it
           "scenes[0].nodes[0] is 0.0, not an integer");
    expect(
        [](json& d) {
            d["materials"][0]["emissiveTexture"] = {{"index", 0}, {"texCoord", -1}};
        },
        "materials[0].emissiveTexture.texCoord is -1");
    std::string glb = lit_triangle().glb();
    const std::string key = "\"buffers\":[{\"byteLength\":";
    size_t at = glb.find(key);
    ASSERT_NE(at, std::string::npos);
    at += key.size();
    const size_t end = glb.find('}', at);
    glb.replace(at, end - at, "0" + std::string(end - at - 1, ' '));
    TempDir dir;
    expect_error(dir.write("zero.glb", glb), "buffers[0].byteLength is 0, not an integer in [1, ");
    // tinygltf keeps integers in extensions as int: 2^32 would be an emissiveStrength of 0.
    expect(
        [](json& d) {
            d["materials"][0]["extensions"]["KHR_materials_emissive_strength"] = {
                {"emissiveStrength", uint64_t(1) << 32}};
        },
        "materials[0].extensions.KHR_materials_emissive_strength.emissiveStrength is the integer "
        "4294967296, beyond the 32 bits kept in extensions");
    // The application's extras are its own.
    Gltf extras = lit_triangle({{"extras", {{"mesh", "any"}, {"big", uint64_t(1) << 40}}}});
    extras.doc()["materials"][0]["extras"] = {{"myTexture", {{"index", "any"}}}};
    Warnings w;
    EXPECT_EQ(load(extras, w).triangle_count(), 1u);
}

// Properties that the schema requires are checked before tinygltf reads the file: its messages
// name no element, and for a perspective camera without yfov they named an orthographic one.
TEST(SceneGltfBadInput, MissingRequiredProperties) {
    const auto expect = [](const std::function<void(json&)>& edit, const std::string& needle) {
        Gltf g = lit_triangle({{"camera", 0}});
        g.push("cameras",
               {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}});
        Warnings w;
        EXPECT_EQ(load(g, w).triangle_count(), 1u);  // as built, it loads
        edit(g.doc());
        expect_gltf_error(g, needle + "\", which glTF requires");
    };
    expect([](json& d) { d["cameras"][0]["perspective"].erase("yfov"); },
           "cameras[0].perspective has no \"yfov");
    expect([](json& d) { d["cameras"][0].erase("perspective"); },
           "cameras[0] has no \"perspective");
    expect([](json& d) { d["cameras"][0].erase("type"); }, "cameras[0] has no \"type");
    expect([](json& d) { d["accessors"][0].erase("count"); }, "accessors[0] has no \"count");
    expect([](json& d) { d["bufferViews"][0].erase("buffer"); }, "bufferViews[0] has no \"buffer");
    expect([](json& d) { d["meshes"][0]["primitives"][0].erase("attributes"); },
           "meshes[0].primitives[0] has no \"attributes");
    expect([](json& d) { d["meshes"][0].erase("primitives"); }, "meshes[0] has no \"primitives");
    expect([](json& d) { d["asset"].erase("version"); }, "asset has no \"version");
    expect([](json& d) { d.erase("asset"); }, "the file has no \"asset");
    expect(
        [](json& d) {
            d["materials"][0]["emissiveTexture"] = {{"texCoord", 0}};
        },
        "materials[0].emissiveTexture has no \"index");
    expect(
        [](json& d) {
            d["extensions"]["KHR_lights_punctual"]["lights"] = {{{"color", {1, 1, 1}}}};
        },
        "extensions.KHR_lights_punctual.lights[0] has no \"type");
}

// A data: URI that tinygltf cannot decode (not base64, or without a media type) is named as
// such, without its payload; tinygltf calls it a missing file.
TEST(SceneGltfBadInput, DataUriThatIsNotBase64) {
    Gltf g = lit_triangle();
    json doc = json::parse(g.text());
    doc["buffers"][0]["uri"] = "data:application/octet-stream," + std::string(64, 'A');
    TempDir dir;
    const std::string message =
        expect_error(dir.write("plain.gltf", doc.dump()), "a data: URI that is not base64");
    EXPECT_EQ(message.find("AAAAAAAA"), std::string::npos) << "the URI's payload is quoted";
    doc["buffers"][0]["uri"] = "data:;base64," + base64(g.bin());
    expect_error(dir.write("bare.gltf", doc.dump()), "a data: URI that is not base64");
}

// Numbers finite as doubles but not as the floats they become are refused, not turned into
// infinities, NaNs or zeros.
TEST(SceneGltfBadInput, NumbersBeyondTheFloatRange) {
    Gltf emissive = lit_triangle();
    emissive.doc()["materials"][0]["emissiveFactor"] = {1e39, 1, 1};
    expect_gltf_error(emissive, "emissiveFactor 1e+39 is beyond the 32-bit float range");
    Gltf product = lit_triangle();
    product.doc()["materials"][0]["emissiveFactor"] = {1e30, 1, 1};
    product.doc()["materials"][0]["extensions"]["KHR_materials_emissive_strength"] = {
        {"emissiveStrength", 1e20}};
    expect_gltf_error(product, "emissiveFactor times emissiveStrength");
    Gltf ior = lit_triangle();
    ior.doc()["materials"][0]["extensions"]["KHR_materials_ior"] = {{"ior", 1e39}};
    expect_gltf_error(ior, "ior 1e+39");
    const auto with_camera = [](json perspective, json node = json::object()) {
        Gltf g = lit_triangle();
        g.push("cameras", {{"type", "perspective"}, {"perspective", perspective}});
        node["camera"] = 0;
        g.doc()["scenes"][0]["nodes"].push_back(g.node(node));
        return g;
    };
    expect_gltf_error(with_camera({{"yfov", 1e-300}, {"znear", 0.1}}), "yfov 1e-300");
    expect_gltf_error(with_camera({{"yfov", 0.5}, {"znear", 1e39}}), "znear 1e+39");
    expect_gltf_error(with_camera({{"yfov", 0.5}, {"znear", 0.1}, {"aspectRatio", 1e39}}),
                      "aspectRatio 1e+39");
    expect_gltf_error(with_camera({{"yfov", 0.5}, {"znear", 0.1}}, {{"translation", {1e39, 0, 0}}}),
                      "camera node 1 lies beyond the 32-bit float range");
    Gltf light = lit_triangle();
    light.doc()["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"intensity", 1e39}}};
    expect_gltf_error(light, "intensity 1e+39");
}

// A refused file gets its one error line: warnings found before the refusal are dropped.
TEST(SceneGltfBadInput, RefusalComesWithoutWarnings) {
    Gltf g = lit_triangle({{"extensions", {{"EXT_node_thing", json::object()}}}});
    g.doc()["extensionsUsed"] = {"EXT_node_thing"};
    g.doc()["scene"] = 99;
    Warnings w;
    expect_gltf_error(g, "default scene 99 does not exist", w.options());
    EXPECT_TRUE(w.lines.empty()) << w.lines.front();
}

// ---- Warnings: one line each --------------------------------------------------------------------

TEST(SceneGltfWarnings, DegenerateTrianglesSkippedAndCounted) {
    Gltf g;
    const int material = emissive_material(g);
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 1, 1},
                                      {2, 2, 2}, {5, 5, 5}, {5, 5, 5}, {5, 5, 5}};
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(p)}}, -1, material)}})});
    Warnings w;
    const Scene s = load(g, w);
    EXPECT_EQ(s.triangle_count(), 1u);
    EXPECT_EQ(s.degenerate_triangles, 2u);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("2 degenerate"), std::string::npos) << w.lines[0];
}

TEST(SceneGltfWarnings, NoEmitterAndNoLight) {
    Gltf g;
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(kTriangle)}})}})});
    Warnings w;
    load(g, w);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("no emissive material and no light"), std::string::npos);
    // An emissive material that no triangle uses does not count.
    emissive_material(g);
    Warnings unused;
    load(g, unused);
    EXPECT_EQ(unused.lines.size(), 1u);
}

TEST(SceneGltfWarnings, UnknownOptionalExtensionsOncePerName) {
    Gltf g = lit_triangle({{"extensions", {{"EXT_node_thing", json::object()}}}});
    g.doc()["extensionsUsed"] = {"EXT_node_thing", "KHR_materials_clearcoat",
                                 "KHR_materials_specular"};
    g.doc()["materials"][0]["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 1}};
    g.doc()["materials"].push_back(
        {{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}}}});
    Warnings w;
    load(g, w);
    EXPECT_EQ(w.lines.size(), 2u);
    EXPECT_EQ(w.count("EXT_node_thing"), 1u);
    EXPECT_EQ(w.count("KHR_materials_clearcoat"), 1u);
}

TEST(SceneGltfWarnings, PointsAndLinesSkipped) {
    Gltf g = lit_triangle();
    g.doc()["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 0}});
    g.doc()["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 3}});
    Warnings w;
    EXPECT_EQ(load(g, w).triangle_count(), 1u);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("2 point or line"), std::string::npos) << w.lines[0];
}

TEST(SceneGltfWarnings, DefaultWarningGoesToStderr) {
    TempDir dir;
    Gltf g;
    g.scene({g.node({{"mesh", g.mesh({{"POSITION", g.vec3s(kTriangle)}})}})});
    const std::string path = dir.write("dark.gltf", g.text());
    testing::internal::CaptureStderr();
    load_scene(path);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(
        err, "warning: " + path + ": no emissive material and no light: the image will be black\n");
}

}  // namespace
}  // namespace vkskel
