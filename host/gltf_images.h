#pragma once
// glTF images -> decoded RGBA8 TextureImages; internal to vkskel_scene.
// While tinygltf parses, keep_encoded_image keeps the encoded bytes of data: URI and external
// images (bufferView images are read later, from the validated view). An ImageCache decodes an
// image the first time a texture asks for it, so images that no texture uses cost no decoding
// and may even be missing. Problems throw vkskel::Error without the file name.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "host/gltf_accessor.h"
#include "host/scene.h"

namespace vkskel::gltf {

// The largest width or height accepted (the memory budget bounds the product too).
constexpr uint32_t kMaxImageSide = 32768;

// tinygltf's image callback: keeps the encoded bytes of data: URI and external images in
// image->image (as_is); touches nothing of bufferView images.
bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                        int width, int height, const unsigned char* bytes, int size, void*);

// tinygltf's warnings without its lines about external images it could not read: the loader
// reports those itself, as errors, for the images that a texture uses.
std::string without_image_file_warnings(const std::string& warnings);

// Decodes a PNG or JPEG (8 or 16 bits, 1 to 4 channels) to 8-bit RGBA, rows top to bottom.
// Refuses other formats, and sizes past kMaxImageSide or the budget before decoding.
TextureImage decode_image(std::span<const unsigned char> encoded, const std::string& name,
                          MemoryBudget& budget);

// Decodes glTF images on first use into `images` (Scene::images).
class ImageCache {
public:
    // Reads an external file whose bytes tinygltf did not deliver (throws Error with the reason).
    using ReadFile = std::function<std::vector<unsigned char>(const std::string& path)>;

    ImageCache(const tinygltf::Model& model, std::string base_dir, ReadFile read,
               MemoryBudget& budget, std::vector<TextureImage>& images);

    // The index in `images` of glTF image `index`, decoded the first time it is asked for.
    int32_t get(int index);

private:
    std::vector<unsigned char> external_bytes(const tinygltf::Image& image) const;

    const tinygltf::Model& m_model;
    std::string m_base_dir;
    ReadFile m_read;
    MemoryBudget& m_budget;
    std::vector<TextureImage>& m_images;
    std::vector<int32_t> m_decoded;  // per glTF image: index in m_images, -1 = not yet
};

}  // namespace vkskel::gltf
