#include "host/device.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "host/error.h"

namespace vkskel {
namespace {

const char* VALIDATION_LAYER = "VK_LAYER_KHRONOS_validation";

std::string type_name(vk::PhysicalDeviceType type) {
    switch (type) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete";
        case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated";
        case vk::PhysicalDeviceType::eVirtualGpu: return "virtual";
        case vk::PhysicalDeviceType::eCpu: return "cpu";
        default: return "other";
    }
}

// Higher is preferred by --device auto.
int type_rank(vk::PhysicalDeviceType type) {
    switch (type) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return 4;
        case vk::PhysicalDeviceType::eIntegratedGpu: return 3;
        case vk::PhysicalDeviceType::eVirtualGpu: return 2;
        case vk::PhysicalDeviceType::eCpu: return 1;
        default: return 0;
    }
}

DeviceInfo describe(const vk::raii::PhysicalDevice& physical, uint32_t index) {
    auto props = physical.getProperties2<vk::PhysicalDeviceProperties2,
                                         vk::PhysicalDeviceDriverProperties>();
    const auto& base = props.get<vk::PhysicalDeviceProperties2>().properties;
    const auto& driver = props.get<vk::PhysicalDeviceDriverProperties>();
    DeviceInfo info;
    info.index = index;
    info.name = base.deviceName.data();
    info.type = type_name(base.deviceType);
    info.driver = driver.driverName.data();
    info.api_version = base.apiVersion;
    return info;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    static_cast<std::atomic<uint32_t>*>(user)->fetch_add(1);
    std::fprintf(stderr, "vulkan validation: %s\n", data->pMessage);
    return VK_FALSE;
}

bool has_layer(const vk::raii::Context& context, const char* name) {
    for (const auto& layer : context.enumerateInstanceLayerProperties())
        if (std::strcmp(layer.layerName, name) == 0) return true;
    return false;
}

vk::DebugUtilsMessengerCreateInfoEXT messenger_info(std::atomic<uint32_t>* counter) {
    vk::DebugUtilsMessengerCreateInfoEXT info;
    info.messageSeverity = vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning |
                           vk::DebugUtilsMessageSeverityFlagBitsEXT::eError;
    info.messageType = vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral |
                       vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation |
                       vk::DebugUtilsMessageTypeFlagBitsEXT::ePerformance;
    info.pfnUserCallback = &on_validation_message;
    info.pUserData = counter;
    return info;
}

std::vector<const char*> c_strings(const std::vector<std::string>& strings) {
    std::vector<const char*> out;
    for (const auto& s : strings) out.push_back(s.c_str());
    return out;
}

vk::raii::Instance make_instance(const vk::raii::Context& context, bool validate,
                                 const std::vector<std::string>& wanted = {}) {
    vk::ApplicationInfo app("vkskel", 1, "vkskel", 1, VK_API_VERSION_1_2);
    std::vector<const char*> layers, extensions = c_strings(wanted);
    if (validate) {
        if (!has_layer(context, VALIDATION_LAYER))
            throw Error("--validate: the Vulkan validation layer " + std::string(VALIDATION_LAYER) +
                        " is not installed (Debian: vulkan-validationlayers)");
        layers.push_back(VALIDATION_LAYER);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    vk::InstanceCreateInfo info({}, &app, layers, extensions);
    return vk::raii::Instance(context, info);
}

// Picks the device --device names: auto ranks by type; cpu/gpu filter; a number indexes.
uint32_t choose_device(const std::vector<vk::raii::PhysicalDevice>& devices,
                       const std::string& selector) {
    if (devices.empty()) throw Error("no Vulkan device found (install mesa-vulkan-drivers for lavapipe)");
    if (!selector.empty() && std::all_of(selector.begin(), selector.end(), ::isdigit)) {
        uint32_t index = std::stoul(selector);
        if (index >= devices.size())
            throw Error("--device " + selector + ": only " + std::to_string(devices.size()) +
                        " Vulkan devices (see --list-devices)");
        return index;
    }
    if (selector != "auto" && selector != "cpu" && selector != "gpu")
        throw Error("--device " + selector + ": expected auto, cpu, gpu or a device index");
    int best = -1;
    uint32_t best_index = 0;
    for (uint32_t i = 0; i < devices.size(); ++i) {
        auto type = devices[i].getProperties().deviceType;
        bool is_cpu = type == vk::PhysicalDeviceType::eCpu;
        if ((selector == "cpu" && !is_cpu) || (selector == "gpu" && is_cpu)) continue;
        if (type_rank(type) > best) best = type_rank(type), best_index = i;
    }
    if (best < 0) throw Error("--device " + selector + ": no such Vulkan device (see --list-devices)");
    return best_index;
}

uint32_t find_compute_queue(const vk::raii::PhysicalDevice& physical, const std::string& name) {
    auto families = physical.getQueueFamilyProperties();
    for (uint32_t i = 0; i < families.size(); ++i)
        if (families[i].queueFlags & vk::QueueFlagBits::eCompute) return i;
    throw Error(name + ": no compute queue");
}

// The largest single allocation (see Device::max_allocation).
vk::DeviceSize largest_allocation(const vk::raii::PhysicalDevice& physical) {
    vk::DeviceSize most = physical
                              .getProperties2<vk::PhysicalDeviceProperties2,
                                              vk::PhysicalDeviceMaintenance3Properties>()
                              .get<vk::PhysicalDeviceMaintenance3Properties>()
                              .maxMemoryAllocationSize;
    vk::PhysicalDeviceMemoryProperties memory = physical.getMemoryProperties();
    vk::DeviceSize largest_heap = 0;
    for (uint32_t i = 0; i < memory.memoryHeapCount; ++i)
        largest_heap = std::max(largest_heap, memory.memoryHeaps[i].size);
    return std::min(most, largest_heap);
}

// Checks what the kernels need and says which one is missing.
void check_features(const vk::raii::PhysicalDevice& physical, const std::string& name) {
    if (physical.getProperties().apiVersion < VK_API_VERSION_1_2)
        throw Error(name + ": Vulkan 1.2 is required");
    auto limits = physical.getProperties().limits;
    if (limits.maxStorageBufferRange < (64u << 20))
        throw Error(name + ": maxStorageBufferRange below 64 MiB");
}

}  // namespace

Device::Device(const DeviceOptions& options) {
    m_instance = make_instance(m_context, options.validate, options.instance_extensions);
    if (options.validate)
        m_messenger = vk::raii::DebugUtilsMessengerEXT(m_instance, messenger_info(m_messages.get()));
    vk::raii::PhysicalDevices devices(m_instance);
    uint32_t index = choose_device(devices, options.selector);
    m_physical = std::move(devices[index]);
    m_info = describe(m_physical, index);
    check_features(m_physical, m_info.name);
    m_limits = m_physical.getProperties().limits;
    m_max_allocation = largest_allocation(m_physical);
    m_queue_family = find_compute_queue(m_physical, m_info.name);

    float priority = 1.0f;
    vk::DeviceQueueCreateInfo queue_info({}, m_queue_family, 1, &priority);
    std::vector<const char*> extensions = c_strings(options.device_extensions);
    vk::DeviceCreateInfo device_info({}, queue_info, {}, extensions);
    m_device = vk::raii::Device(m_physical, device_info);
    m_queue = m_device.getQueue(m_queue_family, 0);
    m_pool = vk::raii::CommandPool(
        m_device, {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, m_queue_family});
}

void Device::submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const {
    vk::raii::CommandBuffers buffers(m_device, {*m_pool, vk::CommandBufferLevel::ePrimary, 1});
    vk::CommandBuffer cmd = *buffers[0];
    cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record(cmd);
    cmd.end();
    vk::raii::Fence fence(m_device, vk::FenceCreateInfo{});
    vk::SubmitInfo submit({}, {}, cmd);
    m_queue.submit(submit, *fence);
    if (m_device.waitForFences(*fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw Error("vkWaitForFences failed");
}

std::vector<DeviceInfo> list_devices() {
    vk::raii::Context context;
    vk::raii::Instance instance = make_instance(context, false);
    vk::raii::PhysicalDevices devices(instance);
    std::vector<DeviceInfo> infos;
    for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
    return infos;
}

}  // namespace vkskel
