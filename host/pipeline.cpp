#include "host/pipeline.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <unistd.h>

#include "host/error.h"
#include "shaders/embedded.h"

namespace vkskel {
namespace {

// $XDG_CACHE_HOME/vkskel (or ~/.cache/vkskel), one file per device and driver version;
// empty when there is no home to cache in.
std::string cache_path(const Device& device) {
    std::filesystem::path base;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) base = xdg;
    else if (const char* home = std::getenv("HOME"); home && *home) base = std::filesystem::path(home) / ".cache";
    else return {};
    auto props = device.physical().getProperties();
    char name[64];
    std::snprintf(name, sizeof name, "pipelines-%04x-%04x-%08x.bin", props.vendorID,
                  props.deviceID, props.driverVersion);
    return (base / "vkskel" / name).string();
}

std::vector<char> read_cache(const std::string& path) {
    if (path.empty()) return {};
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// Writes the cache through a temporary file and a rename; a failure only costs speed.
void write_cache(const std::string& path, const std::vector<uint8_t>& data) {
    if (path.empty()) return;
    std::error_code error;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), error);
    std::string temp = path + ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(temp, std::ios::binary);
        out.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
        if (!out) return (void)std::filesystem::remove(temp, error);
    }
    std::filesystem::rename(temp, path, error);
}

}  // namespace

Kernels::Kernels(const Device& device, const std::vector<std::string>& kernels, uint32_t bindings,
                 uint32_t push_bytes)
    : Kernels(device, kernels, std::vector<vk::DescriptorType>(bindings, vk::DescriptorType::eStorageBuffer),
              push_bytes) {}

Kernels::Kernels(const Device& device, const std::vector<std::string>& kernels,
                 const std::vector<vk::DescriptorType>& bindings, uint32_t push_bytes,
                 const std::vector<uint32_t>& constants)
    : m_device(device), m_cache_path(cache_path(device)), m_types(bindings) {
    const auto& dev = device.device();
    // A corrupt or foreign cache is ignored by the driver (its header is checked).
    std::vector<char> cached = read_cache(m_cache_path);
    m_cache = vk::raii::PipelineCache(dev, {{}, cached.size(), cached.data()});

    std::vector<vk::DescriptorSetLayoutBinding> slots;
    for (uint32_t i = 0; i < bindings.size(); ++i)
        slots.emplace_back(i, bindings[i], 1, vk::ShaderStageFlagBits::eCompute);
    m_set_layout = vk::raii::DescriptorSetLayout(dev, {{}, slots});
    vk::PushConstantRange push(vk::ShaderStageFlagBits::eCompute, 0, push_bytes);
    vk::DescriptorSetLayout set_layout = *m_set_layout;
    m_layout = vk::raii::PipelineLayout(dev, {{}, set_layout, push});

    std::vector<vk::DescriptorPoolSize> pool_sizes;
    for (auto type : {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eUniformBuffer,
                      vk::DescriptorType::eUniformTexelBuffer}) {
        uint32_t n = uint32_t(std::count(bindings.begin(), bindings.end(), type));
        if (n) pool_sizes.emplace_back(type, n);
    }
    m_pool = vk::raii::DescriptorPool(
        dev, {vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, pool_sizes});
    m_set = std::move(vk::raii::DescriptorSets(dev, {*m_pool, set_layout})[0]);

    std::vector<vk::SpecializationMapEntry> entries;
    for (uint32_t i = 0; i < constants.size(); ++i)
        entries.emplace_back(i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t));
    vk::SpecializationInfo specialization(entries, vk::ArrayProxyNoTemporaries<const uint32_t>(constants));
    for (const auto& name : kernels) {
        auto spirv = embedded_spirv(name);
        if (spirv.empty()) throw Error("internal: no embedded kernel named " + name);
        vk::raii::ShaderModule module(dev, {{}, spirv.size_bytes(), spirv.data()});
        vk::PipelineShaderStageCreateInfo stage({}, vk::ShaderStageFlagBits::eCompute, *module, "main",
                                                constants.empty() ? nullptr : &specialization);
        vk::ComputePipelineCreateInfo info({}, stage, *m_layout);
        m_pipelines.emplace(name, vk::raii::Pipeline(dev, m_cache, info));
    }
}

Kernels::~Kernels() {
    try {
        write_cache(m_cache_path, m_cache.getData());
    } catch (...) {
        // The cache is an optimisation: losing it is not an error.
    }
}

void Kernels::bind_buffers(const std::vector<vk::Buffer>& buffers) {
    std::vector<vk::DescriptorBufferInfo> infos;
    for (auto buffer : buffers) infos.emplace_back(buffer, 0, VK_WHOLE_SIZE);
    std::vector<vk::WriteDescriptorSet> writes;
    for (uint32_t i = 0; i < infos.size(); ++i)
        if (infos[i].buffer && (m_types.at(i) == vk::DescriptorType::eStorageBuffer ||
                                m_types.at(i) == vk::DescriptorType::eUniformBuffer))
            writes.emplace_back(*m_set, i, 0, 1, m_types.at(i), nullptr, &infos[i]);
    m_device.device().updateDescriptorSets(writes, {});
}

void Kernels::bind_buffer_range(uint32_t binding, vk::Buffer buffer, vk::DeviceSize offset,
                                vk::DeviceSize range) {
    vk::DescriptorBufferInfo info(buffer, offset, range);
    vk::WriteDescriptorSet write(*m_set, binding, 0, 1, vk::DescriptorType::eStorageBuffer, nullptr,
                                 &info);
    m_device.device().updateDescriptorSets(write, {});
}

void Kernels::bind_texel_buffer(uint32_t binding, vk::BufferView view) {
    vk::WriteDescriptorSet write(*m_set, binding, 0, 1, vk::DescriptorType::eUniformTexelBuffer,
                                 nullptr, nullptr, &view);
    m_device.device().updateDescriptorSets(write, {});
}

vk::Pipeline Kernels::pipeline(const std::string& name) const {
    auto it = m_pipelines.find(name);
    if (it == m_pipelines.end()) throw Error("internal: no pipeline named " + name);
    return *it->second;
}

}  // namespace vkskel
