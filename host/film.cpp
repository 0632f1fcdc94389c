#include "host/film.h"

#include <algorithm>
#include <string>

#include "shared/wavefront.h"

namespace vkskel {
namespace {

// The unbiased variance of the mean of n samples with the given sum and sum of squares.
float variance_of_mean(double sum, double sum_sq, uint32_t n) {
    if (n < 2) return 0.0f;
    double mean = sum / n;
    double variance = std::max(0.0, (sum_sq - n * mean * mean) / (n - 1));
    return float(variance / n);
}

// A distinct, bright colour for skeleton node `id` (a hash into [0.2, 1]^3); black for none.
glm::vec3 node_colour(uint32_t id_plus_one) {
    if (id_plus_one == 0) return glm::vec3(0.0f);
    uint32_t h = id_plus_one * 0x9E3779B1u;
    h ^= h >> 15, h *= 0x85EBCA77u, h ^= h >> 13;
    return 0.2f + 0.8f * glm::vec3(h & 255u, (h >> 8) & 255u, (h >> 16) & 255u) / 255.0f;
}

// The skeleton layer: each pixel's node colour, or nothing when no pixel maps to a node.
std::vector<float> skeleton_layer(const std::vector<shared::FilmPixel>& pixels) {
    bool any = std::any_of(pixels.begin(), pixels.end(), [](const auto& p) { return p.normal.w > 0; });
    if (!any) return {};
    std::vector<float> layer;
    layer.reserve(3 * pixels.size());
    for (const auto& p : pixels) {
        glm::vec3 c = node_colour(uint32_t(p.normal.w));
        layer.insert(layer.end(), {c.x, c.y, c.z});
    }
    return layer;
}

}  // namespace

Film::Film(const Device& device, uint32_t width, uint32_t height)
    : m_width(width),
      m_height(height),
      m_pixels(device, vk::DeviceSize(width) * height * sizeof(shared::FilmPixel),
               "a " + std::to_string(width) + "x" + std::to_string(height) + " film") {}

void Film::record_clear(vk::CommandBuffer cmd) const {
    cmd.fillBuffer(m_pixels.handle(), 0, VK_WHOLE_SIZE, 0);
}

Image Film::read(const Device& device, uint32_t spp) const {
    size_t count = size_t(m_width) * m_height;
    auto pixels = m_pixels.download<shared::FilmPixel>(device, count);
    float scale = spp > 0 ? 1.0f / float(spp) : 0.0f;
    Image image;
    image.width = m_width;
    image.height = m_height;
    image.rgb.resize(3 * count);
    image.albedo.resize(3 * count);
    image.normal.resize(3 * count);
    image.depth.resize(count);
    image.variance.resize(3 * count);
    for (size_t i = 0; i < count; ++i) {
        const auto& p = pixels[i];
        for (int c = 0; c < 3; ++c) {
            image.rgb[3 * i + c] = p.radiance[c] * scale;
            image.albedo[3 * i + c] = p.albedo[c] * scale;
            image.normal[3 * i + c] = p.normal[c] * scale;
            image.variance[3 * i + c] = variance_of_mean(p.radiance[c], p.radiance_sq[c], spp);
        }
        image.depth[i] = p.albedo.w * scale;
    }
    image.skeleton = skeleton_layer(pixels);
    return image;
}

}  // namespace vkskel
