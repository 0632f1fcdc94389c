#include "host/preview_frame.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "host/error.h"
#include "shared/preview.h"
#include "shared/wavefront.h"

namespace vkskel {
namespace {

const char* KERNEL = "preview_tonemap";

// The kernel's bindings: the film and the overlay through texel views (a film may be larger
// than one storage-buffer binding), its pixels and text band as storage buffers.
std::vector<vk::DescriptorType> binding_types() {
    std::vector<vk::DescriptorType> types(shared::PREVIEW_BINDING_COUNT,
                                          vk::DescriptorType::eStorageBuffer);
    types[shared::PREVIEW_BINDING_FILM] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::PREVIEW_BINDING_OVERLAY] = vk::DescriptorType::eUniformTexelBuffer;
    return types;
}

// Refuses a film larger than the kernel's bindings can hold: 4 film texels and one 32-bit
// word of pixels and of text per pixel (the text's first word is its row count).
void check_film_size(const Device& device, const Film& film) {
    const vk::PhysicalDeviceLimits& limits = device.limits();
    uint64_t most = std::min<uint64_t>(limits.maxTexelBufferElements / shared::FILM_PIXEL_TEXELS,
                                       limits.maxStorageBufferRange / sizeof(uint32_t) - 1);
    if (uint64_t(film.width()) * film.height() > most)
        throw Error("preview: a " + std::to_string(film.width()) + " x " +
                    std::to_string(film.height()) + " window has more pixels than " +
                    device.info().name + " can show at once (" + std::to_string(most) + ")");
}

// The layout change of a swapchain image around the copy.
void transition(vk::CommandBuffer cmd, vk::Image image, vk::ImageLayout from, vk::ImageLayout to,
                vk::AccessFlags src_access, vk::AccessFlags dst_access, vk::PipelineStageFlags src,
                vk::PipelineStageFlags dst) {
    vk::ImageMemoryBarrier barrier(src_access, dst_access, from, to, VK_QUEUE_FAMILY_IGNORED,
                                   VK_QUEUE_FAMILY_IGNORED, image,
                                   {vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1});
    cmd.pipelineBarrier(src, dst, {}, {}, {}, barrier);
}

}  // namespace

FramePresenter::FramePresenter(const Device& device)
    : m_device(device), m_kernels(device, {KERNEL}, binding_types(), sizeof(shared::PreviewPush)) {
    m_pool = vk::raii::CommandPool(
        device.device(),
        {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, device.queue_family()});
    m_commands =
        vk::raii::CommandBuffers(device.device(), {*m_pool, vk::CommandBufferLevel::ePrimary, 1});
    m_acquired = vk::raii::Semaphore(device.device(), vk::SemaphoreCreateInfo{});
    m_done = vk::raii::Fence(device.device(), {vk::FenceCreateFlagBits::eSignaled});
}

FramePresenter::~FramePresenter() {
    try {
        wait();
    } catch (...) {
        // Destruction goes on; the device waits for idle before it goes.
    }
}

void FramePresenter::wait() const {
    if (m_device.device().waitForFences(*m_done, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw Error("vkWaitForFences failed");
}

void FramePresenter::set_overlay(const std::vector<shared::OverlayPixel>* overlay) {
    wait();  // the frame in flight may read the old one
    m_overlay_pixels = overlay ? overlay->size() : 0;
    if (!overlay || overlay->empty()) return;
    vk::DeviceSize bytes = overlay->size() * sizeof(shared::OverlayPixel);
    if (m_overlay.size() < bytes) m_overlay = Buffer(m_device, bytes);
    m_overlay.upload(m_device, overlay->data(), bytes);
}

std::vector<uint8_t> FramePresenter::shown_rgb(uint32_t& width, uint32_t& height) const {
    wait();
    width = m_shown_width, height = m_shown_height;
    auto words = m_pixels.download<uint32_t>(m_device, size_t(width) * height);
    std::vector<uint8_t> rgb(3 * words.size());
    bool swap = (m_shown_flags & shared::PREVIEW_SWAP_RB) != 0u;
    for (size_t i = 0; i < words.size(); ++i) {
        uint8_t c[3] = {uint8_t(words[i]), uint8_t(words[i] >> 8), uint8_t(words[i] >> 16)};
        rgb[3 * i] = c[swap ? 2 : 0];
        rgb[3 * i + 1] = c[1];
        rgb[3 * i + 2] = c[swap ? 0 : 2];
    }
    return rgb;
}

bool FramePresenter::overlay_fits(const Film& film) const {
    return m_overlay_pixels != 0 && m_overlay_pixels == size_t(film.width()) * film.height();
}

// Points the kernel at the film and (re)sizes the pixel and text buffers for it; the overlay's
// binding gets a buffer of one pixel until there is an overlay. Views are made anew for every
// frame (a new film's buffer may have the handle of the one that went before).
void FramePresenter::bind(const Film& film, size_t text_uints) {
    check_film_size(m_device, film);
    vk::DeviceSize pixel_bytes = vk::DeviceSize(film.width()) * film.height() * sizeof(uint32_t);
    vk::DeviceSize text_bytes = text_uints * sizeof(uint32_t);
    if (m_overlay.size() == 0) m_overlay = Buffer(m_device, sizeof(shared::OverlayPixel));
    if (m_pixels.size() < pixel_bytes) m_pixels = Buffer(m_device, pixel_bytes);
    if (m_text.size() < text_bytes) m_text = Buffer(m_device, text_bytes);
    m_film_view = make_uint4_view(m_device, film.buffer());
    m_overlay_view = make_uint_view(m_device, m_overlay);
    m_kernels.bind_buffers({nullptr, m_pixels.handle(), m_text.handle(), nullptr});
    m_kernels.bind_texel_buffer(shared::PREVIEW_BINDING_FILM, *m_film_view);
    m_kernels.bind_texel_buffer(shared::PREVIEW_BINDING_OVERLAY, *m_overlay_view);
}

FramePresenter::Shown FramePresenter::show(Swapchain& swapchain, const Film& film,
                                           float exposure_ev, const std::vector<uint32_t>& text) {
    wait();
    std::optional<uint32_t> index = swapchain.acquire(*m_acquired);
    if (!index) return Shown::recreate;
    bind(film, text.size());
    m_shown_width = film.width(), m_shown_height = film.height();
    m_shown_flags = swapchain.tone_flags();
    m_text.upload(m_device, text.data(), text.size() * sizeof(uint32_t));

    vk::CommandBuffer cmd = *m_commands[0];
    cmd.reset();
    cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record(cmd, swapchain, *index, film, exposure_ev);
    cmd.end();
    // The copy waits for the image; the present waits for the copy.
    vk::PipelineStageFlags wait_stage = vk::PipelineStageFlagBits::eTransfer;
    vk::Semaphore acquired = *m_acquired, copied = swapchain.copied(*index);
    m_device.device().resetFences(*m_done);
    m_device.queue().submit(vk::SubmitInfo(acquired, wait_stage, cmd, copied), *m_done);
    return swapchain.present(*index) ? Shown::frame : Shown::frame_then_recreate;
}

void FramePresenter::record(vk::CommandBuffer cmd, const Swapchain& swapchain, uint32_t index,
                            const Film& film, float exposure_ev) const {
    // The wavefront's film writes (earlier submissions) before the kernel reads them.
    vk::MemoryBarrier film_ready(
        vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferWrite,
        vk::AccessFlagBits::eShaderRead);
    cmd.pipelineBarrier(
        vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer,
        vk::PipelineStageFlagBits::eComputeShader, {}, film_ready, {}, {});
    shared::PreviewPush push{};
    push.width = film.width();
    push.height = film.height();
    push.flags = swapchain.tone_flags() | (overlay_fits(film) ? shared::PREVIEW_OVERLAY : 0u);
    push.exposure = std::exp2(exposure_ev);
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, m_kernels.pipeline(KERNEL));
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, m_kernels.layout(), 0, m_kernels.set(),
                           {});
    cmd.pushConstants<shared::PreviewPush>(m_kernels.layout(), vk::ShaderStageFlagBits::eCompute, 0,
                                           push);
    uint32_t g = shared::PREVIEW_GROUP_SIZE;
    cmd.dispatch((push.width + g - 1) / g, (push.height + g - 1) / g, 1);

    // Kernel output -> copy source; the image from whatever it held to a copy destination.
    vk::MemoryBarrier pixels_ready(vk::AccessFlagBits::eShaderWrite,
                                   vk::AccessFlagBits::eTransferRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader,
                        vk::PipelineStageFlagBits::eTransfer, {}, pixels_ready, {}, {});
    vk::Image image = swapchain.image(index);
    transition(cmd, image, vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferDstOptimal, {},
               vk::AccessFlagBits::eTransferWrite, vk::PipelineStageFlagBits::eTransfer,
               vk::PipelineStageFlagBits::eTransfer);
    // The film's size follows the window's; where they differ for a frame, black around it.
    vk::Extent2D extent = swapchain.extent();
    vk::ImageSubresourceRange all{vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1};
    if (extent.width != film.width() || extent.height != film.height()) {
        cmd.clearColorImage(image, vk::ImageLayout::eTransferDstOptimal,
                            vk::ClearColorValue(std::array<float, 4>{0, 0, 0, 1}), all);
        transition(cmd, image, vk::ImageLayout::eTransferDstOptimal,
                   vk::ImageLayout::eTransferDstOptimal, vk::AccessFlagBits::eTransferWrite,
                   vk::AccessFlagBits::eTransferWrite, vk::PipelineStageFlagBits::eTransfer,
                   vk::PipelineStageFlagBits::eTransfer);
    }
    vk::BufferImageCopy copy(
        0, film.width(), film.height(), {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
        {std::min(extent.width, film.width()), std::min(extent.height, film.height()), 1});
    cmd.copyBufferToImage(m_pixels.handle(), image, vk::ImageLayout::eTransferDstOptimal, copy);
    transition(cmd, image, vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::ePresentSrcKHR,
               vk::AccessFlagBits::eTransferWrite, {}, vk::PipelineStageFlagBits::eTransfer,
               vk::PipelineStageFlagBits::eBottomOfPipe);
}

}  // namespace vkskel
