// The glTF loader's textures: images decoded to RGBA8 from a GLB bufferView, a data: URI and a
// file next to the .gltf; samplers, uv sets and KHR_texture_transform; alpha, transmission and
// volume; tangents given, generated and mirrored; and the bad-input cases (one-line errors).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "host/scene_gltf.h"
#include "host/scene_tangents.h"
#include "support/gltf_builder.h"
#include "support/image_files.h"

namespace vkskel {
namespace {

using nlohmann::json;
using namespace gltf_test;
using namespace image_test;

// ---- Helpers ------------------------------------------------------------------------------------

// The unit quad in z = 0 facing +Z with uv (x, 1 - y): the image upright, seen from +Z.
const std::vector<glm::vec3> kQuad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const std::vector<glm::vec3> kQuadNormals(4, glm::vec3(0, 0, 1));
const std::vector<glm::vec2> kQuadUvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
const std::vector<uint16_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

// One glowing quad (so that no "black image" warning comes) with `material` merged in; the
// primitive's attributes can be added to through g.doc()["meshes"][0]["primitives"][0].
Gltf quad(const json& material = json::object(), const json& node = json::object()) {
    Gltf g;
    json m = {{"emissiveFactor", {1, 1, 1}}};
    m.update(material);
    const int id = g.push("materials", m);
    const json attributes = {{"POSITION", g.vec3s(kQuad)},
                             {"NORMAL", g.vec3s(kQuadNormals)},
                             {"TEXCOORD_0", g.vec2s(kQuadUvs)}};
    json n = {{"mesh", g.mesh(attributes, g.indices(kQuadIndices), id)}};
    n.update(node);
    g.scene({g.node(n)});
    return g;
}

json& primitive(Gltf& g) {
    return g.doc()["meshes"][0]["primitives"][0];
}

// A material whose baseColorTexture is `info` (a textureInfo object).
json base_color(const json& info) {
    return {{"pbrMetallicRoughness", {{"baseColorTexture", info}}}};
}

// An image stored in a bufferView; returns its index.
int view_image(Gltf& g, const std::string& bytes, const std::string& mime = "image/png") {
    return g.push("images",
                  {{"bufferView", g.view(bytes.data(), bytes.size())}, {"mimeType", mime}});
}

// An image in a data: URI.
int data_uri_image(Gltf& g, const std::string& bytes, const std::string& mime = "image/png") {
    return g.push("images", {{"uri", "data:" + mime + ";base64," + base64(bytes)}});
}

// A texture over image `source` (sampler -1: none).
int texture(Gltf& g, int source, int sampler = -1) {
    json t = {{"source", source}};
    if (sampler >= 0) t["sampler"] = sampler;
    return g.push("textures", t);
}

// The decoded image a TextureRef points at.
const TextureImage& image_of(const Scene& s, const TextureRef& ref) {
    EXPECT_TRUE(ref.present());
    EXPECT_LT(size_t(ref.image), s.images.size());
    return s.images.at(size_t(ref.image));
}

// Texels 0, 1, 2, ... as distinct bytes.
std::vector<uint8_t> ramp(size_t n, uint8_t step = 7) {
    std::vector<uint8_t> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = uint8_t(11 + step * i);
    return v;
}

// A channels-per-texel image as RGBA8, the way glTF viewers expand it.
std::vector<uint8_t> as_rgba(const std::vector<uint8_t>& texels, int channels) {
    std::vector<uint8_t> out;
    for (size_t i = 0; i < texels.size(); i += size_t(channels)) {
        const uint8_t* t = &texels[i];
        if (channels == 1) out.insert(out.end(), {t[0], t[0], t[0], 255});
        if (channels == 2) out.insert(out.end(), {t[0], t[0], t[0], t[1]});
        if (channels == 3) out.insert(out.end(), {t[0], t[1], t[2], 255});
        if (channels == 4) out.insert(out.end(), {t[0], t[1], t[2], t[3]});
    }
    return out;
}

// The base colour texture of material 0 after loading `g` (as .gltf, or as .glb).
Scene load_quad(const Gltf& g, Warnings& w, bool glb = false) {
    return load_text(glb ? g.glb() : g.text(), w, glb ? "s.glb" : "s.gltf");
}

void expect_mat3_near(const glm::mat3& a, const glm::mat3& b) {
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(a[c][r], b[c][r], 1e-6f) << "column " << c << " row " << r;
}

// ---- Images -------------------------------------------------------------------------------------

TEST(SceneTextures, GlbBufferViewPngRgba) {
    const std::vector<uint8_t> texels = ramp(3 * 2 * 4);
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, view_image(g, png(3, 2, 4, texels)));
    g.doc()["images"][0]["name"] = "ramp";
    Warnings w;
    const Scene s = load_quad(g, w, true);
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
    ASSERT_EQ(s.images.size(), 1u);
    const TextureImage& image = image_of(s, s.materials[0].base_color_texture);
    EXPECT_EQ(image.name, "ramp");
    EXPECT_EQ(image.width, 3u);
    EXPECT_EQ(image.height, 2u);
    EXPECT_EQ(image.rgba, texels);
}

TEST(SceneTextures, DataUriPngRgbAndGreyGetOpaqueAlpha) {
    const std::vector<uint8_t> rgb = ramp(2 * 2 * 3), grey = ramp(3 * 1, 40);
    Gltf g = quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                   {"emissiveTexture", {{"index", 1}}}});
    texture(g, data_uri_image(g, png(2, 2, 3, rgb)));
    texture(g, data_uri_image(g, png(3, 1, 1, grey)));
    Warnings w;
    const Scene s = load_quad(g, w);
    ASSERT_EQ(s.images.size(), 2u);
    const TextureImage& a = image_of(s, s.materials[0].base_color_texture);
    EXPECT_EQ(a.width, 2u);
    EXPECT_EQ(a.rgba, as_rgba(rgb, 3));
    const TextureImage& b = image_of(s, s.materials[0].emissive_texture);
    EXPECT_EQ(b.width, 3u);
    EXPECT_EQ(b.height, 1u);
    EXPECT_EQ(b.rgba, as_rgba(grey, 1));
}

TEST(SceneTextures, ExternalPngNextToTheGltf) {
    TempDir dir;
    const std::vector<uint8_t> grey_alpha = ramp(2 * 3 * 2, 13);
    dir.write("grey alpha.png", png(2, 3, 2, grey_alpha));
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, g.push("images", {{"uri", "grey%20alpha.png"}}));
    Warnings w;
    const Scene s = load_scene(dir.write("s.gltf", g.text()), w.options());
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
    const TextureImage& image = image_of(s, s.materials[0].base_color_texture);
    EXPECT_EQ(image.name, "grey%20alpha.png");
    EXPECT_EQ(image.width, 2u);
    EXPECT_EQ(image.height, 3u);
    EXPECT_EQ(image.rgba, as_rgba(grey_alpha, 2));
}

TEST(SceneTextures, JpegRgbAndGrey) {
    // Flat colours survive JPEG almost exactly (quality 100, no edges to ring).
    const std::vector<uint8_t> colour = [] {
        std::vector<uint8_t> v;
        for (int i = 0; i < 64; ++i) v.insert(v.end(), {200, 100, 50});
        return v;
    }();
    Gltf g = quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                   {"emissiveTexture", {{"index", 1}}}});
    texture(g, view_image(g, jpeg(8, 8, 3, colour), "image/jpeg"));
    texture(g, data_uri_image(g, jpeg(8, 8, 1, std::vector<uint8_t>(64, 77)), "image/jpeg"));
    Warnings w;
    const Scene s = load_quad(g, w, true);
    const TextureImage& rgb = image_of(s, s.materials[0].base_color_texture);
    ASSERT_EQ(rgb.rgba.size(), 8u * 8u * 4u);
    const TextureImage& grey = image_of(s, s.materials[0].emissive_texture);
    ASSERT_EQ(grey.rgba.size(), 8u * 8u * 4u);
    for (size_t i = 0; i < 64; ++i) {
        EXPECT_NEAR(rgb.rgba[4 * i], 200, 3);
        EXPECT_NEAR(rgb.rgba[4 * i + 1], 100, 3);
        EXPECT_NEAR(rgb.rgba[4 * i + 2], 50, 3);
        EXPECT_EQ(rgb.rgba[4 * i + 3], 255);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(grey.rgba[4 * i + size_t(c)], 77, 2);
        EXPECT_EQ(grey.rgba[4 * i + 3], 255);
    }
}

TEST(SceneTextures, SixteenBitPngRoundsToNearest) {
    // 511 / 257 = 1.99 rounds to 2 (truncating the low byte would give 1).
    const std::vector<uint16_t> rgba = {0, 511, 65535, 32896, 65535, 0, 257, 65535};
    Gltf g = quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                   {"emissiveTexture", {{"index", 1}}}});
    texture(g, view_image(g, png16(2, 1, 4, rgba)));
    texture(g, view_image(g, png16(1, 1, 1, {511})));
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_EQ(image_of(s, s.materials[0].base_color_texture).rgba,
              (std::vector<uint8_t>{0, 2, 255, 128, 255, 0, 1, 255}));
    EXPECT_EQ(image_of(s, s.materials[0].emissive_texture).rgba,
              (std::vector<uint8_t>{2, 2, 2, 255}));
}

TEST(SceneTextures, OnlyImagesThatTexturesUseAreDecodedOnceEach) {
    // Image 0 is garbage and image 2 is missing, but no texture a material reads uses them.
    Gltf g = quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                   {"emissiveTexture", {{"index", 1}}},
                   {"occlusionTexture", {{"index", 2}}}});
    view_image(g, "not an image at all");
    const int used = view_image(g, png(1, 1, 4, {1, 2, 3, 4}));
    g.push("images", {{"uri", "missing.png"}});
    texture(g, used);
    texture(g, used);
    texture(g, 2);
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.materials[0].base_color_texture.image, 0);
    EXPECT_EQ(s.materials[0].emissive_texture.image, 0);
    EXPECT_EQ(s.images[0].rgba, (std::vector<uint8_t>{1, 2, 3, 4}));
}

// ---- Samplers, uv sets, transforms --------------------------------------------------------------

TEST(SceneTextures, SamplerWrapModesAndFilter) {
    Gltf g = quad(
        {{"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 1}}}}},
         {"emissiveTexture", {{"index", 2}}}});
    const int image = view_image(g, png(1, 1, 3, {9, 9, 9}));
    g.push("samplers",
           {{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9984}});
    g.push("samplers", {{"wrapT", 33071}, {"magFilter", 9729}});
    texture(g, image, 0);
    texture(g, image, 1);
    texture(g, image);
    Warnings w;
    const Scene s = load_quad(g, w);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.base_color_texture.sampler.wrap_s, Wrap::ClampToEdge);
    EXPECT_EQ(m.base_color_texture.sampler.wrap_t, Wrap::MirroredRepeat);
    EXPECT_TRUE(m.base_color_texture.sampler.nearest);
    EXPECT_EQ(m.metallic_roughness_texture.sampler.wrap_s, Wrap::Repeat);
    EXPECT_EQ(m.metallic_roughness_texture.sampler.wrap_t, Wrap::ClampToEdge);
    EXPECT_FALSE(m.metallic_roughness_texture.sampler.nearest);
    EXPECT_EQ(m.emissive_texture.sampler.wrap_s, Wrap::Repeat);  // no sampler
    EXPECT_EQ(m.emissive_texture.sampler.wrap_t, Wrap::Repeat);
    EXPECT_FALSE(m.emissive_texture.sampler.nearest);
    EXPECT_EQ(s.images.size(), 1u);
}

TEST(SceneTextures, TexCoordSetsAndTheTexcoord1Attribute) {
    Gltf g =
        quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}},
              {"emissiveTexture", {{"index", 0}}},
              {"normalTexture",
               {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 1}}}}}}}});
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    const std::vector<glm::vec2> uv1 = {{0.5f, 0.25f}, {2, 3}, {-1, 4}, {7, -8}};
    primitive(g)["attributes"]["TEXCOORD_1"] = g.vec2s(uv1);
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_EQ(s.materials[0].base_color_texture.texcoord, 1u);
    EXPECT_EQ(s.materials[0].emissive_texture.texcoord, 0u);
    EXPECT_EQ(s.materials[0].normal_texture.texcoord, 1u);  // the transform's override
    ASSERT_EQ(s.uvs1.size(), 6u);
    const uint16_t* corner = kQuadIndices.data();
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(s.uvs1[i], uv1[corner[i]]) << i;
        EXPECT_EQ(s.uvs[i], kQuadUvs[corner[i]]) << i;
    }
    // Without TEXCOORD_1: zeros.
    Gltf plain = quad();
    const Scene p = load_quad(plain, w);
    ASSERT_EQ(p.uvs1.size(), 6u);
    for (const glm::vec2& uv : p.uvs1) EXPECT_EQ(uv, glm::vec2(0.0f));
}

// The base colour texture's transform for a KHR_texture_transform object.
glm::mat3 transform_of(const json& transform) {
    Gltf g =
        quad(base_color({{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    g.doc()["extensionsRequired"] = {"KHR_texture_transform"};
    g.doc()["extensionsUsed"] = {"KHR_texture_transform"};
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
    return s.materials[0].base_color_texture.transform;
}

// Rows of a 3x3 matrix as written on paper, into glm's columns.
glm::mat3 rows(glm::vec3 r0, glm::vec3 r1, glm::vec3 r2) {
    return glm::transpose(glm::mat3(r0, r1, r2));
}

TEST(SceneTextures, TransformIdentityWithoutTheExtension) {
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    Warnings w;
    expect_mat3_near(load_quad(g, w).materials[0].base_color_texture.transform, glm::mat3(1.0f));
}

TEST(SceneTextures, TransformOffset) {
    const glm::mat3 m = transform_of({{"offset", {0.5, -0.25}}});
    expect_mat3_near(m, rows({1, 0, 0.5f}, {0, 1, -0.25f}, {0, 0, 1}));
    const glm::vec3 uv = m * glm::vec3(0.1f, 0.2f, 1.0f);
    EXPECT_NEAR(uv.x, 0.6f, 1e-6f);
    EXPECT_NEAR(uv.y, -0.05f, 1e-6f);
}

TEST(SceneTextures, TransformRotation) {
    // A quarter turn: u' = v, v' = -u, so (1, 0) goes to (0, -1), up in the image.
    expect_mat3_near(transform_of({{"rotation", std::numbers::pi / 2}}),
                     rows({0, 1, 0}, {-1, 0, 0}, {0, 0, 1}));
    // pi/6: cos = sqrt(3)/2, sin = 1/2.
    const float c = std::sqrt(3.0f) / 2.0f;
    expect_mat3_near(transform_of({{"rotation", std::numbers::pi / 6}}),
                     rows({c, 0.5f, 0}, {-0.5f, c, 0}, {0, 0, 1}));
}

TEST(SceneTextures, TransformScale) {
    expect_mat3_near(transform_of({{"scale", {2, 3}}}), rows({2, 0, 0}, {0, 3, 0}, {0, 0, 1}));
}

TEST(SceneTextures, TransformOffsetRotationScaleComposeAsTRS) {
    // T R S: scale (2, 3), then the quarter turn (u, v) -> (v, -u), then the offset.
    const glm::mat3 m = transform_of(
        {{"offset", {0.5, 0.25}}, {"rotation", std::numbers::pi / 2}, {"scale", {2, 3}}});
    expect_mat3_near(m, rows({0, 3, 0.5f}, {-2, 0, 0.25f}, {0, 0, 1}));
    const glm::vec3 uv = m * glm::vec3(0.1f, 0.2f, 1.0f);
    EXPECT_NEAR(uv.x, 1.1f, 1e-6f);
    EXPECT_NEAR(uv.y, 0.05f, 1e-6f);
}

// ---- Material fields ----------------------------------------------------------------------------

TEST(SceneTextures, AlphaTransmissionVolumeAndNormalScale) {
    Gltf g = quad(json::parse(R"({
        "alphaMode": "MASK", "alphaCutoff": 0.3,
        "normalTexture": {"index": 0, "scale": 0.7},
        "extensions": {
            "KHR_materials_transmission": {"transmissionFactor": 0.8,
                "transmissionTexture": {"index": 0, "texCoord": 1,
                    "extensions": {"KHR_texture_transform": {"scale": [2, 2]}}}},
            "KHR_materials_volume": {"thicknessFactor": 0.5, "attenuationDistance": 2.0,
                                     "attenuationColor": [0.5, 0.6, 0.7]}}})"));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    g.push("materials", {{"alphaMode", "BLEND"}});
    g.push("materials", json::object());
    g.doc()["extensionsRequired"] = {"KHR_materials_transmission", "KHR_materials_volume",
                                     "KHR_texture_transform"};
    g.doc()["extensionsUsed"] = g.doc()["extensionsRequired"];
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_TRUE(w.lines.empty()) << w.lines[0];
    const Material& m = s.materials[0];
    EXPECT_EQ(m.alpha_mode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.3f);
    EXPECT_FLOAT_EQ(m.normal_scale, 0.7f);
    EXPECT_TRUE(m.normal_texture.present());
    EXPECT_FLOAT_EQ(m.transmission, 0.8f);
    ASSERT_TRUE(m.transmission_texture.present());
    EXPECT_EQ(m.transmission_texture.texcoord, 1u);
    expect_mat3_near(m.transmission_texture.transform, rows({2, 0, 0}, {0, 2, 0}, {0, 0, 1}));
    EXPECT_FLOAT_EQ(m.thickness, 0.5f);
    EXPECT_FLOAT_EQ(m.attenuation_distance, 2.0f);
    expect_near(m.attenuation_color, {0.5f, 0.6f, 0.7f});
    EXPECT_EQ(s.materials[1].alpha_mode, AlphaMode::Blend);
    // The defaults: opaque, cutoff 0.5, no transmission, thin-walled, no absorption.
    const Material& d = s.materials[2];
    EXPECT_EQ(d.alpha_mode, AlphaMode::Opaque);
    EXPECT_FLOAT_EQ(d.alpha_cutoff, 0.5f);
    EXPECT_FLOAT_EQ(d.transmission, 0.0f);
    EXPECT_FALSE(d.transmission_texture.present());
    EXPECT_FLOAT_EQ(d.thickness, 0.0f);
    EXPECT_GE(d.attenuation_distance, 1e30f);
    expect_near(d.attenuation_color, {1, 1, 1});
    EXPECT_FLOAT_EQ(d.normal_scale, 1.0f);
    for (const TextureRef* t : {&d.base_color_texture, &d.metallic_roughness_texture,
                                &d.emissive_texture, &d.normal_texture})
        EXPECT_FALSE(t->present());
}

// ---- Tangents -----------------------------------------------------------------------------------

void expect_near4(glm::vec4 a, glm::vec4 b, float tolerance = 1e-5f) {
    expect_near(glm::vec3(a), glm::vec3(b), tolerance);
    EXPECT_EQ(a.w, b.w);
}

// The quad with a normal texture on uv set `set`, under `node` (a transform).
Gltf normal_mapped_quad(const json& node = json::object(), int set = 0) {
    Gltf g = quad({{"normalTexture", {{"index", 0}, {"texCoord", set}}}}, node);
    texture(g, view_image(g, png(1, 1, 3, {128, 128, 255})));
    return g;
}

TEST(SceneTangents, GivenTangentsAreTransformed) {
    std::vector<glm::vec4> t(4, glm::vec4(1, 0, 0, 1));
    Gltf g = normal_mapped_quad(
        {{"rotation", {0, 0, std::sin(std::numbers::pi / 4), std::cos(std::numbers::pi / 4)}}});
    primitive(g)["attributes"]["TANGENT"] =
        g.accessor(g.view(t.data(), t.size() * 16), kFloat, 4, "VEC4");
    Warnings w;
    const Scene s = load_quad(g, w);
    ASSERT_EQ(s.tangents.size(), 6u);
    // A quarter turn about +Z takes +X to +Y.
    for (const glm::vec4& tangent : s.tangents) expect_near4(tangent, {0, 1, 0, 1});
}

TEST(SceneTangents, MirroringNodeFlipsTheBitangentSign) {
    std::vector<glm::vec4> t(4, glm::vec4(1, 0, 0, 1));
    Gltf g = normal_mapped_quad({{"scale", {-1, 1, 1}}});
    primitive(g)["attributes"]["TANGENT"] =
        g.accessor(g.view(t.data(), t.size() * 16), kFloat, 4, "VEC4");
    Warnings w;
    const Scene s = load_quad(g, w);
    ASSERT_EQ(s.tangents.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
        expect_near4(s.tangents[i], {-1, 0, 0, -1});
        // The bitangent still points up the image (+Y: v falls along +Y, mirrored or not).
        const glm::vec3 bitangent =
            s.tangents[i].w * glm::cross(s.normals[i], glm::vec3(s.tangents[i]));
        expect_near(bitangent, {0, 1, 0});
    }
}

TEST(SceneTangents, GeneratedFromTheNormalTextureUvs) {
    Warnings w;
    const Scene s = load_quad(normal_mapped_quad(), w);
    ASSERT_EQ(s.tangents.size(), 6u);
    // u grows along +X; v falls along +Y, so w * cross(n, t) = +Y needs w = +1.
    for (const glm::vec4& t : s.tangents) expect_near4(t, {1, 0, 0, 1});
    // Mirrored u (u = 1 - x): t = -X, and cross(n, t) = -Y needs w = -1 to point up the image.
    Gltf g = normal_mapped_quad();
    const std::vector<glm::vec2> flipped = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
    primitive(g)["attributes"]["TEXCOORD_0"] = g.vec2s(flipped);
    for (const glm::vec4& t : load_quad(g, w).tangents) expect_near4(t, {-1, 0, 0, -1});
}

TEST(SceneTangents, GeneratedFromTexcoord1WhenTheNormalTextureUsesIt) {
    // TEXCOORD_1 turned a quarter: u1 = 1 - y grows along -Y, v1 = 1 - x falls along +X.
    Gltf g = normal_mapped_quad(json::object(), 1);
    const std::vector<glm::vec2> turned = {{1, 1}, {1, 0}, {0, 0}, {0, 1}};
    primitive(g)["attributes"]["TEXCOORD_1"] = g.vec2s(turned);
    Warnings w;
    // t = -Y; cross(+Z, -Y) = +X, which is where v1 falls: w = +1.
    for (const glm::vec4& t : load_quad(g, w).tangents) expect_near4(t, {0, -1, 0, 1});
}

TEST(SceneTangents, GeneratedUnderAMirroringNode) {
    Warnings w;
    const Scene s = load_quad(normal_mapped_quad({{"scale", {1, -1, 1}}}), w);
    ASSERT_EQ(s.tangents.size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
        expect_near4(s.tangents[i], {1, 0, 0, -1});
        // v now falls along -Y in the world: the bitangent follows it.
        const glm::vec3 bitangent =
            s.tangents[i].w * glm::cross(s.normals[i], glm::vec3(s.tangents[i]));
        expect_near(bitangent, {0, -1, 0});
    }
}

TEST(SceneTangents, OrthogonalToSmoothNormals) {
    // A bent strip: the shared vertices' normals lean, the tangents follow them.
    Gltf g = normal_mapped_quad();
    const std::vector<glm::vec3> normals = {
        glm::normalize(glm::vec3(-1, 0, 2)), glm::normalize(glm::vec3(1, 0, 2)),
        glm::normalize(glm::vec3(1, 1, 3)), glm::normalize(glm::vec3(-1, -1, 3))};
    primitive(g)["attributes"]["NORMAL"] = g.vec3s(normals);
    Warnings w;
    const Scene s = load_quad(g, w);
    for (size_t i = 0; i < s.tangents.size(); ++i) {
        EXPECT_NEAR(glm::length(glm::vec3(s.tangents[i])), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(glm::vec3(s.tangents[i]), s.normals[i]), 0.0f, 1e-5f);
        EXPECT_GT(s.tangents[i].x, 0.8f);  // still along +u
        EXPECT_EQ(s.tangents[i].w, 1.0f);
    }
}

TEST(SceneTangents, GivenTangentsAreOrthogonalisedToTheNormal) {
    std::vector<glm::vec4> t(4, glm::vec4(1, 0, 1, -1));
    Gltf g = normal_mapped_quad();
    primitive(g)["attributes"]["TANGENT"] =
        g.accessor(g.view(t.data(), t.size() * 16), kFloat, 4, "VEC4");
    Warnings w;
    for (const glm::vec4& tangent : load_quad(g, w).tangents) expect_near4(tangent, {1, 0, 0, -1});
}

TEST(SceneTangents, GenerateTangentsFollowsTheVertexNormals) {
    // Normals leaning towards +X: the tangent along +u leans away, (1, 0, -1) / sqrt 2.
    const std::vector<glm::vec3> normals(4, glm::normalize(glm::vec3(1, 0, 1)));
    const std::vector<uint32_t> corners(kQuadIndices.begin(), kQuadIndices.end());
    const float h = std::sqrt(0.5f);
    for (const glm::vec4& t : generate_tangents(kQuad, normals, kQuadUvs, corners))
        expect_near4(t, {h, 0, -h, 1});
    // Without normals, the face normal +Z.
    for (const glm::vec4& t : generate_tangents(kQuad, {}, kQuadUvs, corners))
        expect_near4(t, {1, 0, 0, 1});
}

TEST(SceneTangents, AnyOrthogonalTangentWithoutANormalTextureOrUvs) {
    // No normal texture: nothing asks for a uv frame.
    Gltf tilted;
    const int material = emissive_material(tilted);
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0.2f, 0.5f}, {0.3f, 1, -0.4f}};
    tilted.scene(
        {tilted.node({{"mesh", tilted.mesh({{"POSITION", tilted.vec3s(p)}}, -1, material)}})});
    // A normal texture, but every uv the same: no usable parametrisation.
    Gltf flat_uv = normal_mapped_quad();
    primitive(flat_uv)["attributes"]["TEXCOORD_0"] =
        flat_uv.vec2s(std::vector<glm::vec2>(4, {0.5f, 0.5f}));
    for (const Gltf* g : {&tilted, &flat_uv}) {
        Warnings w;
        const Scene s = load_quad(*g, w);
        ASSERT_EQ(s.tangents.size(), s.normals.size());
        for (size_t i = 0; i < s.tangents.size(); ++i) {
            EXPECT_NEAR(glm::length(glm::vec3(s.tangents[i])), 1.0f, 1e-5f);
            EXPECT_NEAR(glm::dot(glm::vec3(s.tangents[i]), s.normals[i]), 0.0f, 1e-5f);
            EXPECT_EQ(s.tangents[i].w, 1.0f);
        }
    }
}

// ---- Warnings -----------------------------------------------------------------------------------

TEST(SceneTexturesWarnings, TextureWithoutImageSourceWarnsOnce) {
    Gltf g = quad({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                   {"emissiveTexture", {{"index", 0}}}});
    g.push("textures", json::object());
    g.push("materials", base_color({{"index", 0}}));
    Warnings w;
    const Scene s = load_quad(g, w);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("texture 0 has no image source"), std::string::npos) << w.lines[0];
    EXPECT_FALSE(s.materials[0].base_color_texture.present());
    EXPECT_FALSE(s.materials[1].base_color_texture.present());
    EXPECT_TRUE(s.images.empty());
}

TEST(SceneTexturesWarnings, MorphTargetsAndSkinsLoadAtBindPose) {
    Gltf g = quad();
    const std::vector<glm::vec3> offsets(4, glm::vec3(0, 0, 5));
    primitive(g)["targets"] = {{{"POSITION", g.vec3s(offsets)}}};
    g.doc()["nodes"][0]["skin"] = 0;
    const glm::mat4 identity(1.0f);
    // tinygltf 2.7 insists on inverseBindMatrices, which the spec makes optional.
    g.push("skins",
           {{"joints", {0}},
            {"inverseBindMatrices", g.accessor(g.view(&identity, 64), kFloat, 1, "MAT4")}});
    g.doc()["nodes"].push_back({{"mesh", 0}});
    g.doc()["scenes"][0]["nodes"].push_back(1);
    Warnings w;
    const Scene s = load_quad(g, w);
    EXPECT_EQ(w.lines.size(), 2u);
    EXPECT_EQ(w.count("1 primitive(s) have morph targets"), 1u);
    EXPECT_EQ(w.count("1 skinned mesh node(s)"), 1u);
    for (const glm::vec3& p : s.positions) EXPECT_EQ(p.z, 0.0f);  // the base shape
}

TEST(SceneTexturesWarnings, ThicknessTextureIsNotSupported) {
    Gltf g = quad({{"extensions",
                    {{"KHR_materials_volume",
                      {{"thicknessFactor", 1}, {"thicknessTexture", {{"index", 0}}}}}}}});
    Warnings w;
    load_quad(g, w);
    ASSERT_EQ(w.lines.size(), 1u);
    EXPECT_NE(w.lines[0].find("thicknessTexture is not supported"), std::string::npos)
        << w.lines[0];
}

// ---- Bad input: one line naming the problem -----------------------------------------------------

TEST(SceneTexturesBadInput, TextureIndexOutOfRange) {
    Gltf g = quad(base_color({{"index", 5}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    expect_gltf_error(g, "baseColorTexture: texture 5 does not exist (the file has 1)");
    Gltf t = quad({{"extensions",
                    {{"KHR_materials_transmission", {{"transmissionTexture", {{"index", 3}}}}}}}});
    expect_gltf_error(t, "transmissionTexture: texture 3 does not exist");
    Gltf n =
        quad({{"extensions",
               {{"KHR_materials_transmission", {{"transmissionTexture", {{"texCoord", 0}}}}}}}});
    expect_gltf_error(n, "transmissionTexture has no \"index\", which glTF requires");
}

TEST(SceneTexturesBadInput, SamplerIndexOutOfRange) {
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})), 3);
    expect_gltf_error(g, "texture 0: sampler 3 does not exist (the file has 0)");
}

TEST(SceneTexturesBadInput, ImageIndexOutOfRange) {
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, 4);
    expect_gltf_error(g, "texture 0: image 4 does not exist (the file has 0)");
}

TEST(SceneTexturesBadInput, BadSamplerValues) {
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})), 0);
    g.push("samplers", {{"wrapS", 1234}});
    expect_gltf_error(g, "sampler 0: wrapS 1234 is not REPEAT, CLAMP_TO_EDGE or MIRRORED_REPEAT");
    g.doc()["samplers"][0] = {{"magFilter", 9984}};
    expect_gltf_error(g, "sampler 0: magFilter 9984 is not NEAREST or LINEAR");
}

TEST(SceneTexturesBadInput, ImageThatFailsToDecode) {
    const std::string good = png(4, 4, 3, ramp(48));
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, view_image(g, good.substr(0, 40)));  // the header, then nothing
    expect_gltf_error(g, "texture 0: image 0: cannot decode the PNG");
    Gltf j = quad(base_color({{"index", 0}}));
    texture(j, data_uri_image(j, jpeg(8, 8, 3, ramp(192)).substr(0, 30), "image/jpeg"));
    expect_gltf_error(j, "image 0: cannot decode the JPEG");
    Gltf other = quad(base_color({{"index", 0}}));
    texture(other, view_image(other, "GIF89a and so on"));
    expect_gltf_error(other, "image 0: not a PNG or JPEG image");
}

// A Huffman table of more than 256 codes is refused before stb_image (2.27 writes past its
// table on one) sees it.
TEST(SceneTexturesBadInput, JpegHuffmanTableOfMoreThan256Codes) {
    std::string bad = jpeg(8, 8, 3, ramp(192));
    const size_t dht = bad.find("\xFF\xC4");
    ASSERT_NE(dht, std::string::npos);
    for (size_t k = 1; k <= 16; ++k) bad[dht + 4 + k] = char(0x20);  // 16 x 32 = 512 codes
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, data_uri_image(g, bad, "image/jpeg"));
    expect_gltf_error(g, "image 0: the JPEG has a Huffman table of 512 codes, more than 256");
}

TEST(SceneTexturesBadInput, ImageBufferViewPastItsBuffer) {
    Gltf g = quad(base_color({{"index", 0}}));
    const int image = view_image(g, png(1, 1, 3, {9, 9, 9}));
    texture(g, image);
    g.doc()["bufferViews"][g.doc()["images"][image]["bufferView"].get<int>()]["byteLength"] = 1
                                                                                              << 20;
    expect_gltf_error(g, "texture 0: image 0: bufferView 4 (bytes ");
    expect_gltf_error(g, "reaches past the end of buffer 0");
}

TEST(SceneTexturesBadInput, MissingExternalImage) {
    TempDir dir;
    Gltf g = quad(base_color({{"index", 0}}));
    texture(g, g.push("images", {{"uri", "missing.png"}, {"name", "albedo"}}));
    const std::string path = dir.write("s.gltf", g.text());
    const std::string message = expect_error(path, "image 0 'albedo': ");
    EXPECT_NE(message.find(dir.path("missing.png") + ": file not found"), std::string::npos)
        << message;
    // The URI's escapes are decoded in the path the message names.
    g.doc()["images"][0]["uri"] = "missing%20file.png";
    expect_error(dir.write("s.gltf", g.text()), dir.path("missing file.png") + ": file not found");
    g.doc()["images"][0]["uri"] = "missing.png";
    dir.write("s.gltf", g.text());
    // A folder where the image should be.
    std::filesystem::create_directory(dir.path("missing.png"));
    expect_error(path, "missing.png: is a directory");
}

TEST(SceneTexturesBadInput, TexCoordBeyondOne) {
    Gltf g = quad(base_color({{"index", 0}, {"texCoord", 2}}));
    texture(g, view_image(g, png(1, 1, 3, {9, 9, 9})));
    expect_gltf_error(g, "baseColorTexture: texCoord 2 (TEXCOORD_2) is not supported");
    g.doc()["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {
        {"index", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", 3}}}}}};
    expect_gltf_error(g, "texCoord 3 (TEXCOORD_3) is not supported");
}

TEST(SceneTexturesBadInput, AbsurdImageDimensions) {
    Gltf wide = quad(base_color({{"index", 0}}));
    texture(wide, view_image(wide, png_header_only(40000, 1)));
    expect_gltf_error(wide, "image 0: the PNG is 40000 x 1 pixels, more than the limit of 32768");
    Gltf huge = quad(base_color({{"index", 0}}));
    texture(huge, view_image(huge, png_header_only(1u << 30, 1u << 30)));
    expect_gltf_error(huge, "texture 0: image 0: ");
    // 1024 x 1024 x 4 bytes do not fit a 2 MB budget: refused before decoding.
    Gltf big = quad(base_color({{"index", 0}}));
    texture(big, view_image(big, png_header_only(1024, 1024)));
    LoadOptions small;
    small.max_bytes = 2 << 20;
    expect_gltf_error(
        big,
        "image 0: the 1024 x 1024 PNG needs 4194304 bytes, more than the loader's memory limit",
        small);
}

TEST(SceneTexturesBadInput, MalformedMaterialFields) {
    Gltf mode = quad({{"alphaMode", "CUTOUT"}});
    expect_gltf_error(mode, "alphaMode 'CUTOUT' is not OPAQUE, MASK or BLEND");
    Gltf offset = quad(base_color(
        {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {1, 2, 3}}}}}}}));
    texture(offset, view_image(offset, png(1, 1, 3, {9, 9, 9})));
    expect_gltf_error(offset, "KHR_texture_transform: offset must be two finite numbers");
    Gltf rotation = quad(base_color(
        {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"rotation", "a lot"}}}}}}));
    texture(rotation, view_image(rotation, png(1, 1, 3, {9, 9, 9})));
    expect_gltf_error(rotation, "KHR_texture_transform: rotation is not a finite number");
}

}  // namespace
}  // namespace vkskel
