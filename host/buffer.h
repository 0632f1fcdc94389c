#pragma once
// Storage buffers in device memory, and the copies in and out of them (direct when the
// memory is host-visible, as on lavapipe; through a staging buffer otherwise).
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "host/device.h"

namespace vkskel {

class Buffer {
public:
    Buffer() = default;
    // A device-local storage buffer of `size` bytes (at least 16), usable for transfers,
    // indirect dispatch, texel buffer views and as a uniform buffer. Throws Error past the
    // device's max_allocation(), naming the buffer by `what` (e.g. "a 640x480 film").
    Buffer(const Device& device, vk::DeviceSize size, const std::string& what = "a buffer");

    vk::Buffer handle() const { return *m_buffer; }
    vk::DeviceSize size() const { return m_size; }

    void upload(const Device& device, const void* data, vk::DeviceSize bytes);
    void download(const Device& device, void* data, vk::DeviceSize bytes) const;

    template <typename T>
    void upload(const Device& device, std::span<const T> items) {
        upload(device, items.data(), items.size_bytes());
    }
    template <typename T>
    std::vector<T> download(const Device& device, size_t count) const {
        std::vector<T> items(count);
        download(device, items.data(), count * sizeof(T));
        return items;
    }

private:
    vk::raii::Buffer m_buffer{nullptr};
    vk::raii::DeviceMemory m_memory{nullptr};
    vk::DeviceSize m_size = 0;
    void* m_mapped = nullptr;  // non-null when the memory is host-visible
};

// A uniform texel buffer view of `buffer` (or of `bytes` of it from `offset` on) as
// R32G32B32A32_UINT texels (what the BVH is read through); throws Error past the device's
// maxTexelBufferElements.
vk::raii::BufferView make_uint4_view(const Device& device, const Buffer& buffer,
                                     vk::DeviceSize offset = 0,
                                     vk::DeviceSize bytes = VK_WHOLE_SIZE);
// The same as R32_UINT texels (what the path queues are read through).
vk::raii::BufferView make_uint_view(const Device& device, const Buffer& buffer);

// A buffer holding `items` (or 16 zero bytes when empty: Vulkan has no empty buffers).
template <typename T>
Buffer make_buffer(const Device& device, const std::vector<T>& items) {
    Buffer buffer(device, items.size() * sizeof(T));
    if (!items.empty()) buffer.upload(device, std::span<const T>(items));
    return buffer;
}

}  // namespace vkskel
