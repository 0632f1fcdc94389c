#pragma once
// Batches of rays traced through the BVH on the device by the bvh_trace kernel: what the GPU
// hit test and the traversal benchmark use.
#include <vector>

#include "host/buffer.h"
#include "host/bvh.h"
#include "host/pipeline.h"

namespace vkskel {

// How the kernel reads the BVH and the rays: uniform texel buffers (as the wavefront reads the
// BVH and its paths) or storage buffers (for comparison).
enum class BvhBinding { texel, storage };

class BvhTracer {
public:
    BvhTracer(const Device& device, const Bvh& bvh, BvhBinding binding = BvhBinding::texel);

    // The closest hit of every ray, in order (triangle INVALID_INDEX for a miss).
    std::vector<shared::BvhHit> trace(const std::vector<shared::BvhRay>& rays);

    // Seconds the device spent on the last trace (submission to fence), for benchmarks.
    double last_seconds() const { return m_last_seconds; }

private:
    const Device& m_device;
    Kernels m_kernels;
    BvhBinding m_binding;
    Buffer m_nodes, m_triangles;
    vk::raii::BufferView m_node_texels{nullptr}, m_triangle_texels{nullptr};
    double m_last_seconds = 0;
};

}  // namespace vkskel
