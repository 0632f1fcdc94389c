#pragma once
// GPU tests that build a Scene by hand (textures, alpha, punctual lights) and render it in the
// test process through the same stages as vkskel (BVH, alpha flags, GPU scene, upload, the
// wavefront) with the validation layers on; and analytic expectations per pixel, integrated
// over each pixel's footprint exactly as the camera kernel jitters its rays.
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "host/bvh.h"
#include "host/device.h"
#include "host/gpu_scene.h"
#include "host/scene.h"
#include "host/upload.h"
#include "host/wavefront.h"
#include "support/image_compare.h"

namespace vkskel::test {

// A Scene assembled triangle by triangle; flat normals from the winding, tangents along the
// u direction of each triangle's uvs (glTF's tangent space), TEXCOORD_1 equal to TEXCOORD_0.
class SceneBuilder {
public:
    uint32_t material(const Material& m) {
        scene.materials.push_back(m);
        return uint32_t(scene.materials.size() - 1);
    }
    int32_t image(uint32_t width, uint32_t height, std::vector<uint8_t> rgba) {
        scene.images.push_back({"", width, height, std::move(rgba)});
        return int32_t(scene.images.size() - 1);
    }
    void triangle(uint32_t material, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                  glm::vec2 ua = glm::vec2(0.0f), glm::vec2 ub = glm::vec2(0.0f),
                  glm::vec2 uc = glm::vec2(0.0f)) {
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        glm::vec4 tangent = tangent_of(a, b, c, ua, ub, uc, n);
        for (auto [p, uv] : {std::pair{a, ua}, std::pair{b, ub}, std::pair{c, uc}}) {
            scene.positions.push_back(p);
            scene.normals.push_back(n);
            scene.uvs.push_back(uv);
            scene.uvs1.push_back(uv);
            scene.tangents.push_back(tangent);
            scene.bounds.extend(p);
        }
        scene.material_ids.push_back(material);
        scene.primitive_ids.push_back(material);
    }
    // A quad a-b-c-d, counter-clockwise from the front, with uvs per corner.
    void quad(uint32_t material, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d,
              glm::vec2 ua = glm::vec2(0.0f), glm::vec2 ub = glm::vec2(0.0f),
              glm::vec2 uc = glm::vec2(0.0f), glm::vec2 ud = glm::vec2(0.0f)) {
        triangle(material, a, b, c, ua, ub, uc);
        triangle(material, a, c, d, ua, uc, ud);
    }

    Scene scene;

private:
    // The direction in which u grows over the triangle, orthogonal to n, and the sign w that
    // makes w n x t point where v falls (up the image), as glTF's tangent space has it.
    static glm::vec4 tangent_of(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec2 ua, glm::vec2 ub,
                                glm::vec2 uc, glm::vec3 n) {
        glm::vec3 e1 = b - a, e2 = c - a;
        glm::vec2 d1 = ub - ua, d2 = uc - ua;
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-12f) return {1, 0, 0, 1};
        glm::vec3 t = (e1 * d2.y - e2 * d1.y) / det;
        glm::vec3 bt = (e2 * d1.x - e1 * d2.x) / det;
        t = glm::normalize(t - glm::dot(t, n) * n);
        return {t, glm::dot(glm::cross(n, t), bt) < 0.0f ? 1.0f : -1.0f};
    }
};

// A diffuse, purely Lambertian material (KHR_materials_specular factor 0).
inline Material lambert(glm::vec3 albedo) {
    Material m;
    m.base_color = albedo;
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.specular = 0.0f;
    return m;
}

// A black emitter of radiance `le`.
inline Material emitter(glm::vec3 le) {
    Material m = lambert(glm::vec3(0.0f));
    m.emission = le;
    return m;
}

inline Camera look_at(glm::vec3 position, glm::vec3 target, glm::vec3 up, float yfov) {
    Camera c;
    c.position = position;
    c.forward = glm::normalize(target - position);
    c.up = glm::normalize(up - glm::dot(up, c.forward) * c.forward);
    c.yfov = yfov;
    c.aspect = 1.0f;
    return c;
}

struct RenderOptions {
    uint32_t width = 64, height = 64, spp = 16, seed = 1;
    bool nee = true;
    glm::vec3 background{0.0f};
    uint32_t pool_paths = 0;  // the wavefront's schedule: as RenderSettings
    uint32_t bounces_per_submit = 8;
    bool film_in_windows = false;
};

// Renders `scene` from `camera` as vkskel does, BRDF sampling; fails the test on a validation
// message.
inline Image render_in_process(const Scene& scene, const Camera& camera,
                               const RenderOptions& options) {
    Bvh bvh = build_bvh(scene.positions);
    mark_alpha_triangles(scene, bvh);
    GpuScene gpu = build_gpu_scene(scene, bvh);
    Device device(DeviceOptions{"auto", true, {}, {}});
    SceneBuffers buffers = upload_scene(device, gpu, bvh, nullptr);
    RenderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.seed = options.seed;
    settings.nee = options.nee;
    settings.background = options.background;
    settings.pool_paths = options.pool_paths;
    settings.bounces_per_submit = options.bounces_per_submit;
    settings.film_in_windows = options.film_in_windows;
    settings.camera = camera;
    Image image;
    {
        Wavefront wavefront(device, buffers, uint32_t(gpu.lights.size()), settings);
        for (uint32_t s = 0; s < options.spp; ++s) wavefront.render_sample(s);
        image = wavefront.film().read(device, options.spp);
    }
    EXPECT_EQ(device.validation_messages(), 0u);
    return image;
}

// The camera ray through film position (x, y) in pixels, as wf_camera builds it.
inline glm::vec3 camera_direction(const Camera& c, uint32_t width, uint32_t height,
                                  glm::vec2 film) {
    glm::vec3 right = glm::normalize(glm::cross(c.forward, c.up));
    glm::vec3 up = glm::cross(right, c.forward);
    glm::vec2 ndc = 2.0f * film / glm::vec2(float(width), float(height)) - 1.0f;
    float tan_half = std::tan(0.5f * c.yfov);
    float aspect = float(width) / float(height);
    return glm::normalize(c.forward + ndc.x * tan_half * aspect * right - ndc.y * tan_half * up);
}

// The expected image: `radiance(direction)` averaged over k x k points of each pixel. Its
// variance layer is (relative_floor x value)^2 per pixel: what float arithmetic may differ by.
inline Image expected_image(const Camera& camera, uint32_t width, uint32_t height, int k,
                            const std::function<glm::vec3(glm::vec3)>& radiance,
                            float relative_floor = 1e-4f) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgb.resize(3 * size_t(width) * height);
    image.variance.resize(image.rgb.size());
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            glm::dvec3 sum(0.0);
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) {
                    glm::vec2 film(float(x) + (float(i) + 0.5f) / float(k),
                                   float(y) + (float(j) + 0.5f) / float(k));
                    sum += glm::dvec3(radiance(camera_direction(camera, width, height, film)));
                }
            for (int c = 0; c < 3; ++c) {
                size_t index = 3 * (size_t(y) * width + x) + size_t(c);
                image.rgb[index] = float(sum[c] / double(k * k));
                image.variance[index] = float(std::pow(relative_floor * image.rgb[index], 2.0));
            }
        }
    return image;
}

// The render against an exact expectation: block-wise chi-square with the render's own
// variance (plus the expectation's float floor), at significance 1e-5.
inline void expect_matches(const Image& render, uint32_t spp, const Image& expected,
                           int block = 8) {
    Comparison c = compare_images(render, spp, expected, spp, block, TestVariance::own);
    EXPECT_GT(c.p_value, 1e-5) << c.describe();
}

// The ray origin + t direction where it meets the plane y = height, or -1.
inline float hit_plane_y(glm::vec3 origin, glm::vec3 direction, float height) {
    if (direction.y == 0.0f) return -1.0f;
    float t = (height - origin.y) / direction.y;
    return t > 0.0f ? t : -1.0f;
}

// The image mean over pixels and channels.
inline double mean_of(const Image& image) {
    return image_mean(image);
}

}  // namespace vkskel::test
