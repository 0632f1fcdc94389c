#include "host/gltf_materials.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "host/error.h"
#include "host/gltf_numbers.h"

namespace vkskel::gltf {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The largest attenuation distance kept (Material's stand-in for glTF's +infinity).
constexpr float kNoAttenuation = 1e30f;

// Reads material factors, refusing malformed ones and clamping out-of-range ones (noted).
class MaterialReader {
public:
    MaterialReader(const tinygltf::Material& source, size_t index)
        : m_name(source.name.empty() ? "material " + std::to_string(index)
                                     : "material '" + source.name + "'") {}

    // A finite number from the file; `clamp` limits it to [lo, hi] and notes when it did.
    float number(double value, const char* what, double lo, double hi) {
        finite_float(value, m_name + ": " + what);
        if (value < lo || value > hi) m_clamped.insert(what);
        return float(std::clamp(value, lo, hi));
    }

    // The emission, factor times strength, refused when the product leaves the float range.
    glm::vec3 emission(glm::vec3 factor, float strength) {
        const glm::vec3 e = factor * strength;
        if (!std::isfinite(e.x + e.y + e.z))
            throw Error(m_name +
                        ": emissiveFactor times emissiveStrength is beyond the 32-bit "
                        "float range");
        return e;
    }

    // A vector of `n` numbers (the first three go to the result).
    glm::vec3 vector(const std::vector<double>& values, size_t n, const char* what, double lo,
                     double hi) {
        if (values.size() != n)
            throw Error(m_name + ": " + what + " must have " + std::to_string(n) + " numbers");
        return {number(values[0], what, lo, hi), number(values[1], what, lo, hi),
                number(values[2], what, lo, hi)};
    }

    // An optional number inside an extension object.
    float field(const tinygltf::Value& object, const char* key, float fallback, double lo,
                double hi) {
        if (!object.Has(key)) return fallback;
        const tinygltf::Value& value = object.Get(key);
        if (!value.IsNumber()) throw Error(m_name + ": " + key + " is not a number");
        return number(value.GetNumberAsDouble(), key, lo, hi);
    }

    // An optional 3-vector inside an extension object.
    glm::vec3 field3(const tinygltf::Value& object, const char* key, glm::vec3 fallback, double lo,
                     double hi) {
        if (!object.Has(key)) return fallback;
        const tinygltf::Value& value = object.Get(key);
        std::vector<double> numbers;
        for (size_t i = 0; value.IsArray() && i < value.ArrayLen(); ++i) {
            if (!value.Get(int(i)).IsNumber()) throw Error(m_name + ": " + key + " is not numbers");
            numbers.push_back(value.Get(int(i)).GetNumberAsDouble());
        }
        return vector(numbers, 3, key, lo, hi);
    }

    // The extension object `name`, or an empty object when absent; refuses a non-object.
    const tinygltf::Value& extension(const tinygltf::Material& source, const char* name) {
        static const tinygltf::Value empty{tinygltf::Value::Object()};
        const auto found = source.extensions.find(name);
        if (found == source.extensions.end()) return empty;
        if (!found->second.IsObject()) throw Error(m_name + ": " + name + " is not an object");
        return found->second;
    }

    const std::string& name() const { return m_name; }
    const std::set<std::string>& clamped() const { return m_clamped; }

private:
    std::string m_name;
    std::set<std::string> m_clamped;
};

// The factors of the core material and of emissive_strength, specular and ior.
void read_factors(const tinygltf::Material& source, MaterialReader& read, Material& m) {
    const auto& pbr = source.pbrMetallicRoughness;
    m.base_color = read.vector(pbr.baseColorFactor, 4, "baseColorFactor", 0.0, 1.0);
    m.alpha = read.number(pbr.baseColorFactor[3], "baseColorFactor", 0.0, 1.0);
    m.metallic = read.number(pbr.metallicFactor, "metallicFactor", 0.0, 1.0);
    m.roughness = read.number(pbr.roughnessFactor, "roughnessFactor", 0.0, 1.0);
    const glm::vec3 emissive = read.vector(source.emissiveFactor, 3, "emissiveFactor", 0.0, kInf);
    const auto& strength = read.extension(source, "KHR_materials_emissive_strength");
    m.emission = read.emission(emissive, read.field(strength, "emissiveStrength", 1.0f, 0.0, kInf));
    const auto& specular = read.extension(source, "KHR_materials_specular");
    m.specular = read.field(specular, "specularFactor", 1.0f, 0.0, 1.0);
    m.specular_color = read.field3(specular, "specularColorFactor", glm::vec3(1.0f), 0.0, kInf);
    m.ior = read.field(read.extension(source, "KHR_materials_ior"), "ior", 1.5f, 1.0, kInf);
    m.double_sided = source.doubleSided;
}

// alphaMode and alphaCutoff (the cutoff is kept whatever the mode; only MASK uses it).
void read_alpha(const tinygltf::Material& source, MaterialReader& read, Material& m) {
    if (source.alphaMode == "OPAQUE")
        m.alpha_mode = AlphaMode::Opaque;
    else if (source.alphaMode == "MASK")
        m.alpha_mode = AlphaMode::Mask;
    else if (source.alphaMode == "BLEND")
        m.alpha_mode = AlphaMode::Blend;
    else
        throw Error(read.name() + ": alphaMode '" + source.alphaMode +
                    "' is not OPAQUE, MASK or BLEND");
    m.alpha_cutoff = read.number(source.alphaCutoff, "alphaCutoff", 0.0, kInf);
}

// KHR_materials_transmission and KHR_materials_volume (absent volume: thin-walled).
void read_transmission(const tinygltf::Material& source, MaterialReader& read,
                       TextureReader& textures, const Warn& warn, Material& m) {
    const auto& transmission = read.extension(source, "KHR_materials_transmission");
    m.transmission = read.field(transmission, "transmissionFactor", 0.0f, 0.0, 1.0);
    if (transmission.Has("transmissionTexture")) {
        const std::string what = read.name() + " transmissionTexture";
        m.transmission_texture =
            textures.read(texture_info(transmission.Get("transmissionTexture"), what), what);
    }
    const auto& volume = read.extension(source, "KHR_materials_volume");
    m.thickness = read.field(volume, "thicknessFactor", 0.0f, 0.0, kInf);
    m.attenuation_color = read.field3(volume, "attenuationColor", glm::vec3(1.0f), 0.0, 1.0);
    m.attenuation_distance = std::min(
        read.field(volume, "attenuationDistance", kNoAttenuation, 1e-6, kInf), kNoAttenuation);
    if (volume.Has("thicknessTexture"))
        warn(read.name() + ": KHR_materials_volume thicknessTexture is not supported " +
             "(thicknessFactor is used alone)");
}

// The core textures (occlusion is not read: a path tracer has no use for baked occlusion).
void read_textures(const tinygltf::Material& source, MaterialReader& read, TextureReader& textures,
                   Material& m) {
    const auto& pbr = source.pbrMetallicRoughness;
    const auto texture = [&](const auto& info, const char* key) {
        const std::string what = read.name() + " " + key;
        return textures.read(texture_info(info, what), what);
    };
    m.base_color_texture = texture(pbr.baseColorTexture, "baseColorTexture");
    m.metallic_roughness_texture =
        texture(pbr.metallicRoughnessTexture, "metallicRoughnessTexture");
    m.emissive_texture = texture(source.emissiveTexture, "emissiveTexture");
    m.normal_texture = texture(source.normalTexture, "normalTexture");
    m.normal_scale = read.number(source.normalTexture.scale, "normalTexture scale", -kInf, kInf);
}

// One glTF material as vkskel's Material (DESIGN.md section 3).
Material convert_material(const tinygltf::Material& source, size_t index, TextureReader& textures,
                          const Warn& warn) {
    MaterialReader read(source, index);
    Material m;
    m.name = source.name.empty() ? "material " + std::to_string(index) : source.name;
    read_factors(source, read, m);
    read_alpha(source, read, m);
    read_transmission(source, read, textures, warn, m);
    read_textures(source, read, textures, m);
    if (!read.clamped().empty()) {
        std::string list;
        for (const std::string& what : read.clamped()) list += (list.empty() ? "" : ", ") + what;
        warn(read.name() + ": out-of-range " + list + " clamped");
    }
    return m;
}

}  // namespace

std::vector<Material> convert_materials(const tinygltf::Model& model, TextureReader& textures,
                                        const Warn& warn) {
    std::vector<Material> materials;
    for (size_t i = 0; i < model.materials.size(); ++i)
        materials.push_back(convert_material(model.materials[i], i, textures, warn));
    return materials;
}

}  // namespace vkskel::gltf
