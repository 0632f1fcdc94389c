#include "host/kernel_timer.h"

#include "host/error.h"

namespace vkskel {

KernelTimer::KernelTimer(const Device& device, uint32_t dispatches) : m_device(device) {
    const auto families = device.physical().getQueueFamilyProperties();
    const uint32_t bits = families[device.queue_family()].timestampValidBits;
    if (bits == 0 || !device.limits().timestampComputeAndGraphics) return;
    m_capacity = dispatches + 1;
    m_pool = vk::raii::QueryPool(device.device(), {{}, vk::QueryType::eTimestamp, m_capacity});
    m_tick_seconds = double(device.limits().timestampPeriod) * 1e-9;
    m_valid_mask = bits >= 64 ? ~uint64_t{0} : (uint64_t{1} << bits) - 1;
}

void KernelTimer::begin(vk::CommandBuffer cmd) {
    m_wave.clear();
    if (m_capacity == 0) return;
    cmd.resetQueryPool(*m_pool, 0, m_capacity);
    cmd.writeTimestamp(vk::PipelineStageFlagBits::eComputeShader, *m_pool, 0);
}

void KernelTimer::end_of(vk::CommandBuffer cmd, const char* kernel) {
    if (m_capacity == 0) return;
    if (m_wave.size() + 1 >= m_capacity) throw Error("kernel timer: more dispatches than planned");
    m_wave.push_back(kernel);
    cmd.writeTimestamp(vk::PipelineStageFlagBits::eComputeShader, *m_pool, uint32_t(m_wave.size()));
}

void KernelTimer::collect() {
    if (m_capacity == 0 || m_wave.empty()) return;
    const uint32_t count = uint32_t(m_wave.size()) + 1;
    auto [result, ticks] =
        m_pool.getResults<uint64_t>(0, count, count * sizeof(uint64_t), sizeof(uint64_t),
                                    vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    if (result != vk::Result::eSuccess)
        throw Error("vkGetQueryPoolResults: " + vk::to_string(result));
    // Each interval, with the counter's wrap-around masked off.
    for (uint32_t i = 0; i < m_wave.size(); ++i)
        add(m_wave[i], double((ticks[i + 1] - ticks[i]) & m_valid_mask) * m_tick_seconds);
    m_wave.clear();
}

void KernelTimer::add(const std::string& kernel, double seconds) {
    for (auto& [name, total] : m_seconds) {
        if (name == kernel) {
            total += seconds;
            return;
        }
    }
    m_seconds.emplace_back(kernel, seconds);
}

}  // namespace vkskel
