#pragma once
// The one include for Vulkan in host/: vulkan.hpp's RAII wrappers, with exceptions whose
// message names the failing call and the VkResult.
#include <vulkan/vulkan_raii.hpp>
