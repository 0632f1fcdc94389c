#include "host/gltf_textures.h"

#include <cmath>
#include <utility>

#include "host/error.h"
#include "host/gltf_numbers.h"

namespace vkskel::gltf {
namespace {

constexpr int kMaxTexcoord = 1;  // TEXCOORD_0 and TEXCOORD_1 reach the Scene

// glTF sampler enums (spec, "Samplers").
constexpr int kNearest = 9728, kLinear = 9729;
constexpr int kRepeat = 10497, kClampToEdge = 33071, kMirroredRepeat = 33648;

// An optional integer member of a JSON object; `fallback` when absent.
int integer_member(const tinygltf::Value& object, const char* key, int fallback,
                   const std::string& what) {
    if (!object.Has(key)) return fallback;
    const tinygltf::Value& value = object.Get(key);
    if (!value.IsInt()) throw Error(what + ": " + key + " is not an integer");
    return value.GetNumberAsInt();
}

// An optional finite number member.
float number_member(const tinygltf::Value& object, const char* key, float fallback,
                    const std::string& what) {
    if (!object.Has(key)) return fallback;
    const tinygltf::Value& value = object.Get(key);
    if (!value.IsNumber()) throw Error(what + ": " + key + " is not a finite number");
    return finite_float(value.GetNumberAsDouble(), what + ": " + key);
}

// An optional member of two finite numbers.
glm::vec2 vec2_member(const tinygltf::Value& object, const char* key, glm::vec2 fallback,
                      const std::string& what) {
    if (!object.Has(key)) return fallback;
    const tinygltf::Value& value = object.Get(key);
    const auto element = [&](int i) {
        const tinygltf::Value& v = value.Get(i);
        if (!v.IsNumber()) throw Error(what + ": " + key + " must be two finite numbers");
        return finite_float(v.GetNumberAsDouble(), what + ": " + key);
    };
    if (!value.IsArray() || value.ArrayLen() != 2)
        throw Error(what + ": " + key + " must be two finite numbers");
    return {element(0), element(1)};
}

// The KHR_texture_transform object in a textureInfo's extensions, or null.
const tinygltf::Value* transform_extension(const tinygltf::ExtensionMap& extensions,
                                           const std::string& what) {
    const auto found = extensions.find("KHR_texture_transform");
    if (found == extensions.end()) return nullptr;
    if (!found->second.IsObject()) throw Error(what + ": KHR_texture_transform is not an object");
    return &found->second;
}

// A wrap mode enum as Wrap.
Wrap wrap_mode(int value, const char* key, const std::string& what) {
    switch (value) {
        case kRepeat:
            return Wrap::Repeat;
        case kClampToEdge:
            return Wrap::ClampToEdge;
        case kMirroredRepeat:
            return Wrap::MirroredRepeat;
        default:
            throw Error(what + ": " + key + " " + std::to_string(value) +
                        " is not REPEAT, CLAMP_TO_EDGE or MIRRORED_REPEAT");
    }
}

// Refuses filter values that glTF does not define (minification: 9728, 9729, 9984 to 9987).
void check_filters(const tinygltf::Sampler& sampler, const std::string& what) {
    const int mag = sampler.magFilter, min = sampler.minFilter;
    if (mag != -1 && mag != kNearest && mag != kLinear)
        throw Error(what + ": magFilter " + std::to_string(mag) + " is not NEAREST or LINEAR");
    const bool min_ok =
        min == -1 || min == kNearest || min == kLinear || (min >= 9984 && min <= 9987);
    if (!min_ok) throw Error(what + ": minFilter " + std::to_string(min) + " is not a glTF filter");
}

// The uv set a textureInfo uses, after KHR_texture_transform's override; only 0 and 1.
uint32_t uv_set(const TextureInfoJson& info, const std::string& what) {
    int set = info.texcoord;
    if (info.transform)
        set = integer_member(*info.transform, "texCoord", set, what + " KHR_texture_transform");
    if (set < 0) throw Error(what + ": texCoord " + std::to_string(set) + " is negative");
    if (set > kMaxTexcoord)
        throw Error(what + ": texCoord " + std::to_string(set) + " (TEXCOORD_" +
                    std::to_string(set) + ") is not supported; vkskel reads TEXCOORD_0 and " +
                    "TEXCOORD_1");
    return uint32_t(set);
}

// The matrix of a KHR_texture_transform object (identity without one).
glm::mat3 transform_matrix(const tinygltf::Value* object, const std::string& what) {
    if (object == nullptr) return glm::mat3(1.0f);
    const std::string name = what + " KHR_texture_transform";
    return texture_transform(vec2_member(*object, "offset", glm::vec2(0.0f), name),
                             number_member(*object, "rotation", 0.0f, name),
                             vec2_member(*object, "scale", glm::vec2(1.0f), name));
}

}  // namespace

TextureInfoJson texture_info(const tinygltf::TextureInfo& info, const std::string& what) {
    return {info.index, info.texCoord, transform_extension(info.extensions, what)};
}

TextureInfoJson texture_info(const tinygltf::NormalTextureInfo& info, const std::string& what) {
    return {info.index, info.texCoord, transform_extension(info.extensions, what)};
}

TextureInfoJson texture_info(const tinygltf::Value& object, const std::string& what) {
    if (!object.IsObject()) throw Error(what + " is not an object");
    TextureInfoJson info;
    info.index = integer_member(object, "index", -1, what);
    if (info.index < 0)
        throw Error(what + ": texture index " + std::to_string(info.index) + " is negative");
    info.texcoord = integer_member(object, "texCoord", 0, what);
    if (object.Has("extensions")) {
        const tinygltf::Value& extensions = object.Get("extensions");
        if (!extensions.IsObject()) throw Error(what + ": extensions is not an object");
        if (extensions.Has("KHR_texture_transform")) {
            info.transform = &extensions.Get("KHR_texture_transform");
            if (!info.transform->IsObject())
                throw Error(what + ": KHR_texture_transform is not an object");
        }
    }
    return info;
}

glm::mat3 texture_transform(glm::vec2 offset, float rotation, glm::vec2 scale) {
    const float c = std::cos(rotation), s = std::sin(rotation);
    // Columns (glm is column-major): T = [e0 e1 (offset, 1)], R = [(c, -s, 0) (s, c, 0) e2].
    const glm::mat3 translate(1, 0, 0, 0, 1, 0, offset.x, offset.y, 1);
    const glm::mat3 rotate(c, -s, 0, s, c, 0, 0, 0, 1);
    const glm::mat3 scale_matrix(scale.x, 0, 0, 0, scale.y, 0, 0, 0, 1);
    return translate * rotate * scale_matrix;
}

TextureReader::TextureReader(const tinygltf::Model& model, ImageCache& images, Warn warn)
    : m_model(model), m_images(images), m_warn(std::move(warn)) {}

TextureRef TextureReader::read(const TextureInfoJson& info, const std::string& what) {
    if (info.index == -1) return {};
    if (info.index < 0 || size_t(info.index) >= m_model.textures.size())
        throw Error(what + ": texture " + std::to_string(info.index) +
                    " does not exist (the file has " + std::to_string(m_model.textures.size()) +
                    ")");
    const tinygltf::Texture& texture = m_model.textures[size_t(info.index)];
    const std::string name = what + ": texture " + std::to_string(info.index);
    TextureRef ref;
    ref.texcoord = uv_set(info, what);
    ref.transform = transform_matrix(info.transform, what);
    try {
        ref.sampler = sampler(texture.sampler);
        if (texture.source == -1) {
            if (m_sourceless.insert(info.index).second)
                m_warn("texture " + std::to_string(info.index) +
                       " has no image source that vkskel reads: ignored");
            return {};
        }
        ref.image = m_images.get(texture.source);
    } catch (const Error& e) {
        throw Error(name + ": " + e.what());
    }
    return ref;
}

// Sampler `index` (-1: none, i.e. repeat and linear filtering).
Sampler TextureReader::sampler(int index) const {
    if (index == -1) return {};
    if (index < 0 || size_t(index) >= m_model.samplers.size())
        throw Error("sampler " + std::to_string(index) + " does not exist (the file has " +
                    std::to_string(m_model.samplers.size()) + ")");
    const tinygltf::Sampler& source = m_model.samplers[size_t(index)];
    const std::string name = "sampler " + std::to_string(index);
    check_filters(source, name);
    return {.wrap_s = wrap_mode(source.wrapS, "wrapS", name),
            .wrap_t = wrap_mode(source.wrapT, "wrapT", name),
            .nearest = source.magFilter == kNearest};
}

}  // namespace vkskel::gltf
