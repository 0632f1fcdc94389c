#pragma once
// One preview frame on the device: the tone-map kernel turns the film (each pixel over its own
// sample count) into 8-bit words with the skeleton overlay (when set) and the text band over
// them, a copy puts them into the acquired swapchain image, and the image is presented. One
// frame in flight.
#include <cstdint>
#include <vector>

#include "host/buffer.h"
#include "host/film.h"
#include "host/pipeline.h"
#include "host/preview_swapchain.h"
#include "shared/preview.h"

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

    // Draws `overlay` (one pixel per film pixel) over the frames from now on, or with null no
    // overlay; frames whose film has another size than the overlay show none.
    void set_overlay(const std::vector<shared::OverlayPixel>* overlay);

    // Waits for the frame in flight.
    void wait() const;

    // The last frame shown (the kernel's output, the film's size), as 8-bit RGB rows; waits
    // for it.
    std::vector<uint8_t> shown_rgb(uint32_t& width, uint32_t& height) const;

private:
    void bind(const Film& film, size_t text_uints);
    bool overlay_fits(const Film& film) const;
    void record(vk::CommandBuffer cmd, const Swapchain& swapchain, uint32_t index, const Film& film,
                float exposure_ev) const;

    const Device& m_device;
    Kernels m_kernels;
    Buffer m_pixels, m_text, m_overlay;
    vk::raii::BufferView m_film_view{nullptr}, m_overlay_view{nullptr};
    size_t m_overlay_pixels = 0;  // 0: no overlay
    uint32_t m_shown_width = 0, m_shown_height = 0, m_shown_flags = 0;
    vk::raii::CommandPool m_pool{nullptr};
    vk::raii::CommandBuffers m_commands{nullptr};
    vk::raii::Semaphore m_acquired{nullptr};
    vk::raii::Fence m_done{nullptr};
};

}  // namespace vkskel
