// Textures on the device, in scenes built by hand and rendered in process: an emissive texture
// seen by the camera gives its texels pixel for pixel (glTF uv (0, 0) at the image's top-left);
// bilinear filtering with wrap modes and KHR_texture_transform agrees with the CPU sampler; a
// base-colour texture under a uniform background gives albedo x background; a textured emitter
// lights a plane as its texels say, with NEE on and off; a normal texture tilts the shading
// normal in the tangent frame (sign and scale included), but never below the surface.
#include <cmath>

#include <gtest/gtest.h>

#include "in_process.h"
#include "shared/texture.h"

namespace vkskel::test {
namespace {

const uint32_t SIZE = 64;

// A 4 x 4 sRGB image with a different colour in every texel.
std::vector<uint8_t> colour_texels() {
    std::vector<uint8_t> rgba;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            rgba.insert(rgba.end(),
                        {uint8_t(40 * x + 20), uint8_t(60 * y + 10), uint8_t(255 - 50 * x), 255});
    return rgba;
}

glm::vec3 decoded(const std::vector<uint8_t>& rgba, int width, int x, int y) {
    const uint8_t* t = &rgba[4 * size_t(y * width + x)];
    return {shared::srgb_to_linear(t[0] / 255.0f), shared::srgb_to_linear(t[1] / 255.0f),
            shared::srgb_to_linear(t[2] / 255.0f)};
}

// The camera at the origin looking down -z with a 90 degree field: the plane z = -1 fills the
// view over x, y in [-1, 1].
Camera front_camera() {
    return look_at(glm::vec3(0.0f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), float(M_PI / 2));
}

// A quad on z = -1 twice the view's size, facing the camera, with uvs such that the view shows
// uv [0, 1]^2: u = (x + 1) / 2, v = (1 - y) / 2 (v grows downward, as glTF's).
void add_view_quad(SceneBuilder& b, uint32_t material) {
    b.quad(material, {-2, -2, -1}, {2, -2, -1}, {2, 2, -1}, {-2, 2, -1}, {-0.5f, 1.5f},
           {1.5f, 1.5f}, {1.5f, -0.5f}, {-0.5f, -0.5f});
}

// The view quad's uv where a camera ray meets it.
glm::vec2 view_uv(glm::vec3 d) {
    glm::vec3 p = d / -d.z;
    return {0.5f * (p.x + 1.0f), 0.5f * (1.0f - p.y)};
}

TextureRef nearest_texture(int32_t image) {
    TextureRef t;
    t.image = image;
    t.sampler.nearest = true;
    return t;
}

// Texel (x, y) covers pixels [16 x, 16 x + 16) x [16 y, 16 y + 16): each pixel is the decoded
// texel times the emissive factor, exactly.
TEST(Textures, EmissiveTexelsSeenByCamera) {
    SceneBuilder b;
    std::vector<uint8_t> rgba = colour_texels();
    Material m = emitter(glm::vec3(1.0f, 2.0f, 0.5f));
    m.emissive_texture = nearest_texture(b.image(4, 4, rgba));
    add_view_quad(b, b.material(m));
    RenderOptions options;
    options.spp = 4;
    Image image = render_in_process(b.scene, front_camera(), options);
    Image expected = expected_image(front_camera(), SIZE, SIZE, 1, [&](glm::vec3 d) {
        glm::vec2 uv = view_uv(d);
        return glm::vec3(1.0f, 2.0f, 0.5f) * decoded(rgba, 4, int(uv.x * 4), int(uv.y * 4));
    });
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x) {
            glm::vec3 texel =
                glm::vec3(1.0f, 2.0f, 0.5f) * decoded(rgba, 4, int(x / 16), int(y / 16));
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(image.rgb[3 * (y * SIZE + x) + c], texel[c], 2e-4f * texel[c] + 1e-6f)
                    << "pixel " << x << "," << y << " channel " << c;
        }
    expect_matches(image, options.spp, expected);
}

// Bilinear filtering, mirrored repeat along s, clamp along t and a rotating, scaling,
// offsetting KHR_texture_transform, through TEXCOORD_1: the device agrees with texture.h on
// the CPU, integrated over each pixel.
TEST(Textures, BilinearTransformAndWrapAgreeWithTheCpuSampler) {
    SceneBuilder b;
    std::vector<uint8_t> rgba = {200, 10,  30,  255, 20, 220, 40, 255, 60,  70, 250, 255,
                                 250, 250, 250, 255, 0,  0,   0,  255, 128, 64, 32,  255};
    Material m = emitter(glm::vec3(1.0f));
    TextureRef& t = m.emissive_texture;
    t.image = b.image(3, 2, rgba);
    t.sampler = {Wrap::MirroredRepeat, Wrap::ClampToEdge, false};
    t.texcoord = 1;
    float r = 0.4f;
    t.transform = glm::mat3(glm::vec3(1.7f * std::cos(r), -1.7f * std::sin(r), 0.0f),
                            glm::vec3(0.8f * std::sin(r), 0.8f * std::cos(r), 0.0f),
                            glm::vec3(-0.3f, 0.2f, 1.0f));
    add_view_quad(b, b.material(m));
    // The CPU reads the same slots and texels the device gets.
    Bvh bvh = build_bvh(b.scene.positions);
    GpuScene gpu = build_gpu_scene(b.scene, bvh);
    shared::TextureView view{gpu.texture_slots.data(), gpu.texels.data()};
    RenderOptions options;
    options.spp = 16;
    Image image = render_in_process(b.scene, front_camera(), options);
    Image expected = expected_image(front_camera(), SIZE, SIZE, 16, [&](glm::vec3 d) {
        glm::vec2 uv = view_uv(d);
        return glm::vec3(shared::texture_sample(view, gpu.texture_slots[0], glm::vec2(0.0f), uv));
    });
    expect_matches(image, options.spp, expected);
    // The image is not flat: the test can see a wrong filter.
    EXPECT_GT(std::abs(expected.rgb[0] - expected.rgb[3 * (SIZE * SIZE - 1)]), 0.05f);
}

// A Lambertian quad under a uniform background L: each BRDF sample carries albedo x L, so each
// pixel is baseColorFactor x decoded texel x L.
TEST(Textures, BaseColourTextureUnderUniformLight) {
    SceneBuilder b;
    std::vector<uint8_t> rgba = colour_texels();
    glm::vec3 factor(0.8f, 1.0f, 0.5f);
    Material m = lambert(factor);
    m.base_color_texture = nearest_texture(b.image(4, 4, rgba));
    add_view_quad(b, b.material(m));
    RenderOptions options;
    options.spp = 8;
    options.background = glm::vec3(1.5f);
    Image image = render_in_process(b.scene, front_camera(), options);
    Image expected = expected_image(front_camera(), SIZE, SIZE, 1, [&](glm::vec3 d) {
        glm::vec2 uv = view_uv(d);
        return 1.5f * factor * decoded(rgba, 4, int(uv.x * 4), int(uv.y * 4));
    });
    expect_matches(image, options.spp, expected);
    // The albedo layer shows the textured colour too.
    ASSERT_EQ(image.albedo.size(), image.rgb.size());
    EXPECT_NEAR(image.albedo[0], factor.x * decoded(rgba, 4, 0, 0).x, 1e-4f);
}

// View factor from a point to a parallel a x b rectangle at height c with one corner above it.
double corner_view_factor(double a, double b, double c) {
    double x = a / c, y = b / c;
    double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    return (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * M_PI);
}

// A floor of albedo 0.5 under a downward square light [-0.5, 0.5]^2 at height 1 whose 2 x 1
// emissive texture splits it into halves of different colour; the camera sees the floor point
// (-0.25, 0, 0) only. L = rho (Le_left F_left + Le_right F_right) with the halves' view factors.
class TexturedEmitter : public ::testing::TestWithParam<bool> {};

TEST_P(TexturedEmitter, LightsThePlaneAsItsTexelsSay) {
    bool nee = GetParam();
    SceneBuilder b;
    std::vector<uint8_t> rgba = {255, 90, 30, 255, 40, 120, 255, 255};
    Material light = emitter(glm::vec3(3.0f));
    light.emissive_texture = nearest_texture(b.image(2, 1, rgba));
    uint32_t floor = b.material(lambert(glm::vec3(0.5f)));
    b.quad(floor, {-5, 0, -5}, {-5, 0, 5}, {5, 0, 5}, {5, 0, -5});
    b.quad(b.material(light), {-0.5f, 1, -0.5f}, {0.5f, 1, -0.5f}, {0.5f, 1, 0.5f},
           {-0.5f, 1, 0.5f}, {0, 0}, {1, 0}, {1, 1}, {0, 1});
    Camera camera = look_at({-0.25f, 0.5f, 0.0f}, {-0.25f, 0.0f, 0.0f}, {0, 0, -1}, 0.002f);
    RenderOptions options;
    options.width = options.height = 16;
    options.spp = nee ? 64 : 512;
    options.nee = nee;
    Image image = render_in_process(b.scene, camera, options);
    double f_left = 4 * corner_view_factor(0.25, 0.5, 1.0);
    double f_right =
        2 * corner_view_factor(0.75, 0.5, 1.0) - 2 * corner_view_factor(0.25, 0.5, 1.0);
    for (int c = 0; c < 3; ++c) {
        double expected =
            0.5 * 3.0 * (decoded(rgba, 2, 0, 0)[c] * f_left + decoded(rgba, 2, 1, 0)[c] * f_right);
        double mean = 0, variance = 0;
        size_t n = image.rgb.size() / 3;
        for (size_t i = 0; i < n; ++i)
            mean += image.rgb[3 * i + c], variance += image.variance[3 * i + c];
        mean /= double(n);
        double sigma = std::sqrt(variance) / double(n);
        EXPECT_NEAR(mean, expected, 4.5 * sigma + 1e-6) << "channel " << c << " sigma " << sigma;
        EXPECT_LT(sigma, 0.02 * expected) << "too noisy to test anything";
    }
}

INSTANTIATE_TEST_SUITE_P(Nee, TexturedEmitter, ::testing::Values(true, false),
                         [](const auto& info) {
                             return std::string(info.param ? "NeeOn" : "NeeOff");
                         });

// A tangent-space normal as a texel: round((n + 1) / 2 255) per channel.
std::vector<uint8_t> normal_texel(glm::vec3 n) {
    auto code = [](float c) { return uint8_t(std::lround((c + 1.0f) * 0.5f * 255.0f)); };
    return {code(n.x), code(n.y), code(n.z), 255};
}

// The floor y = 0 seen from above (image x = world x, rows grow with z) under a directional
// light towards l; its halves x < 0 and x > 0 get the normal textures (and uv orientations)
// given. Returns the rendered image.
struct NormalMappedHalf {
    std::vector<uint8_t> texel;
    float scale;
    bool v_along_z;  // v grows along +z (B, up the image, = -z; tangent sign +1) or along -z
                     // (B = +z; sign -1)
};

Image render_normal_mapped_floor(const NormalMappedHalf& left, const NormalMappedHalf& right,
                                 glm::vec3 l) {
    SceneBuilder b;
    for (int half = 0; half < 2; ++half) {
        const NormalMappedHalf& h = half ? right : left;
        Material m = lambert(glm::vec3(0.5f));
        m.normal_texture = nearest_texture(b.image(1, 1, h.texel));
        m.normal_scale = h.scale;
        float x0 = half ? 0.0f : -20.0f, x1 = half ? 20.0f : 0.0f;
        auto uv = [&](float x, float z) {
            return glm::vec2(x / 40.0f, h.v_along_z ? z / 40.0f : -z / 40.0f);
        };
        b.quad(b.material(m), {x0, 0, -20}, {x0, 0, 20}, {x1, 0, 20}, {x1, 0, -20}, uv(x0, -20),
               uv(x0, 20), uv(x1, 20), uv(x1, -20));
    }
    PunctualLight sun;
    sun.type = PunctualType::Directional;
    sun.direction = -l;
    sun.intensity = 2.0f;
    b.scene.lights = {sun};
    RenderOptions options;
    options.spp = 4;
    return render_in_process(b.scene, look_at({0, 1, 0}, {0, 0, 0}, {0, 0, -1}, float(M_PI / 2)),
                             options);
}

// rho / pi E cos with the mapped normal of a half (texture.h's normal_mapped on the stored
// texel), or the geometric normal where the map would turn below the surface.
float normal_mapped_value(const NormalMappedHalf& h, glm::vec3 l) {
    glm::vec3 n(0, 1, 0);
    glm::vec4 tangent(1, 0, 0, h.v_along_z ? 1.0f : -1.0f);
    glm::vec3 texel = glm::vec3(h.texel[0], h.texel[1], h.texel[2]) / 255.0f;
    glm::vec3 mapped = shared::normal_mapped(n, tangent, texel, h.scale);
    if (mapped.y < shared::TEXTURE_MIN_NORMAL_COS) mapped = n;
    return 0.5f * float(M_1_PI) * 2.0f * std::max(glm::dot(mapped, l), 0.0f);
}

void expect_halves(const Image& image, float left, float right) {
    for (uint32_t y = 0; y < SIZE; ++y)
        for (uint32_t x = 0; x < SIZE; ++x) {
            float expected = x < SIZE / 2 ? left : right;
            ASSERT_NEAR(image.rgb[3 * (y * SIZE + x)], expected, 2e-3f * expected) << x << "," << y;
        }
}

// Both halves' texels tilt the normal 30 degrees towards +B (up the image): on the left B =
// +z (v falls along +z: tangent sign -1), on the right B = -z (sign +1) with
// normalTexture.scale 0.5. The light leans towards +z.
TEST(Textures, NormalMapTiltsTheShadingNormal) {
    float a = glm::radians(30.0f);
    NormalMappedHalf left{normal_texel({0.0f, std::sin(a), std::cos(a)}), 1.0f, false};
    NormalMappedHalf right{normal_texel({0.0f, std::sin(a), std::cos(a)}), 0.5f, true};
    glm::vec3 l = glm::normalize(glm::vec3(0.0f, 0.8f, 0.6f));
    Image image = render_normal_mapped_floor(left, right, l);
    float lv = normal_mapped_value(left, l), rv = normal_mapped_value(right, l);
    EXPECT_GT(lv, 1.15f * normal_mapped_value({normal_texel({0, 0, 1}), 1.0f, true},
                                              l));  // tilted towards l
    EXPECT_LT(
        rv, 0.95f * normal_mapped_value({normal_texel({0, 0, 1}), 1.0f, true}, l));  // away from it
    expect_halves(image, lv, rv);
}

// A texel that turns the normal 135 degrees (below the surface) is not used: the interpolated
// normal shades (left); a flat texel (128, 128, 255: a hair off the normal) beside it.
TEST(Textures, NormalMapBelowTheSurfaceFallsBack) {
    NormalMappedHalf below{normal_texel(glm::normalize(glm::vec3(1.0f, 0.0f, -1.0f))), 1.0f, false};
    NormalMappedHalf flat{normal_texel({0, 0, 1}), 1.0f, false};
    glm::vec3 l = glm::normalize(glm::vec3(0.6f, 0.8f, 0.0f));
    Image image = render_normal_mapped_floor(below, flat, l);
    float expected = 0.5f * float(M_1_PI) * 2.0f * 0.8f;
    EXPECT_NEAR(normal_mapped_value(below, l), expected, 1e-6f);
    expect_halves(image, expected, normal_mapped_value(flat, l));
}

}  // namespace
}  // namespace vkskel::test
