#pragma once
// glTF textureInfo -> TextureRef: the texture, its image (decoded through an ImageCache), its
// sampler, the uv set and KHR_texture_transform. Internal to vkskel_scene; problems throw
// vkskel::Error without the file name.
#include <functional>
#include <set>
#include <string>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "host/gltf_images.h"
#include "host/scene.h"

namespace vkskel::gltf {

// Receives one warning line.
using Warn = std::function<void(const std::string&)>;

// A textureInfo as the loader reads it, whichever glTF object held it.
struct TextureInfoJson {
    int index = -1;                              // -1: no texture
    int texcoord = 0;                            // TEXCOORD_n
    const tinygltf::Value* transform = nullptr;  // its KHR_texture_transform object, if any
};

// The textureInfo of core material properties.
TextureInfoJson texture_info(const tinygltf::TextureInfo& info, const std::string& what);
TextureInfoJson texture_info(const tinygltf::NormalTextureInfo& info, const std::string& what);
// A textureInfo inside an extension object (e.g. transmissionTexture); its fields checked.
TextureInfoJson texture_info(const tinygltf::Value& object, const std::string& what);

// KHR_texture_transform as one matrix, uv' = T(offset) R(rotation) S(scale) (u, v, 1), where
// R (u, v) = (cos r u + sin r v, -sin r u + cos r v) turns (1, 0) towards (0, -1): counter-
// clockwise as the image is drawn (v down). This is the direction of the extension's text, of the
// implementations and of its TextureTransformTest sample model; the GLSL listing in the
// extension's README, read as column-major, turns the other way (KhronosGroup/glTF issue 1563).
glm::mat3 texture_transform(glm::vec2 offset, float rotation, glm::vec2 scale);

// Resolves textureInfos, warning once per texture that has no image source.
class TextureReader {
public:
    TextureReader(const tinygltf::Model& model, ImageCache& images, Warn warn);

    // The TextureRef of a textureInfo (`what` names it in messages, e.g. "material 'm'
    // baseColorTexture"); no texture when it has none or its texture has no image.
    TextureRef read(const TextureInfoJson& info, const std::string& what);

private:
    Sampler sampler(int index) const;

    const tinygltf::Model& m_model;
    ImageCache& m_images;
    Warn m_warn;
    std::set<int> m_sourceless;  // textures already warned about
};

}  // namespace vkskel::gltf
