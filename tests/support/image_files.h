#pragma once
// Small PNG and JPEG files in memory for the loader's image tests: 8-bit PNG and JPEG through
// stb_image_write, 16-bit PNG and header-only PNGs (absurd sizes) written here.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>

namespace vkskel::image_test {

// stb_image_write's callback: appends to a std::string.
inline void append(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), size_t(size));
}

// An 8-bit PNG of `channels` (1 to 4) per texel, rows top to bottom.
inline std::string png(int width, int height, int channels, const std::vector<uint8_t>& texels) {
    std::string out;
    if (!stbi_write_png_to_func(append, &out, width, height, channels, texels.data(),
                                width * channels))
        throw std::runtime_error("stbi_write_png_to_func failed");
    return out;
}

// A baseline JPEG (1 or 3 channels).
inline std::string jpeg(int width, int height, int channels, const std::vector<uint8_t>& texels,
                        int quality = 100) {
    std::string out;
    if (!stbi_write_jpg_to_func(append, &out, width, height, channels, texels.data(), quality))
        throw std::runtime_error("stbi_write_jpg_to_func failed");
    return out;
}

// Big-endian uint32 as 4 bytes (PNG's byte order).
inline std::string be32(uint32_t v) {
    return {char(v >> 24), char((v >> 16) & 0xFF), char((v >> 8) & 0xFF), char(v & 0xFF)};
}

// CRC-32 (ISO 3309, the polynomial PNG uses), bit by bit.
inline uint32_t crc32(const std::string& bytes) {
    uint32_t crc = 0xFFFFFFFFu;
    for (char byte : bytes) {
        crc ^= uint8_t(byte);
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

// Adler-32 (RFC 1950), zlib's checksum.
inline uint32_t adler32(const std::string& bytes) {
    uint32_t a = 1, b = 0;
    for (char byte : bytes) {
        a = (a + uint8_t(byte)) % 65521u;
        b = (b + a) % 65521u;
    }
    return b << 16 | a;
}

// One PNG chunk: length, type, data, CRC of type and data.
inline std::string chunk(const std::string& type, const std::string& data) {
    return be32(uint32_t(data.size())) + type + data + be32(crc32(type + data));
}

// A zlib stream of stored (uncompressed) deflate blocks.
inline std::string zlib_stored(const std::string& data) {
    std::string out = "\x78\x01";
    size_t at = 0;
    do {
        const size_t n = std::min<size_t>(65535, data.size() - at);
        const bool last = at + n == data.size();
        out += char(last ? 1 : 0);
        out += {char(n & 0xFF), char(n >> 8), char(~n & 0xFF), char((~n >> 8) & 0xFF)};
        out += data.substr(at, n);
        at += n;
    } while (at < data.size());
    return out + be32(adler32(data));
}

// The PNG signature and an IHDR chunk (colour type 0 grey, 2 RGB, 4 grey-alpha, 6 RGBA).
inline std::string png_start(uint32_t width, uint32_t height, int bit_depth, int colour_type) {
    const std::string ihdr =
        be32(width) + be32(height) + std::string{char(bit_depth), char(colour_type), 0, 0, 0};
    return std::string("\x89PNG\r\n\x1A\n", 8) + chunk("IHDR", ihdr);
}

// A 16-bit PNG of `channels` (1 to 4) per texel, big-endian samples, rows top to bottom.
inline std::string png16(int width, int height, int channels,
                         const std::vector<uint16_t>& samples) {
    static const int kColourType[5] = {0, 0, 4, 2, 6};
    std::string raw;
    for (int y = 0; y < height; ++y) {
        raw += '\0';  // filter type None
        for (int i = 0; i < width * channels; ++i) {
            const uint16_t v = samples[size_t(y * width * channels + i)];
            raw += {char(v >> 8), char(v & 0xFF)};
        }
    }
    return png_start(uint32_t(width), uint32_t(height), 16, kColourType[channels]) +
           chunk("IDAT", zlib_stored(raw)) + chunk("IEND", "");
}

// A PNG whose header claims width x height RGBA texels, with (far too little) pixel data.
inline std::string png_header_only(uint32_t width, uint32_t height) {
    return png_start(width, height, 8, 6) + chunk("IDAT", zlib_stored(std::string(4, '\0'))) +
           chunk("IEND", "");
}

}  // namespace vkskel::image_test
