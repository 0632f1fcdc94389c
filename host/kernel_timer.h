#pragma once
// Device time per kernel, from timestamp queries written after every dispatch of a wave: the
// interval that ends at a kernel's timestamp (its work and the barrier before it) is that
// kernel's. Off where the queue has no timestamps; then seconds() stays empty.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "host/device.h"

namespace vkskel {

class KernelTimer {
public:
    // Room for `dispatches` kernels per wave.
    KernelTimer(const Device& device, uint32_t dispatches);

    // Starts a wave: resets the queries and writes the first timestamp.
    void begin(vk::CommandBuffer cmd);
    // Ends the interval of `kernel`, whose dispatch was just recorded.
    void end_of(vk::CommandBuffer cmd, const char* kernel);
    // Adds the wave's intervals to the totals (after its submission has completed).
    void collect();

    // Seconds per kernel, in the order the kernels first ran.
    const std::vector<std::pair<std::string, double>>& seconds() const { return m_seconds; }

private:
    void add(const std::string& kernel, double seconds);

    const Device& m_device;
    vk::raii::QueryPool m_pool{nullptr};
    uint32_t m_capacity = 0;
    double m_tick_seconds = 0;
    uint64_t m_valid_mask = 0;
    std::vector<const char*> m_wave;  // the kernel of each interval of the recorded wave
    std::vector<std::pair<std::string, double>> m_seconds;
};

}  // namespace vkskel
