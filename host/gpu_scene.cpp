#include "host/gpu_scene.h"

namespace vkskel {
namespace {

shared::Material to_gpu(const Material& m) {
    shared::Material g;
    g.base_color = glm::vec4(m.base_color, m.alpha);
    g.emission = glm::vec4(m.emission, 0.0f);
    g.specular = glm::vec4(m.specular_color, m.specular);
    uint32_t flags = m.double_sided ? shared::MATERIAL_DOUBLE_SIDED : 0u;
    g.params = glm::vec4(m.metallic, m.roughness, m.ior, glm::uintBitsToFloat(flags));
    g.transmission = glm::vec4(0.0f);
    g.attenuation = glm::vec4(0.0f);
    g.textures = glm::uvec4(shared::INVALID_INDEX);
    g.textures2 = glm::uvec4(shared::INVALID_INDEX);
    return g;
}

shared::TriangleShading shading_of(const Scene& scene, uint32_t t) {
    const glm::vec3* n = &scene.normals[3 * t];
    const glm::vec2* uv = &scene.uvs[3 * t];
    shared::TriangleShading s;
    s.n0 = glm::vec4(n[0], 0.0f);
    s.n1 = glm::vec4(n[1], 0.0f);
    s.n2 = glm::vec4(n[2], 0.0f);
    s.uv01 = glm::vec4(uv[0], uv[1]);
    s.uv2_ids = glm::vec4(uv[2], glm::uintBitsToFloat(scene.material_ids[t]),
                          glm::uintBitsToFloat(shared::INVALID_INDEX));
    return s;
}

shared::EmissiveTriangle emitter_of(const Scene& scene, uint32_t t, const Material& m) {
    const glm::vec3* p = &scene.positions[3 * t];
    float area = 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    uint32_t flags = m.double_sided ? shared::MATERIAL_DOUBLE_SIDED : 0u;
    shared::EmissiveTriangle e;
    e.p0 = glm::vec4(p[0], area);
    e.p1 = glm::vec4(p[1], 0.0f);
    e.p2 = glm::vec4(p[2], glm::uintBitsToFloat(flags));
    e.radiance = glm::vec4(m.emission, 0.0f);
    return e;
}

// Power of an emitter: radiance luminance x area x pi, twice for two-sided emission.
double power_of(const shared::EmissiveTriangle& e) {
    bool two_sided = glm::floatBitsToUint(e.p2.w) & shared::MATERIAL_DOUBLE_SIDED;
    double lum = shared::luminance(glm::vec3(e.radiance));
    return lum * e.p0.w * shared::PI * (two_sided ? 2.0 : 1.0);
}

// Fills each light's choice probability and the running CDF.
void normalize_light_choice(std::vector<shared::EmissiveTriangle>& lights) {
    double total = 0.0;
    for (const auto& e : lights) total += power_of(e);
    double running = 0.0;
    for (auto& e : lights) {
        double p = total > 0.0 ? power_of(e) / total : 1.0 / double(lights.size());
        running += p;
        e.p1.w = float(p);
        e.radiance.w = float(running);
    }
    if (!lights.empty()) lights.back().radiance.w = 1.0f;
}

}  // namespace

GpuScene build_gpu_scene(const Scene& scene, const Bvh& bvh) {
    GpuScene gpu;
    for (const auto& m : scene.materials) gpu.materials.push_back(to_gpu(m));
    gpu.shading.reserve(bvh.triangle_order.size());
    for (uint32_t i = 0; i < bvh.triangle_order.size(); ++i) {
        uint32_t t = bvh.triangle_order[i];
        shared::TriangleShading s = shading_of(scene, t);
        const Material& m = scene.materials[scene.material_ids[t]];
        if (m.is_emissive()) {
            s.uv2_ids.w = glm::uintBitsToFloat(uint32_t(gpu.lights.size()));
            gpu.lights.push_back(emitter_of(scene, t, m));
        }
        gpu.shading.push_back(s);
    }
    normalize_light_choice(gpu.lights);
    return gpu;
}

}  // namespace vkskel
