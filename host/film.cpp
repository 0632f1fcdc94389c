#include "host/film.h"

#include <algorithm>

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

}  // namespace

Film::Film(const Device& device, uint32_t width, uint32_t height)
    : m_width(width), m_height(height),
      m_pixels(device, vk::DeviceSize(width) * height * sizeof(shared::FilmPixel)) {}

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
    return image;
}

}  // namespace vkskel
