#pragma once
// One preview frame on the device: the tone-map kernel turns the film (each pixel over its own
// sample count) into 8-bit words with the text band over them, a copy puts them into the
// acquired swapchain image, and the image is presented. One frame in flight.
#include <cstdint>
#include <vector>

#include "host/buffer.h"
#include "host/film.h"
#include "host/pipeline.h"
#include "host/preview_swapchain.h"

namespace vkskel {

class FramePresenter {
public:
    explicit FramePresenter(const Device& device);
    ~FramePresenter();
    FramePresenter(const FramePresenter&) = delete;
    FramePresenter& operator=(const FramePresenter&) = delete;

    // Shows `film` at `exposure_ev` with `text` (preview_text's band) over it, and says whether
    // a frame was shown and whether the swapchain must be recreated (out of date, suboptimal).
    enum class Shown { frame, frame_then_recreate, recreate };
    Shown show(Swapchain& swapchain, const Film& film, float exposure_ev,
               const std::vector<uint32_t>& text);

    // Waits for the frame in flight.
    void wait() const;

private:
    void bind(const Film& film, size_t text_uints);
    void record(vk::CommandBuffer cmd, const Swapchain& swapchain, uint32_t index, const Film& film,
                float exposure_ev) const;

    const Device& m_device;
    Kernels m_kernels;
    Buffer m_pixels, m_text;
    vk::Buffer m_bound_film;
    vk::raii::CommandPool m_pool{nullptr};
    vk::raii::CommandBuffers m_commands{nullptr};
    vk::raii::Semaphore m_acquired{nullptr};
    vk::raii::Fence m_done{nullptr};
};

}  // namespace vkskel
