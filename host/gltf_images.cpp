#include "host/gltf_images.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstring>
#include <sstream>
#include <utility>

#include <stb/stb_image.h>

#include "host/error.h"

namespace vkskel::gltf {
namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                        '\r', '\n', 0x1A, '\n'};
constexpr std::array<unsigned char, 3> kJpegSignature = {0xFF, 0xD8, 0xFF};

// tinygltf's warning lines about an external image file it could not read.
constexpr std::array<const char*, 4> kImageFileWarnings = {
    "File not found : ", "File read error : ", "File is empty : ",
    "Failed to load external 'uri' for image["};

bool starts_with(std::span<const unsigned char> bytes, std::span<const unsigned char> prefix) {
    return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

// "PNG" or "JPEG" from the first bytes (glTF allows these two; the mimeType is not trusted).
const char* image_format(std::span<const unsigned char> encoded) {
    if (starts_with(encoded, kPngSignature)) return "PNG";
    if (starts_with(encoded, kJpegSignature)) return "JPEG";
    return nullptr;
}

// The entropy-coded data of a JPEG scan from `i` on: the offset of the marker after it (0xFF
// followed by neither a stuffed 0x00 nor a restart marker).
size_t skip_scan_data(std::span<const unsigned char> jpeg, size_t i) {
    for (; i + 1 < jpeg.size(); ++i) {
        const unsigned char next = jpeg[i + 1];
        if (jpeg[i] == 0xFF && next != 0x00 && !(next >= 0xD0 && next <= 0xD7)) return i;
    }
    return jpeg.size();
}

// Refuses a JPEG whose Huffman table (DHT segment) lists more than 256 codes: stb_image 2.27
// writes past its 257-entry array on such tables before it gives up on the file.
void check_huffman_tables(std::span<const unsigned char> jpeg) {
    size_t i = 2;  // after the SOI marker
    while (i + 3 < jpeg.size()) {
        if (jpeg[i] != 0xFF) return;  // not a marker: stb_image refuses the file itself
        const unsigned char marker = jpeg[i + 1];
        if (marker == 0xFF) {  // a fill byte
            ++i;
            continue;
        }
        if (marker == 0xD9) return;                                  // end of image
        if ((marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {  // no length
            i += 2;
            continue;
        }
        const size_t end = i + 2 + (size_t(jpeg[i + 2]) << 8 | jpeg[i + 3]);
        // The tables of a DHT segment: class and id, 16 code counts, the codes.
        for (size_t t = i + 4; marker == 0xC4 && t + 17 <= std::min(end, jpeg.size());) {
            size_t codes = 0;
            for (size_t k = 1; k <= 16; ++k) codes += jpeg[t + k];
            if (codes > 256)
                throw Error("the JPEG has a Huffman table of " + std::to_string(codes) +
                            " codes, more than 256");
            t += 17 + codes;
        }
        i = marker == 0xDA ? skip_scan_data(jpeg, end) : end;
    }
}

// How messages name image `index`: its name, else its file.
std::string image_label(const tinygltf::Image& image, int index) {
    std::string label = "image " + std::to_string(index);
    if (!image.name.empty()) return label + " '" + image.name + "'";
    if (!image.uri.empty()) return label + " ('" + image.uri + "')";
    return label;
}

// The name kept in TextureImage::name.
std::string image_name(const tinygltf::Image& image, int index) {
    if (!image.name.empty()) return image.name;
    if (!image.uri.empty()) return image.uri;
    return "image " + std::to_string(index);
}

// The value of a hexadecimal digit, or -1.
int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

// A URI's %XX escapes decoded (relative URIs name files next to the .gltf).
std::string url_decode(const std::string& uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        const int high = uri[i] == '%' && i + 2 < uri.size() ? hex_digit(uri[i + 1]) : -1;
        const int low = high >= 0 ? hex_digit(uri[i + 2]) : -1;
        if (low >= 0) {
            out += char(16 * high + low);
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

// Why stb_image failed last (on this thread).
std::string failure_reason() {
    const char* reason = stbi_failure_reason();
    return reason ? reason : "unknown reason";
}

// 16-bit channel value to 8 bits, rounded to nearest.
uint8_t to_8_bit(uint16_t value) {
    return uint8_t((uint32_t(value) * 255u + 32767u) / 65535u);
}

// stb_image's output, freed when it goes out of scope.
struct StbPixels {
    void* data = nullptr;
    ~StbPixels() { stbi_image_free(data); }
};

// Decodes into RGBA8 through stb_image (16-bit images through its 16-bit path, then rounded).
std::vector<uint8_t> decode_rgba8(std::span<const unsigned char> encoded, bool sixteen_bit,
                                  size_t texels) {
    int width = 0, height = 0, channels = 0;
    StbPixels pixels;
    const int size = int(encoded.size());
    pixels.data = sixteen_bit ? static_cast<void*>(stbi_load_16_from_memory(
                                    encoded.data(), size, &width, &height, &channels, 4))
                              : static_cast<void*>(stbi_load_from_memory(
                                    encoded.data(), size, &width, &height, &channels, 4));
    if (pixels.data == nullptr) return {};
    if (size_t(width) * size_t(height) != texels)
        throw Error("decodes to " + std::to_string(width) + " x " + std::to_string(height) +
                    " pixels, not the size its header gives");
    std::vector<uint8_t> rgba(4 * texels);
    if (sixteen_bit) {
        const auto* source = static_cast<const uint16_t*>(pixels.data);
        std::transform(source, source + rgba.size(), rgba.begin(), to_8_bit);
    } else {
        std::memcpy(rgba.data(), pixels.data, rgba.size());
    }
    return rgba;
}

}  // namespace

bool keep_encoded_image(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    if (image->bufferView >= 0) return true;  // read from the validated view when used
    if (size > 0) image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

std::string without_image_file_warnings(const std::string& warnings) {
    std::istringstream lines(warnings);
    std::string line, out;
    while (std::getline(lines, line)) {
        const bool image_file =
            std::any_of(kImageFileWarnings.begin(), kImageFileWarnings.end(),
                        [&line](const char* prefix) { return line.rfind(prefix, 0) == 0; });
        if (!image_file) out += line + "\n";
    }
    return out;
}

TextureImage decode_image(std::span<const unsigned char> encoded, const std::string& name,
                          MemoryBudget& budget) {
    if (encoded.empty()) throw Error("no image data");
    const char* format = image_format(encoded);
    if (format == nullptr) throw Error("not a PNG or JPEG image");
    if (encoded.size() > size_t(INT_MAX))
        throw Error(std::to_string(encoded.size()) + " bytes, more than 2^31");
    const std::string kind = format;
    if (kind == "JPEG") check_huffman_tables(encoded);
    int width = 0, height = 0, channels = 0;
    if (!stbi_info_from_memory(encoded.data(), int(encoded.size()), &width, &height, &channels))
        throw Error("cannot decode the " + kind + " (" + failure_reason() + ")");
    const std::string size = std::to_string(width) + " x " + std::to_string(height);
    if (width < 1 || height < 1) throw Error("the " + kind + " is " + size + " pixels");
    if (uint32_t(width) > kMaxImageSide || uint32_t(height) > kMaxImageSide)
        throw Error("the " + kind + " is " + size + " pixels, more than the limit of " +
                    std::to_string(kMaxImageSide) + " per side");
    const bool sixteen_bit = stbi_is_16_bit_from_memory(encoded.data(), int(encoded.size()));
    const size_t texels = size_t(width) * size_t(height);
    // The decoded image, and stb_image's buffer while it is converted.
    const uint64_t scratch = uint64_t(texels) * (sixteen_bit ? 8 : 4);
    budget.take(texels, 4, "the " + size + " " + kind);
    budget.take(scratch, 1, "decoding the " + size + " " + kind);
    TextureImage image;
    image.name = name;
    image.width = uint32_t(width);
    image.height = uint32_t(height);
    image.rgba = decode_rgba8(encoded, sixteen_bit, texels);
    budget.release(scratch);
    if (image.rgba.empty())
        throw Error("cannot decode the " + kind + " (" + failure_reason() + ")");
    return image;
}

ImageCache::ImageCache(const tinygltf::Model& model, std::string base_dir, ReadFile read,
                       MemoryBudget& budget, std::vector<TextureImage>& images)
    : m_model(model),
      m_base_dir(std::move(base_dir)),
      m_read(std::move(read)),
      m_budget(budget),
      m_images(images),
      m_decoded(model.images.size(), -1) {}

int32_t ImageCache::get(int index) {
    if (index < 0 || size_t(index) >= m_model.images.size())
        throw Error("image " + std::to_string(index) + " does not exist (the file has " +
                    std::to_string(m_model.images.size()) + ")");
    if (m_decoded[size_t(index)] >= 0) return m_decoded[size_t(index)];
    const tinygltf::Image& image = m_model.images[size_t(index)];
    const std::string label = image_label(image, index);
    try {
        std::vector<unsigned char> external;
        std::span<const unsigned char> encoded;
        if (image.bufferView >= 0)
            encoded = buffer_view(m_model, image.bufferView, "its bufferView");
        else if (image.as_is)
            encoded = image.image;
        else
            encoded = external = external_bytes(image);
        m_images.push_back(decode_image(encoded, image_name(image, index), m_budget));
    } catch (const Error& e) {
        throw Error(label + ": " + e.what());
    }
    return m_decoded[size_t(index)] = int32_t(m_images.size() - 1);
}

// An external image tinygltf could not read: read again here for the reason (or the bytes).
std::vector<unsigned char> ImageCache::external_bytes(const tinygltf::Image& image) const {
    const std::string path = m_base_dir + "/" + url_decode(image.uri);
    std::vector<unsigned char> bytes;
    try {
        bytes = m_read(path);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    if (bytes.empty()) throw Error(path + ": file is empty");
    return bytes;
}

}  // namespace vkskel::gltf
