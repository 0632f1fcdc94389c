#include "host/bvh_trace.h"

#include <chrono>

namespace vkskel {

namespace {

const char* kernel_name(BvhBinding binding) {
    return binding == BvhBinding::texel ? "bvh_trace_texel" : "bvh_trace";
}

std::vector<vk::DescriptorType> binding_types(BvhBinding binding) {
    auto bvh = binding == BvhBinding::texel ? vk::DescriptorType::eUniformTexelBuffer
                                            : vk::DescriptorType::eStorageBuffer;
    return {bvh, bvh, bvh, vk::DescriptorType::eStorageBuffer};
}

}  // namespace

BvhTracer::BvhTracer(const Device& device, const Bvh& bvh, BvhBinding binding)
    : m_device(device),
      m_kernels(device, {kernel_name(binding)}, binding_types(binding), sizeof(shared::BvhTracePush)),
      m_binding(binding),
      m_nodes(make_buffer(device, bvh.nodes)),
      m_triangles(make_buffer(device, bvh.triangles)) {
    if (binding != BvhBinding::texel) return;
    m_node_texels = make_uint4_view(device, m_nodes);
    m_triangle_texels = make_uint4_view(device, m_triangles);
    m_kernels.bind_texel_buffer(0, *m_node_texels);
    m_kernels.bind_texel_buffer(1, *m_triangle_texels);
}

std::vector<shared::BvhHit> BvhTracer::trace(const std::vector<shared::BvhRay>& rays) {
    Buffer ray_buffer = make_buffer(m_device, rays);
    Buffer hit_buffer(m_device, rays.size() * sizeof(shared::BvhHit));
    m_kernels.bind_buffers({m_nodes.handle(), m_triangles.handle(), ray_buffer.handle(), hit_buffer.handle()});
    vk::raii::BufferView ray_texels{nullptr};
    if (m_binding == BvhBinding::texel) {
        ray_texels = make_uint4_view(m_device, ray_buffer);
        m_kernels.bind_texel_buffer(shared::BVH_TRACE_BINDING_RAYS, *ray_texels);
    }
    shared::BvhTracePush push{uint32_t(rays.size())};
    auto start = std::chrono::steady_clock::now();
    m_device.submit_and_wait([&](vk::CommandBuffer cmd) {
        cmd.bindPipeline(vk::PipelineBindPoint::eCompute, m_kernels.pipeline(kernel_name(m_binding)));
        cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, m_kernels.layout(), 0, m_kernels.set(), {});
        cmd.pushConstants<shared::BvhTracePush>(m_kernels.layout(), vk::ShaderStageFlagBits::eCompute, 0, push);
        cmd.dispatch((push.ray_count + shared::BVH_TRACE_WORKGROUP_SIZE - 1) / shared::BVH_TRACE_WORKGROUP_SIZE, 1, 1);
        vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {},
                            to_host, {}, {});
    });
    m_last_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return hit_buffer.download<shared::BvhHit>(m_device, rays.size());
}

}  // namespace vkskel
