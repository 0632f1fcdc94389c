#include "host/buffer.h"

#include <algorithm>
#include <string>

#include "host/error.h"

namespace vkskel {
namespace {

const vk::BufferUsageFlags STORAGE_USAGE =
    vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eTransferSrc |
    vk::BufferUsageFlagBits::eTransferDst | vk::BufferUsageFlagBits::eIndirectBuffer |
    vk::BufferUsageFlagBits::eUniformTexelBuffer | vk::BufferUsageFlagBits::eUniformBuffer;

// The first memory type allowed by `bits` that has all of `wanted`; UINT32_MAX if none.
uint32_t find_memory_type(const Device& device, uint32_t bits, vk::MemoryPropertyFlags wanted) {
    auto props = device.physical().getMemoryProperties();
    for (uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
    return UINT32_MAX;
}

// A plain host-visible buffer for staging copies.
struct Staging {
    vk::raii::Buffer buffer{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
    void* mapped = nullptr;
};

Staging make_staging(const Device& device, vk::DeviceSize size) {
    Staging staging;
    staging.buffer = vk::raii::Buffer(
        device.device(),
        {{}, size, vk::BufferUsageFlagBits::eTransferSrc | vk::BufferUsageFlagBits::eTransferDst});
    auto needs = staging.buffer.getMemoryRequirements();
    uint32_t type = find_memory_type(device, needs.memoryTypeBits,
                                     vk::MemoryPropertyFlagBits::eHostVisible |
                                         vk::MemoryPropertyFlagBits::eHostCoherent);
    if (type == UINT32_MAX) throw Error(device.info().name + ": no host-visible memory");
    staging.memory = vk::raii::DeviceMemory(device.device(), {needs.size, type});
    staging.buffer.bindMemory(*staging.memory, 0);
    staging.mapped = staging.memory.mapMemory(0, size);
    return staging;
}

// A view of `bytes` of `buffer` from `offset` on (the rest of it for VK_WHOLE_SIZE) as texels
// of `format`, `texel_bytes` each.
vk::raii::BufferView make_texel_view(const Device& device, const Buffer& buffer, vk::Format format,
                                     vk::DeviceSize texel_bytes, vk::DeviceSize offset,
                                     vk::DeviceSize bytes) {
    if (bytes == VK_WHOLE_SIZE) bytes = buffer.size() - offset;
    vk::DeviceSize texels = bytes / texel_bytes;
    if (texels > device.limits().maxTexelBufferElements)
        throw Error(device.info().name + ": " + std::to_string(texels) +
                    " texels exceed maxTexelBufferElements (" +
                    std::to_string(device.limits().maxTexelBufferElements) +
                    "); the scene is too large");
    return vk::raii::BufferView(device.device(),
                                {{}, buffer.handle(), format, offset, texels * texel_bytes});
}

// A size for messages: "N MiB", rounded up.
std::string mebibytes(vk::DeviceSize bytes) {
    return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB";
}

}  // namespace

Buffer::Buffer(const Device& device, vk::DeviceSize size, const std::string& what)
    : m_size(std::max<vk::DeviceSize>(size, 16)) {
    m_buffer = vk::raii::Buffer(device.device(), {{}, m_size, STORAGE_USAGE});
    auto needs = m_buffer.getMemoryRequirements();
    if (needs.size > device.max_allocation())
        throw Error(device.info().name + ": " + what + " of " + mebibytes(needs.size) +
                    " is more than it allocates at once (" + mebibytes(device.max_allocation()) +
                    ")");
    // Prefer device-local memory the host can map (lavapipe, resizable BAR), then device-local.
    auto local = vk::MemoryPropertyFlagBits::eDeviceLocal;
    auto mappable = vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;
    uint32_t type = find_memory_type(device, needs.memoryTypeBits, local | mappable);
    bool host_visible = type != UINT32_MAX;
    if (!host_visible) type = find_memory_type(device, needs.memoryTypeBits, local);
    if (type == UINT32_MAX) throw Error(device.info().name + ": no device-local memory for a buffer");
    m_memory = vk::raii::DeviceMemory(device.device(), {needs.size, type});
    m_buffer.bindMemory(*m_memory, 0);
    if (host_visible) m_mapped = m_memory.mapMemory(0, m_size);
}

void Buffer::upload(const Device& device, const void* data, vk::DeviceSize bytes) {
    if (bytes > m_size) throw Error("internal: upload larger than its buffer");
    if (m_mapped) {
        std::memcpy(m_mapped, data, bytes);
        return;
    }
    Staging staging = make_staging(device, bytes);
    std::memcpy(staging.mapped, data, bytes);
    device.submit_and_wait([&](vk::CommandBuffer cmd) {
        cmd.copyBuffer(*staging.buffer, *m_buffer, vk::BufferCopy(0, 0, bytes));
    });
}

void Buffer::download(const Device& device, void* data, vk::DeviceSize bytes) const {
    if (bytes > m_size) throw Error("internal: download larger than its buffer");
    if (m_mapped) {
        std::memcpy(data, m_mapped, bytes);
        return;
    }
    Staging staging = make_staging(device, bytes);
    device.submit_and_wait([&](vk::CommandBuffer cmd) {
        cmd.copyBuffer(*m_buffer, *staging.buffer, vk::BufferCopy(0, 0, bytes));
    });
    std::memcpy(data, staging.mapped, bytes);
}

vk::raii::BufferView make_uint4_view(const Device& device, const Buffer& buffer,
                                     vk::DeviceSize offset, vk::DeviceSize bytes) {
    return make_texel_view(device, buffer, vk::Format::eR32G32B32A32Uint, 16, offset, bytes);
}

vk::raii::BufferView make_uint_view(const Device& device, const Buffer& buffer) {
    return make_texel_view(device, buffer, vk::Format::eR32Uint, 4, 0, VK_WHOLE_SIZE);
}

}  // namespace vkskel
