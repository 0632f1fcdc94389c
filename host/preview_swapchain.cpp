#include "host/preview_swapchain.h"

#include <algorithm>

#include "host/error.h"
#include "shared/preview.h"

namespace vkskel {
namespace {

// Formats the kernel writes as packed 8-bit words, best first; SRGB ones encode by themselves.
struct FormatChoice {
    vk::Format format;
    uint32_t flags;
};
const FormatChoice FORMATS[] = {
    {vk::Format::eB8G8R8A8Unorm, shared::PREVIEW_SRGB_CURVE | shared::PREVIEW_SWAP_RB},
    {vk::Format::eR8G8B8A8Unorm, shared::PREVIEW_SRGB_CURVE},
    {vk::Format::eB8G8R8A8Srgb, shared::PREVIEW_SWAP_RB},
    {vk::Format::eR8G8B8A8Srgb, 0u},
};

// The surface's fixed extent, or the window's clamped to what the surface allows.
vk::Extent2D pick_extent(const vk::SurfaceCapabilitiesKHR& caps, vk::Extent2D wanted) {
    if (caps.currentExtent.width != UINT32_MAX) return caps.currentExtent;
    return {std::clamp(wanted.width, caps.minImageExtent.width, caps.maxImageExtent.width),
            std::clamp(wanted.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
}

vk::CompositeAlphaFlagBitsKHR pick_alpha(vk::CompositeAlphaFlagsKHR supported) {
    for (auto alpha :
         {vk::CompositeAlphaFlagBitsKHR::eOpaque, vk::CompositeAlphaFlagBitsKHR::eInherit,
          vk::CompositeAlphaFlagBitsKHR::ePreMultiplied,
          vk::CompositeAlphaFlagBitsKHR::ePostMultiplied})
        if (supported & alpha) return alpha;
    return vk::CompositeAlphaFlagBitsKHR::eOpaque;
}

}  // namespace

Swapchain::Swapchain(const Device& device, const vk::raii::SurfaceKHR& surface, vk::Extent2D wanted)
    : m_device(device), m_surface(surface) {
    if (!device.physical().getSurfaceSupportKHR(device.queue_family(), *surface))
        throw Error("--preview: " + device.info().name +
                    " cannot present to this window from its compute queue (try another --device)");
    choose_format();
    // Mailbox never blocks the renderer on the display; FIFO is there everywhere.
    auto modes = device.physical().getSurfacePresentModesKHR(*surface);
    if (std::find(modes.begin(), modes.end(), vk::PresentModeKHR::eMailbox) != modes.end())
        m_present_mode = vk::PresentModeKHR::eMailbox;
    recreate(wanted);
}

Swapchain::~Swapchain() {
    try {
        m_device.device().waitIdle();
    } catch (...) {
        // Going anyway: nothing else can be done in a destructor.
    }
}

void Swapchain::choose_format() {
    auto formats = m_device.physical().getSurfaceFormatsKHR(*m_surface);
    for (const FormatChoice& choice : FORMATS)
        for (const auto& f : formats)
            if (f.format == choice.format && f.colorSpace == vk::ColorSpaceKHR::eSrgbNonlinear) {
                m_format = f;
                m_tone_flags = choice.flags;
                return;
            }
    throw Error("--preview: the window offers no 8-bit RGBA or BGRA sRGB format");
}

void Swapchain::recreate(vk::Extent2D wanted) {
    auto caps = m_device.physical().getSurfaceCapabilitiesKHR(*m_surface);
    if (!(caps.supportedUsageFlags & vk::ImageUsageFlagBits::eTransferDst))
        throw Error("--preview: the window's images cannot be copied to");
    m_extent = pick_extent(caps, wanted);
    uint32_t count = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) count = std::min(count, caps.maxImageCount);

    vk::SwapchainCreateInfoKHR info({}, *m_surface, count, m_format.format, m_format.colorSpace,
                                    m_extent, 1, vk::ImageUsageFlagBits::eTransferDst,
                                    vk::SharingMode::eExclusive, {}, caps.currentTransform,
                                    pick_alpha(caps.supportedCompositeAlpha), m_present_mode,
                                    VK_TRUE, *m_swapchain);
    // Everything that used the old swapchain has finished before it goes.
    m_device.device().waitIdle();
    vk::raii::SwapchainKHR next(m_device.device(), info);
    m_copied.clear();
    m_swapchain = std::move(next);
    m_images = m_swapchain.getImages();
    for (size_t i = 0; i < m_images.size(); ++i)
        m_copied.emplace_back(m_device.device(), vk::SemaphoreCreateInfo{});
}

std::optional<uint32_t> Swapchain::acquire(vk::Semaphore acquired) {
    try {
        auto [result, index] = m_swapchain.acquireNextImage(UINT64_MAX, acquired);
        if (result != vk::Result::eSuccess && result != vk::Result::eSuboptimalKHR)
            return std::nullopt;
        return index;
    } catch (const vk::OutOfDateKHRError&) {
        return std::nullopt;
    }
}

bool Swapchain::present(uint32_t index) {
    vk::Semaphore wait = *m_copied[index];
    vk::SwapchainKHR swapchain = *m_swapchain;
    vk::PresentInfoKHR info(wait, swapchain, index);
    try {
        return m_device.queue().presentKHR(info) == vk::Result::eSuccess;
    } catch (const vk::OutOfDateKHRError&) {
        return false;
    }
}

}  // namespace vkskel
