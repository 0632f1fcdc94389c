#pragma once
// The preview window's swapchain on the rendering device: an 8-bit format the tone-map kernel
// can fill (UNORM or SRGB, RGBA or BGRA), images written by transfer copies (the one usage
// every surface supports besides colour attachment), one "copied" semaphore per image, and
// recreation when the window changes size or the surface says the swapchain is out of date.
#include <cstdint>
#include <optional>
#include <vector>

#include "host/device.h"

namespace vkskel {

class Swapchain {
public:
    // Throws vkskel::Error when the device's queue cannot present to the surface.
    Swapchain(const Device& device, const vk::raii::SurfaceKHR& surface, vk::Extent2D wanted);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // A new swapchain for the window's size now (the old one is retired into it).
    void recreate(vk::Extent2D wanted);

    vk::Extent2D extent() const { return m_extent; }
    uint32_t tone_flags() const { return m_tone_flags; }  // shared::PREVIEW_* for the format
    vk::Image image(uint32_t index) const { return m_images[index]; }
    vk::Semaphore copied(uint32_t index) const { return *m_copied[index]; }

    // The next image, signalling `acquired`; nullopt when the swapchain is out of date.
    std::optional<uint32_t> acquire(vk::Semaphore acquired);

    // Presents after copied(index); false when the swapchain should be recreated.
    bool present(uint32_t index);

private:
    void choose_format();

    const Device& m_device;
    const vk::raii::SurfaceKHR& m_surface;
    vk::SurfaceFormatKHR m_format;
    vk::PresentModeKHR m_present_mode = vk::PresentModeKHR::eFifo;
    uint32_t m_tone_flags = 0;
    vk::Extent2D m_extent;
    vk::raii::SwapchainKHR m_swapchain{nullptr};
    std::vector<vk::Image> m_images;
    std::vector<vk::raii::Semaphore> m_copied;
};

}  // namespace vkskel
