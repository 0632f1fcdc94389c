// shared/texture.h on the CPU, against values worked out by hand: wrap modes, nearest and
// bilinear filtering (weights, edges), the sRGB curve, KHR_texture_transform, the uv set, the
// textured material's channels, alpha MASK / BLEND, and normal mapping.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "shared/rng.h"
#include "shared/texture.h"

namespace vkskel::shared {
namespace {

// A w x h image whose texel (x, y) has red = 10 x + 100 y (codes), green = 7, blue = 200,
// alpha = 50 y + 5; after it, a second 1 x 1 image.
struct TestTextures {
    std::vector<uint8_t> texels;
    std::vector<TextureSlot> slots;
    TextureView view() const { return {slots.data(), texels.data()}; }
};

uint8_t red_code(int x, int y) {
    return uint8_t(10 * x + 100 * y);
}

TestTextures make_textures(uint32_t w, uint32_t h, uint32_t flags) {
    TestTextures t;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            t.texels.insert(t.texels.end(),
                            {red_code(int(x), int(y)), 7, 200, uint8_t(50 * y + 5)});
    t.texels.insert(t.texels.end(), {255, 128, 0, 255});
    TextureSlot s;
    s.image = uvec4(0u, w, h, flags);
    s.transform_u = vec4(1.0f, 0.0f, 0.0f, 0.0f);
    s.transform_v = vec4(0.0f, 1.0f, 0.0f, 0.0f);
    t.slots.push_back(s);
    s.image = uvec4(w * h, 1u, 1u, TEXTURE_SRGB);
    t.slots.push_back(s);
    return t;
}

uint32_t wrap_flags(uint32_t s, uint32_t t) {
    return s | (t << TEXTURE_WRAP_T_SHIFT);
}

// The red channel of texel (x, y) as the sampler returns it (linear: no sRGB flag).
float red(int x, int y) {
    return float(red_code(x, y)) / 255.0f;
}

float sample_red(const TestTextures& t, vec2 uv) {
    return texture_sample(t.view(), t.slots[0], uv, vec2(0.0f)).x;
}

TEST(TextureWrap, FoldsIndicesAsGltfSays) {
    // Repeat: -1 is the last texel, size the first.
    EXPECT_EQ(texture_wrap(-1, 4, TEXTURE_WRAP_REPEAT), 3);
    EXPECT_EQ(texture_wrap(4, 4, TEXTURE_WRAP_REPEAT), 0);
    EXPECT_EQ(texture_wrap(2, 4, TEXTURE_WRAP_REPEAT), 2);
    // Clamp: the edge texels.
    EXPECT_EQ(texture_wrap(-3, 4, TEXTURE_WRAP_CLAMP), 0);
    EXPECT_EQ(texture_wrap(9, 4, TEXTURE_WRAP_CLAMP), 3);
    // Mirrored repeat: period 2 size, the second half backwards; -1 mirrors to 0.
    EXPECT_EQ(texture_wrap(-1, 4, TEXTURE_WRAP_MIRRORED), 0);
    EXPECT_EQ(texture_wrap(4, 4, TEXTURE_WRAP_MIRRORED), 3);
    EXPECT_EQ(texture_wrap(7, 4, TEXTURE_WRAP_MIRRORED), 0);
    EXPECT_EQ(texture_wrap(8, 4, TEXTURE_WRAP_MIRRORED), 0);
}

TEST(TextureWrap, ReducesCoordinates) {
    EXPECT_FLOAT_EQ(texture_reduce(2.25f, TEXTURE_WRAP_REPEAT), 0.25f);
    EXPECT_FLOAT_EQ(texture_reduce(-0.25f, TEXTURE_WRAP_REPEAT), 0.75f);
    EXPECT_FLOAT_EQ(texture_reduce(-0.25f, TEXTURE_WRAP_MIRRORED), 1.75f);
    EXPECT_FLOAT_EQ(texture_reduce(5.5f, TEXTURE_WRAP_MIRRORED), 1.5f);
    EXPECT_FLOAT_EQ(texture_reduce(7.0f, TEXTURE_WRAP_CLAMP), 2.0f);
    EXPECT_FLOAT_EQ(texture_reduce(NAN, TEXTURE_WRAP_REPEAT), 0.0f);
    EXPECT_FLOAT_EQ(texture_reduce(INFINITY, TEXTURE_WRAP_MIRRORED), 0.0f);
    EXPECT_FLOAT_EQ(texture_reduce(1e20f, TEXTURE_WRAP_REPEAT), 0.0f);
}

TEST(TextureNearest, PicksTheTexelUnderUv) {
    TestTextures t = make_textures(4, 2, TEXTURE_NEAREST);
    EXPECT_FLOAT_EQ(sample_red(t, vec2(0.1f, 0.2f)), red(0, 0));  // (0, 0) is the top-left
    EXPECT_FLOAT_EQ(sample_red(t, vec2(0.9f, 0.7f)), red(3, 1));
    EXPECT_FLOAT_EQ(sample_red(t, vec2(0.26f, 0.0f)), red(1, 0));
    EXPECT_FLOAT_EQ(sample_red(t, vec2(1.1f, -0.2f)), red(0, 1));  // repeat
}

TEST(TextureNearest, WrapModesPerAxis) {
    TestTextures clamp =
        make_textures(4, 2, TEXTURE_NEAREST | wrap_flags(TEXTURE_WRAP_CLAMP, TEXTURE_WRAP_CLAMP));
    EXPECT_FLOAT_EQ(sample_red(clamp, vec2(1.5f, -3.0f)), red(3, 0));
    EXPECT_FLOAT_EQ(sample_red(clamp, vec2(-0.5f, 9.0f)), red(0, 1));
    TestTextures mirror = make_textures(
        4, 2, TEXTURE_NEAREST | wrap_flags(TEXTURE_WRAP_MIRRORED, TEXTURE_WRAP_REPEAT));
    EXPECT_FLOAT_EQ(sample_red(mirror, vec2(1.1f, 0.0f)), red(3, 0));   // mirror of 0.9
    EXPECT_FLOAT_EQ(sample_red(mirror, vec2(-0.1f, 0.0f)), red(0, 0));  // mirror of 0.1
    EXPECT_FLOAT_EQ(sample_red(mirror, vec2(2.3f, 0.0f)), red(1, 0));   // period 2
    EXPECT_FLOAT_EQ(sample_red(mirror, vec2(1.6f, 1.6f)), red(1, 1));   // t repeats: 0.6
}

TEST(TextureBilinear, WeightsTheFourTexelsAround) {
    TestTextures t = make_textures(4, 2, 0u);
    // At a texel centre: that texel.
    EXPECT_NEAR(sample_red(t, vec2(2.5f / 4.0f, 0.5f / 2.0f)), red(2, 0), 1e-6f);
    // u = 0.3 -> x = 0.7 between texels 0 and 1; v = 0.6 -> y = 0.7 between rows 0 and 1.
    float expected = 0.3f * 0.3f * red(0, 0) + 0.7f * 0.3f * red(1, 0) + 0.3f * 0.7f * red(0, 1) +
                     0.7f * 0.7f * red(1, 1);
    EXPECT_NEAR(sample_red(t, vec2(0.3f, 0.6f)), expected, 1e-6f);
    // Alpha is filtered the same way.
    vec4 c = texture_sample(t.view(), t.slots[0], vec2(0.3f, 0.6f), vec2(0.0f));
    EXPECT_NEAR(c.w, (0.3f * 5.0f + 0.7f * 55.0f) / 255.0f, 1e-6f);
}

TEST(TextureBilinear, EdgesFollowTheWrapMode) {
    // u = 0.05 -> x = -0.3: texel -1 with weight 0.3, texel 0 with 0.7; v at row 0's centre.
    vec2 uv(0.05f, 0.25f);
    TestTextures repeat = make_textures(4, 2, 0u);
    EXPECT_NEAR(sample_red(repeat, uv), 0.3f * red(3, 0) + 0.7f * red(0, 0), 1e-6f);
    TestTextures clamp = make_textures(4, 2, wrap_flags(TEXTURE_WRAP_CLAMP, TEXTURE_WRAP_CLAMP));
    EXPECT_NEAR(sample_red(clamp, uv), red(0, 0), 1e-6f);
    TestTextures mirror =
        make_textures(4, 2, wrap_flags(TEXTURE_WRAP_MIRRORED, TEXTURE_WRAP_MIRRORED));
    EXPECT_NEAR(sample_red(mirror, uv), red(0, 0), 1e-6f);
    // v = 0 -> y = -0.5: rows -1 and 0 half each; repeat takes row 1, clamp row 0 twice.
    EXPECT_NEAR(sample_red(repeat, vec2(0.125f, 0.0f)), 0.5f * red(0, 1) + 0.5f * red(0, 0), 1e-6f);
    EXPECT_NEAR(sample_red(clamp, vec2(0.125f, 0.0f)), red(0, 0), 1e-6f);
}

TEST(TextureSrgb, ExactPiecewiseCurve) {
    EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
    EXPECT_FLOAT_EQ(srgb_to_linear(0.04045f), 0.04045f / 12.92f);  // the linear segment's end
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.2140411f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(0.04f), 0.04f / 12.92f, 1e-9f);
    EXPECT_NEAR(srgb_to_linear(0.8f), std::pow((0.8 + 0.055) / 1.055, 2.4), 1e-6);
}

TEST(TextureSrgb, DecodesColourNotAlpha) {
    TestTextures t = make_textures(4, 2, 0u);
    vec4 c = texture_sample(t.view(), t.slots[1], vec2(0.3f), vec2(0.0f));  // the sRGB 1 x 1 image
    EXPECT_FLOAT_EQ(c.x, 1.0f);
    EXPECT_NEAR(c.y, srgb_to_linear(128.0f / 255.0f), 1e-7f);
    EXPECT_NEAR(c.y, 0.2158605f, 1e-6f);
    EXPECT_FLOAT_EQ(c.z, 0.0f);
    EXPECT_FLOAT_EQ(c.w, 1.0f);
    // Bilinear filtering mixes decoded texels: 0.5 (decode 0) + 0.5 (decode 1) != decode(0.5).
    TestTextures two;
    two.texels = {0, 0, 0, 255, 255, 255, 255, 255};
    TextureSlot s;
    s.image = uvec4(0u, 2u, 1u, TEXTURE_SRGB | wrap_flags(TEXTURE_WRAP_CLAMP, TEXTURE_WRAP_CLAMP));
    s.transform_u = vec4(1.0f, 0.0f, 0.0f, 0.0f);
    s.transform_v = vec4(0.0f, 1.0f, 0.0f, 0.0f);
    two.slots = {s};
    EXPECT_NEAR(texture_sample(two.view(), s, vec2(0.5f, 0.5f), vec2(0.0f)).x, 0.5f, 1e-6f);
}

TEST(TextureTransform, RowsMapUv) {
    TextureSlot s;
    // u' = 2 u + 0.25, v' = -v + 1 (scale, offset, flip).
    s.transform_u = vec4(2.0f, 0.0f, 0.25f, 0.0f);
    s.transform_v = vec4(0.0f, -1.0f, 1.0f, 0.0f);
    vec2 t = texture_transform(s, vec2(0.1f, 0.3f));
    EXPECT_FLOAT_EQ(t.x, 0.45f);
    EXPECT_FLOAT_EQ(t.y, 0.7f);
    // A quarter turn: u' = v, v' = -u.
    s.transform_u = vec4(0.0f, 1.0f, 0.0f, 0.0f);
    s.transform_v = vec4(-1.0f, 0.0f, 0.0f, 0.0f);
    t = texture_transform(s, vec2(0.1f, 0.3f));
    EXPECT_FLOAT_EQ(t.x, 0.3f);
    EXPECT_FLOAT_EQ(t.y, -0.1f);
    // The sampler applies it before the lookup: texel (1, 1) of a 4 x 2 image via uv (0, 0).
    TestTextures n = make_textures(4, 2, TEXTURE_NEAREST);
    n.slots[0].transform_u = vec4(1.0f, 0.0f, 0.3f, 0.0f);
    n.slots[0].transform_v = vec4(0.0f, 1.0f, 0.6f, 0.0f);
    EXPECT_FLOAT_EQ(sample_red(n, vec2(0.0f)), red(1, 1));
}

TEST(TextureUvSet, Texcoord1FlagPicksTheSecondSet) {
    TestTextures t = make_textures(4, 2, TEXTURE_NEAREST);
    vec2 uv0(0.1f, 0.1f), uv1(0.9f, 0.9f);
    EXPECT_FLOAT_EQ(texture_sample(t.view(), t.slots[0], uv0, uv1).x, red(0, 0));
    t.slots[0].image.w |= TEXTURE_TEXCOORD1;
    EXPECT_FLOAT_EQ(texture_sample(t.view(), t.slots[0], uv0, uv1).x, red(3, 1));
}

Material plain_material() {
    Material m;
    m.base_color = vec4(0.5f, 1.0f, 0.25f, 0.8f);
    m.emission = vec4(2.0f, 3.0f, 4.0f, 1.0f);
    m.specular = vec4(1.0f);
    m.params = vec4(0.6f, 0.9f, 1.5f, uintBitsToFloat(0u));
    m.transmission = vec4(0.0f, 0.5f, 0.0f, 0.0f);
    m.attenuation = vec4(0.0f);
    m.textures = uvec4(INVALID_INDEX);
    m.textures2 = uvec4(INVALID_INDEX);
    return m;
}

TEST(TexturedMaterial, FactorsAloneWithoutTextures) {
    TestTextures t = make_textures(4, 2, 0u);
    Material m = textured_material(t.view(), plain_material(), vec2(0.3f), vec2(0.0f));
    EXPECT_EQ(m.base_color, plain_material().base_color);
    EXPECT_EQ(m.params, plain_material().params);
    EXPECT_EQ(m.emission, plain_material().emission);
}

TEST(TexturedMaterial, ChannelsGoWhereGltfSays) {
    // Slot 0: linear 4 x 2 (red, green 7, blue 200, alpha); slot 1: sRGB (1, 128, 0, 1).
    TestTextures t = make_textures(4, 2, TEXTURE_NEAREST);
    Material m = plain_material();
    m.textures = uvec4(1u, 0u, 1u, INVALID_INDEX);  // base colour, metallic-roughness, emissive
    Material r = textured_material(t.view(), m, vec2(0.6f, 0.8f), vec2(0.0f));  // texel (2, 1)
    float half = srgb_to_linear(128.0f / 255.0f);
    EXPECT_NEAR(r.base_color.x, 0.5f * 1.0f, 1e-6f);
    EXPECT_NEAR(r.base_color.y, 1.0f * half, 1e-6f);
    EXPECT_NEAR(r.base_color.z, 0.0f, 1e-6f);
    EXPECT_NEAR(r.base_color.w, 0.8f, 1e-6f);
    // Metallic from blue, roughness from green.
    EXPECT_NEAR(r.params.x, 0.6f * 200.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(r.params.y, 0.9f * 7.0f / 255.0f, 1e-6f);
    EXPECT_EQ(r.params.z, m.params.z);
    EXPECT_NEAR(r.emission.x, 2.0f, 1e-6f);
    EXPECT_NEAR(r.emission.y, 3.0f * half, 1e-6f);
    EXPECT_NEAR(r.emission.z, 0.0f, 1e-6f);
    EXPECT_EQ(r.emission.w, 1.0f);  // the normal scale stays
    vec3 e = textured_emission(t.view(), m, vec2(0.6f, 0.8f), vec2(0.0f));
    EXPECT_NEAR(e.y, 3.0f * half, 1e-6f);
}

TEST(MaterialAlpha, FactorTimesTextureAlphaNeverDecoded) {
    TestTextures t = make_textures(4, 2, TEXTURE_NEAREST | TEXTURE_SRGB);
    Material m = plain_material();
    EXPECT_FLOAT_EQ(material_alpha(t.view(), m, vec2(0.6f, 0.8f), vec2(0.0f)), 0.8f);
    m.textures.x = 0u;
    EXPECT_NEAR(material_alpha(t.view(), m, vec2(0.6f, 0.8f), vec2(0.0f)), 0.8f * 55.0f / 255.0f,
                1e-6f);
}

TEST(MaterialAlpha, MaskBlendAndOpaque) {
    Material m = plain_material();
    EXPECT_TRUE(material_alpha_accepts(m, 0.0f, 0.9f));  // opaque
    EXPECT_EQ(material_coverage(m, 0.0f), 1.0f);
    m.params.w = uintBitsToFloat(MATERIAL_ALPHA_MASK);
    EXPECT_TRUE(material_alpha_accepts(m, 0.5f, 0.99f));  // at the cutoff: opaque
    EXPECT_FALSE(material_alpha_accepts(m, 0.49f, 0.0f));
    EXPECT_EQ(material_coverage(m, 0.5f), 1.0f);
    EXPECT_EQ(material_coverage(m, 0.49f), 0.0f);
    m.params.w = uintBitsToFloat(MATERIAL_ALPHA_BLEND | MATERIAL_DOUBLE_SIDED);
    EXPECT_TRUE(material_alpha_accepts(m, 0.3f, 0.29f));
    EXPECT_FALSE(material_alpha_accepts(m, 0.3f, 0.3f));
    EXPECT_FLOAT_EQ(material_coverage(m, 0.3f), 0.3f);
}

// BLEND's stochastic opacity with the renderer's hash: the fraction of rays that stop is alpha
// (binomial, within 5 standard deviations).
TEST(MaterialAlpha, BlendStopsAFractionAlphaOfRays) {
    Material m = plain_material();
    m.params.w = uintBitsToFloat(MATERIAL_ALPHA_BLEND);
    const int n = 200000;
    const float alpha = 0.37f;
    int stopped = 0;
    for (int i = 0; i < n; ++i)
        stopped +=
            material_alpha_accepts(m, alpha, rng_float(9u, uint(i), 3u, 1u, 0x80000000u | 12345u));
    double sigma = std::sqrt(n * alpha * (1.0 - alpha));
    EXPECT_NEAR(stopped, n * alpha, 5.0 * sigma);
}

TEST(NormalMap, FlatTexelKeepsTheNormal) {
    vec3 n = normalize(vec3(0.1f, 0.2f, 1.0f));
    vec3 m = normal_mapped(n, vec4(1.0f, 0.0f, 0.0f, 1.0f), vec3(0.5f, 0.5f, 1.0f), 1.0f);
    EXPECT_NEAR(length(m - n), 0.0f, 1e-6f);
}

TEST(NormalMap, TangentFrameAndScale) {
    vec3 n(0.0f, 0.0f, 1.0f);
    // +x in the texel: along the tangent (made orthogonal to n).
    vec3 m = normal_mapped(n, vec4(1.0f, 0.0f, 0.5f, 1.0f), vec3(1.0f, 0.5f, 0.5f), 1.0f);
    EXPECT_NEAR(length(m - vec3(1.0f, 0.0f, 0.0f)), 0.0f, 1e-6f);
    // +y: along B = sign n x t; sign -1 turns it.
    m = normal_mapped(n, vec4(1.0f, 0.0f, 0.0f, 1.0f), vec3(0.5f, 1.0f, 0.5f), 1.0f);
    EXPECT_NEAR(length(m - vec3(0.0f, 1.0f, 0.0f)), 0.0f, 1e-6f);
    m = normal_mapped(n, vec4(1.0f, 0.0f, 0.0f, -1.0f), vec3(0.5f, 1.0f, 0.5f), 1.0f);
    EXPECT_NEAR(length(m - vec3(0.0f, -1.0f, 0.0f)), 0.0f, 1e-6f);
    // normalTexture.scale scales xy: (1, 0, 1) * (0.5, 0.5, 1) -> (0.5, 0, 1).
    m = normal_mapped(n, vec4(1.0f, 0.0f, 0.0f, 1.0f), vec3(1.0f, 0.5f, 1.0f), 0.5f);
    EXPECT_NEAR(length(m - normalize(vec3(0.5f, 0.0f, 1.0f))), 0.0f, 1e-6f);
}

TEST(NormalMap, DegenerateTangentKeepsTheNormal) {
    vec3 n(0.0f, 0.0f, 1.0f);
    vec3 m = normal_mapped(n, vec4(0.0f, 0.0f, 2.0f, 1.0f), vec3(1.0f, 0.5f, 0.5f), 1.0f);
    EXPECT_EQ(m, n);
}

}  // namespace
}  // namespace vkskel::shared
