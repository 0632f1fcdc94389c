#pragma once
// glTF materials -> vkskel::Material: the metallic-roughness factors and textures, alpha, and the
// extensions DESIGN.md section 3 names (emissive_strength, specular, ior, transmission, volume).
// Internal to vkskel_scene; problems throw vkskel::Error without the file name.
#include <vector>

#include <tiny_gltf.h>

#include "host/gltf_textures.h"
#include "host/scene.h"

namespace vkskel::gltf {

// The file's materials in glTF order; each texture's image is decoded through `textures`.
std::vector<Material> convert_materials(const tinygltf::Model& model, TextureReader& textures,
                                        const Warn& warn);

}  // namespace vkskel::gltf
