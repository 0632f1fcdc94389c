#pragma once
// The compute pipelines of the wavefront: one descriptor set layout and pipeline layout shared
// by every kernel, the pipelines built from the embedded SPIR-V, and a VkPipelineCache kept on
// disk between runs.
#include <map>
#include <string>
#include <vector>

#include "host/device.h"

namespace vkskel {

class Kernels {
public:
    // Builds a pipeline per name in `kernels`, `bindings` storage buffers in set 0 and
    // `push_bytes` of push constants.
    Kernels(const Device& device, const std::vector<std::string>& kernels, uint32_t bindings,
            uint32_t push_bytes);
    // The same with the descriptor type of each binding (storage or uniform texel buffers) and
    // the values of specialization constants 0, 1, ... (32-bit each; bools as 0 or 1).
    Kernels(const Device& device, const std::vector<std::string>& kernels,
            const std::vector<vk::DescriptorType>& bindings, uint32_t push_bytes,
            const std::vector<uint32_t>& constants = {});
    ~Kernels();
    Kernels(const Kernels&) = delete;
    Kernels& operator=(const Kernels&) = delete;

    // Points each storage- or uniform-buffer binding i of the set at buffers[i] (whole range);
    // null entries and texel-buffer bindings are skipped (the latter are set with
    // bind_texel_buffer).
    void bind_buffers(const std::vector<vk::Buffer>& buffers);
    // Points storage-buffer binding `binding` at bytes [offset, offset + range) of buffer.
    void bind_buffer_range(uint32_t binding, vk::Buffer buffer, vk::DeviceSize offset,
                           vk::DeviceSize range);
    void bind_texel_buffer(uint32_t binding, vk::BufferView view);

    vk::Pipeline pipeline(const std::string& name) const;
    vk::PipelineLayout layout() const { return *m_layout; }
    vk::DescriptorSet set() const { return *m_set; }

private:
    const Device& m_device;
    std::string m_cache_path;
    vk::raii::PipelineCache m_cache{nullptr};
    vk::raii::DescriptorSetLayout m_set_layout{nullptr};
    vk::raii::PipelineLayout m_layout{nullptr};
    vk::raii::DescriptorPool m_pool{nullptr};
    vk::raii::DescriptorSet m_set{nullptr};
    std::vector<vk::DescriptorType> m_types;
    std::map<std::string, vk::raii::Pipeline> m_pipelines;
};

}  // namespace vkskel
