#pragma once
// The Vulkan instance and logical device: device choice (discrete > integrated > virtual >
// CPU, or as --device says), validation layers and their messages, the compute queue.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "host/vulkan.h"

namespace vkskel {

struct DeviceInfo {
    uint32_t index = 0;
    std::string name;
    std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
    std::string driver;
    uint32_t api_version = 0;
};

struct DeviceOptions {
    std::string selector = "auto";  // auto | cpu | gpu | INDEX
    bool validate = false;
    std::vector<std::string> instance_extensions;  // e.g. what GLFW needs for a surface
    std::vector<std::string> device_extensions;    // e.g. VK_KHR_swapchain
};

class Device {
public:
    explicit Device(const DeviceOptions& options);

    const DeviceInfo& info() const { return m_info; }
    const vk::raii::Device& device() const { return m_device; }
    const vk::raii::PhysicalDevice& physical() const { return m_physical; }
    const vk::raii::Instance& instance() const { return m_instance; }
    const vk::raii::Queue& queue() const { return m_queue; }
    uint32_t queue_family() const { return m_queue_family; }
    const vk::PhysicalDeviceLimits& limits() const { return m_limits; }
    // The largest single allocation: maxMemoryAllocationSize, and no more than the largest
    // memory heap.
    vk::DeviceSize max_allocation() const { return m_max_allocation; }

    // Validation messages seen so far (each is also printed to stderr).
    uint32_t validation_messages() const { return m_messages->load(); }

    // Records commands into a one-time command buffer, submits it and waits.
    void submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const;

private:
    vk::raii::Context m_context;
    vk::raii::Instance m_instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT m_messenger{nullptr};
    vk::raii::PhysicalDevice m_physical{nullptr};
    vk::raii::Device m_device{nullptr};
    vk::raii::Queue m_queue{nullptr};
    vk::raii::CommandPool m_pool{nullptr};
    uint32_t m_queue_family = 0;
    vk::PhysicalDeviceLimits m_limits;
    vk::DeviceSize m_max_allocation = 0;
    DeviceInfo m_info;
    std::unique_ptr<std::atomic<uint32_t>> m_messages = std::make_unique<std::atomic<uint32_t>>(0);
};

// The devices Vulkan offers, in the driver's order.
std::vector<DeviceInfo> list_devices();

}  // namespace vkskel
