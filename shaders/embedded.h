#pragma once
// The SPIR-V of the kernels in shaders/*.comp, compiled at build time.
#include <cstdint>
#include <span>
#include <string>

namespace vkskel {

// The SPIR-V words of kernel `name` (the .comp file's stem); empty when unknown.
std::span<const uint32_t> embedded_spirv(const std::string& name);

}  // namespace vkskel
