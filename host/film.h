#pragma once
// The film: per-pixel sums of radiance and of the first-hit albedo, normal and depth, kept on
// the device and read back as an Image averaged over the samples taken.
#include <cstdint>

#include "host/buffer.h"
#include "host/image.h"

namespace vkskel {

class Film {
public:
    // Throws Error when the film is larger than one allocation of the device.
    Film(const Device& device, uint32_t width, uint32_t height);

    const Buffer& buffer() const { return m_pixels; }
    uint32_t width() const { return m_width; }
    uint32_t height() const { return m_height; }
    void record_clear(vk::CommandBuffer cmd) const;

    // The image so far: sums divided by `spp` (the samples every pixel has received).
    Image read(const Device& device, uint32_t spp) const;

private:
    uint32_t m_width, m_height;
    Buffer m_pixels;
};

}  // namespace vkskel
