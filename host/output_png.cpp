#include "host/output_png.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <vector>

#include "host/atomic_file.h"
#include "host/error.h"
#include "host/output_exr.h"

namespace vkskel {
namespace {

// The extension of path in lower case, with its dot ("" when none).
std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

float linear_to_srgb(float linear) {
    // NaN and negative values are black; the curve saturates at 1.
    if (!(linear > 0.0f)) return 0.0f;
    if (linear >= 1.0f) return 1.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

uint8_t encode_srgb8(float linear, float exposure_ev) {
    float encoded = linear_to_srgb(linear * std::exp2(exposure_ev));
    return uint8_t(std::lround(encoded * 255.0f));
}

void write_png(const std::string& path, const Image& image, float exposure_ev) {
    size_t pixels = size_t(image.width) * image.height;
    if (pixels == 0 || image.rgb.size() != pixels * 3)
        throw Error("cannot write '" + path + "': the image is empty or inconsistent");
    if (image.width > uint32_t(INT32_MAX / 3) || image.height > uint32_t(INT32_MAX))
        throw Error("cannot write '" + path + "': too large for PNG");
    // Exposure and the sRGB curve, one byte per channel.
    std::vector<uint8_t> bytes(image.rgb.size());
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = encode_srgb8(image.rgb[i], exposure_ev);
    // Encode in memory, then write the bytes with checked, atomic I/O.
    std::string png;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
    };
    int stride = int(image.width) * 3;
    if (!stbi_write_png_to_func(append, &png, int(image.width), int(image.height), 3, bytes.data(),
                                stride))
        throw Error("cannot write '" + path + "': PNG encoding failed");
    write_text_atomically(path, png);
}

void write_image(const std::string& path, const Image& image, const ImageMetadata& meta,
                 float exposure_ev) {
    std::string ext = lower_extension(path);
    if (ext == ".exr") return write_exr(path, image, meta);
    if (ext == ".png") return write_png(path, image, exposure_ev);
    throw Error("cannot write '" + path + "': unknown image format '" + ext +
                "' (use .exr or .png)");
}

}  // namespace vkskel
