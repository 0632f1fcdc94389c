#include "host/gpu_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "host/error.h"
#include "host/light_power.h"
#include "shared/bvh.h"
#include "shared/texture.h"

namespace vkskel {
namespace {

// ---- Textures -----------------------------------------------------------------------------------

// The slot flags of a glTF sampler, colour space and uv set.
uint32_t texture_flags(const TextureRef& ref, bool srgb) {
    uint32_t flags = uint32_t(ref.sampler.wrap_s) |
                     (uint32_t(ref.sampler.wrap_t) << shared::TEXTURE_WRAP_T_SHIFT);
    if (ref.sampler.nearest) flags |= shared::TEXTURE_NEAREST;
    if (srgb) flags |= shared::TEXTURE_SRGB;
    if (ref.texcoord == 1) flags |= shared::TEXTURE_TEXCOORD1;
    return flags;
}

// Slots and texels, each image copied into the texel array once, when a slot first needs it.
class TextureTable {
public:
    explicit TextureTable(const Scene& scene) : m_scene(scene) {}

    // The slot of a textureInfo, or INVALID_INDEX when it names no image.
    uint32_t add(const TextureRef& ref, bool srgb) {
        if (!ref.present()) return shared::INVALID_INDEX;
        const TextureImage& image = checked_image(ref.image);
        shared::TextureSlot slot;
        slot.image =
            glm::uvec4(first_texel(ref.image), image.width, image.height, texture_flags(ref, srgb));
        // uv' = transform * (u, v, 1): the matrix's rows (glm is column-major).
        const glm::mat3& t = ref.transform;
        slot.transform_u = glm::vec4(t[0][0], t[1][0], t[2][0], 0.0f);
        slot.transform_v = glm::vec4(t[0][1], t[1][1], t[2][1], 0.0f);
        slots.push_back(slot);
        return uint32_t(slots.size() - 1);
    }

    std::vector<shared::TextureSlot> slots;
    std::vector<uint8_t> texels;

private:
    const TextureImage& checked_image(int32_t index) const {
        if (size_t(index) >= m_scene.images.size())
            throw Error(m_scene.path + ": a material refers to image " + std::to_string(index) +
                        ", which does not exist");
        const TextureImage& image = m_scene.images[size_t(index)];
        if (image.width == 0 || image.height == 0 ||
            image.rgba.size() != size_t(image.width) * image.height * 4)
            throw Error(m_scene.path + ": image " + std::to_string(index) +
                        " has no valid RGBA8 pixels");
        return image;
    }

    uint32_t first_texel(int32_t index) {
        auto found = m_first.find(index);
        if (found != m_first.end()) return found->second;
        const std::vector<uint8_t>& rgba = m_scene.images[size_t(index)].rgba;
        uint64_t first = texels.size() / 4;
        if (first + rgba.size() / 4 > std::numeric_limits<uint32_t>::max())
            throw Error(m_scene.path + ": the textures hold more than 2^32 texels");
        texels.insert(texels.end(), rgba.begin(), rgba.end());
        m_first[index] = uint32_t(first);
        return uint32_t(first);
    }

    const Scene& m_scene;
    std::map<int32_t, uint32_t> m_first;
};

// The mean linear colour of an sRGB image (the power of a textured emitter uses it).
glm::dvec3 mean_linear_colour(const TextureImage& image) {
    std::array<double, 256> linear;
    for (int c = 0; c < 256; ++c) linear[size_t(c)] = shared::srgb_to_linear(float(c) / 255.0f);
    glm::dvec3 sum(0.0);
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
        sum +=
            glm::dvec3(linear[image.rgba[i]], linear[image.rgba[i + 1]], linear[image.rgba[i + 2]]);
    size_t texels = image.rgba.size() / 4;
    return texels ? sum / double(texels) : glm::dvec3(0.0);
}

// The smallest alpha of an image, in [0, 1].
float min_alpha(const TextureImage& image) {
    uint8_t lowest = 255;
    for (size_t i = 3; i < image.rgba.size(); i += 4) lowest = std::min(lowest, image.rgba[i]);
    return float(lowest) / 255.0f;
}

// ---- Materials ----------------------------------------------------------------------------------

bool uses_texcoord1(const Material& m) {
    for (const TextureRef* ref : {&m.base_color_texture, &m.metallic_roughness_texture,
                                  &m.emissive_texture, &m.normal_texture, &m.transmission_texture})
        if (ref->present() && ref->texcoord == 1) return true;
    return false;
}

uint32_t material_flags(const Material& m) {
    uint32_t flags = m.double_sided ? shared::MATERIAL_DOUBLE_SIDED : 0u;
    if (m.alpha_mode == AlphaMode::Mask) flags |= shared::MATERIAL_ALPHA_MASK;
    if (m.alpha_mode == AlphaMode::Blend) flags |= shared::MATERIAL_ALPHA_BLEND;
    if (m.transmission > 0.0f && m.thickness == 0.0f) flags |= shared::MATERIAL_THIN_WALLED;
    if (uses_texcoord1(m)) flags |= shared::MATERIAL_TEXCOORD1;
    return flags;
}

// KHR_materials_volume's attenuation as an absorption coefficient per unit length.
glm::vec3 absorption(const Material& m) {
    glm::vec3 c = glm::max(m.attenuation_color, glm::vec3(1e-30f));
    return -glm::log(c) / m.attenuation_distance;
}

shared::Material to_gpu(const Material& m, TextureTable& textures) {
    shared::Material g;
    g.base_color = glm::vec4(m.base_color, m.alpha);
    g.emission = glm::vec4(m.emission, m.normal_scale);
    g.specular = glm::vec4(m.specular_color, m.specular);
    g.params = glm::vec4(m.metallic, m.roughness, m.ior, glm::uintBitsToFloat(material_flags(m)));
    g.transmission = glm::vec4(m.transmission, m.alpha_cutoff, m.thickness, 0.0f);
    g.attenuation = glm::vec4(absorption(m), 0.0f);
    // One statement each: the slots are numbered in this order.
    g.textures = glm::uvec4(shared::INVALID_INDEX);
    g.textures.x = textures.add(m.base_color_texture, true);
    g.textures.y = textures.add(m.metallic_roughness_texture, false);
    g.textures.z = textures.add(m.emissive_texture, true);
    g.textures.w = textures.add(m.normal_texture, false);
    g.textures2 = glm::uvec4(shared::INVALID_INDEX);
    g.textures2.x = textures.add(m.transmission_texture, false);
    return g;
}

// Whether triangles of `m` may let rays through: alpha MASK or BLEND with an alpha, the
// texture's lowest included, below the cutoff (MASK) or below 1 (BLEND).
bool may_be_transparent(const Scene& scene, const Material& m) {
    if (m.alpha_mode == AlphaMode::Opaque) return false;
    float lowest = m.alpha;
    const TextureRef& t = m.base_color_texture;
    if (t.present() && size_t(t.image) < scene.images.size())
        lowest *= min_alpha(scene.images[size_t(t.image)]);
    return m.alpha_mode == AlphaMode::Mask ? lowest < m.alpha_cutoff : lowest < 1.0f;
}

// ---- Per-triangle data --------------------------------------------------------------------------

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

// Tangents and TEXCOORD_1 of a triangle; (1, 0, 0, 1) and 0 where the scene has none.
shared::TriangleTexturing texturing_of(const Scene& scene, uint32_t t) {
    auto tangent = [&](uint32_t k) {
        return scene.tangents.size() > 3 * t + k ? scene.tangents[3 * t + k]
                                                 : glm::vec4(1, 0, 0, 1);
    };
    auto uv1 = [&](uint32_t k) {
        return scene.uvs1.size() > 3 * t + k ? scene.uvs1[3 * t + k] : glm::vec2(0.0f);
    };
    shared::TriangleTexturing x;
    x.t0 = tangent(0);
    x.t1 = tangent(1);
    x.t2 = tangent(2);
    x.uv1_01 = glm::vec4(uv1(0), uv1(1));
    x.uv1_2 = glm::vec4(uv1(2), 0.0f, 0.0f);
    return x;
}

bool needs_texturing(const Scene& scene) {
    return std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) {
        return m.normal_texture.present() || uses_texcoord1(m);
    });
}

// ---- Lights -------------------------------------------------------------------------------------

// The lights and the power each is chosen in proportion to.
struct LightList {
    std::vector<shared::Light> lights;
    std::vector<double> powers;
};

// The power scale of a material's emission: the emissive texture's mean, or 1.
glm::dvec3 emission_scale(const Scene& scene, const Material& m,
                          std::map<int32_t, glm::dvec3>& means) {
    const TextureRef& t = m.emissive_texture;
    if (!t.present() || size_t(t.image) >= scene.images.size()) return glm::dvec3(1.0);
    auto found = means.find(t.image);
    if (found == means.end())
        found = means.emplace(t.image, mean_linear_colour(scene.images[size_t(t.image)])).first;
    return found->second;
}

// An emissive triangle (BVH index `triangle`) and its power: luminance x area x pi, twice
// for two-sided emission.
void add_emitter(const Scene& scene, uint32_t t, uint32_t triangle, glm::dvec3 scale,
                 LightList& list) {
    const glm::vec3* p = &scene.positions[3 * t];
    const Material& m = scene.materials[scene.material_ids[t]];
    float area = 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    shared::Light e;
    e.p0 = glm::vec4(p[0], area);
    e.p1 = glm::vec4(p[1], 0.0f);
    e.p2 = glm::vec4(p[2], 0.0f);
    e.radiance = glm::vec4(m.emission, 0.0f);
    e.info = glm::uvec4(shared::LIGHT_TRIANGLE, material_flags(m), triangle, scene.material_ids[t]);
    list.lights.push_back(e);
    double lum = luminance_of(glm::vec3(glm::dvec3(m.emission) * scale));
    list.powers.push_back(lum * area * M_PI * (m.double_sided ? 2.0 : 1.0));
}

shared::Light punctual_of(const PunctualLight& l) {
    shared::Light g;
    uint32_t type = l.type == PunctualType::Point  ? shared::LIGHT_POINT
                    : l.type == PunctualType::Spot ? shared::LIGHT_SPOT
                                                   : shared::LIGHT_DIRECTIONAL;
    glm::vec2 cone =
        l.type == PunctualType::Spot ? spot_cone(l.inner_cone, l.outer_cone) : glm::vec2(0.0f);
    g.p0 = glm::vec4(l.position, 0.0f);
    g.p1 = glm::vec4(glm::normalize(l.direction), 0.0f);
    g.p2 = glm::vec4(cone, 0.0f, 0.0f);
    g.radiance = glm::vec4(l.color * l.intensity, 0.0f);
    g.info = glm::uvec4(type, 0u, shared::INVALID_INDEX, shared::INVALID_INDEX);
    return g;
}

// The radius of the triangles' bounding sphere (1 for an empty scene).
double scene_radius(const Scene& scene) {
    Bounds b;
    for (glm::vec3 p : scene.positions) b.extend(p);
    double r = b.empty() ? 0.0 : 0.5 * glm::length(glm::dvec3(b.extent()));
    return r > 0.0 && std::isfinite(r) ? r : 1.0;
}

// Fills each light's choice probability (p1.w) and the running CDF (p2.w), in proportion to
// power (uniform when no light has any).
void normalize_light_choice(LightList& list) {
    double total = 0.0;
    for (double p : list.powers) total += p;
    double running = 0.0;
    for (size_t i = 0; i < list.lights.size(); ++i) {
        double p = total > 0.0 ? list.powers[i] / total : 1.0 / double(list.lights.size());
        running += p;
        list.lights[i].p1.w = float(p);
        list.lights[i].p2.w = float(running);
    }
    if (!list.lights.empty()) list.lights.back().p2.w = 1.0f;
}

}  // namespace

GpuScene build_gpu_scene(const Scene& scene, const Bvh& bvh) {
    GpuScene gpu;
    TextureTable textures(scene);
    for (const auto& m : scene.materials) gpu.materials.push_back(to_gpu(m, textures));
    gpu.texture_slots = std::move(textures.slots);
    gpu.texels = std::move(textures.texels);
    bool texturing = needs_texturing(scene);
    LightList lights;
    std::map<int32_t, glm::dvec3> emission_means;
    gpu.shading.reserve(bvh.triangle_order.size());
    for (uint32_t i = 0; i < bvh.triangle_order.size(); ++i) {
        uint32_t t = bvh.triangle_order[i];
        shared::TriangleShading s = shading_of(scene, t);
        const Material& m = scene.materials[scene.material_ids[t]];
        if (m.is_emissive()) {
            s.uv2_ids.w = glm::uintBitsToFloat(uint32_t(lights.lights.size()));
            add_emitter(scene, t, i, emission_scale(scene, m, emission_means), lights);
        }
        gpu.shading.push_back(s);
        if (texturing) gpu.texturing.push_back(texturing_of(scene, t));
    }
    double radius = scene_radius(scene);
    for (const PunctualLight& l : scene.lights) {
        lights.lights.push_back(punctual_of(l));
        lights.powers.push_back(punctual_power(l, radius));
    }
    normalize_light_choice(lights);
    gpu.lights = std::move(lights.lights);
    return gpu;
}

void mark_alpha_triangles(const Scene& scene, Bvh& bvh) {
    std::vector<bool> transparent;
    for (const Material& m : scene.materials) transparent.push_back(may_be_transparent(scene, m));
    for (uint32_t i = 0; i < bvh.triangle_order.size(); ++i) {
        uint32_t material = scene.material_ids[bvh.triangle_order[i]];
        bool alpha = transparent[material];
        bvh.triangles[i].v0.w = glm::uintBitsToFloat(alpha ? shared::BVH_TRIANGLE_ALPHA : 0u);
    }
}

void check_texel_capacity(const GpuScene& gpu, uint64_t max_texels, const std::string& device) {
    if (gpu.texel_count() <= max_texels) return;
    throw Error("the scene's textures hold " + std::to_string(gpu.texel_count()) +
                " texels, more than " + device +
                " can read from one texel buffer (maxTexelBufferElements " +
                std::to_string(max_texels) + ")");
}

}  // namespace vkskel
