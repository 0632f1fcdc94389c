#include "host/wavefront.h"

#include <algorithm>

#include "host/error.h"
#include "shared/bvh.h"

namespace vkskel {
namespace {

using shared::WavefrontPush;

const std::vector<std::string> KERNELS = {"wf_camera", "wf_queue_args", "wf_intersect", "wf_hits",
                                          "wf_shade",  "wf_shadow",     "wf_film"};

// Storage buffers but for the BVH and the images, read through texel buffers (vector fetches
// on lavapipe).
std::vector<vk::DescriptorType> binding_types() {
    std::vector<vk::DescriptorType> types(shared::BINDING_COUNT,
                                          vk::DescriptorType::eStorageBuffer);
    types[shared::BINDING_BVH_NODES] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_BVH_TRIANGLES] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    return types;
}

uint32_t groups_for(uint32_t items) {
    return (items + shared::WORKGROUP_SIZE - 1) / shared::WORKGROUP_SIZE;
}

// The largest pool whose biggest per-path buffer fits the device's storage-buffer range,
// capped so that one dispatch stays short on any device.
uint32_t pool_size(const Device& device, const RenderSettings& settings) {
    uint64_t pixels = uint64_t(settings.width) * settings.height;
    uint64_t range = device.limits().maxStorageBufferRange;
    uint64_t fit = range / std::max(sizeof(shared::PathState), sizeof(shared::ShadowRay));
    uint64_t cap = settings.pool_paths ? settings.pool_paths : (1u << 18);
    return uint32_t(std::min({pixels, fit, cap}));
}

// Makes every earlier shader write (and the counter writes) visible to every later shader
// read and to indirect dispatch.
void barrier(vk::CommandBuffer cmd) {
    vk::MemoryBarrier memory(vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferWrite,
                             vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite |
                                 vk::AccessFlagBits::eIndirectCommandRead);
    cmd.pipelineBarrier(
        vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer,
        vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eDrawIndirect, {},
        memory, {}, {});
}

}  // namespace

shared::RenderParams make_render_params(const RenderSettings& s, uint32_t light_count) {
    const Camera& c = s.camera;
    glm::vec3 right = glm::normalize(glm::cross(c.forward, c.up));
    glm::vec3 up = glm::cross(right, c.forward);
    shared::RenderParams p;
    p.camera_position = glm::vec4(c.position, std::tan(0.5f * c.yfov));
    p.camera_forward = glm::vec4(glm::normalize(c.forward), float(s.width) / float(s.height));
    p.camera_right = glm::vec4(right, 0.0f);
    p.camera_up = glm::vec4(up, 0.0f);
    p.image = glm::uvec4(s.width, s.height, s.seed, s.nee ? shared::RENDER_NEE : 0u);
    p.limits = glm::uvec4(s.max_depth, light_count, 3u, 0u);
    p.background = glm::vec4(s.background, 0.0f);
    if (s.guide) set_guide_params(p, *s.guide, s.guide_options);
    return p;
}

Wavefront::Wavefront(const Device& device, const SceneBuffers& scene, uint32_t light_count,
                     const RenderSettings& settings)
    : m_device(device),
      m_settings(settings),
      m_light_count(light_count),
      m_pool(pool_size(device, settings)),
      m_kernels(device, KERNELS, binding_types(), sizeof(WavefrontPush),
                {scene.alpha_tested ? 1u : 0u, scene.textured ? 1u : 0u}),
      m_params(device, sizeof(shared::RenderParams)),
      m_paths(device, uint64_t(m_pool) * sizeof(shared::PathState)),
      m_queues(device, sizeof(shared::Queues)),
      m_ray_queue(device, uint64_t(m_pool) * sizeof(uint32_t)),
      m_material_queue(device, uint64_t(m_pool) * sizeof(uint32_t)),
      m_shadow_queue(device, uint64_t(m_pool) * sizeof(shared::ShadowRay)),
      m_film(device, settings.width, settings.height) {
    shared::RenderParams params = make_render_params(settings, light_count);
    m_params.upload(device, &params, sizeof params);
    static_assert(shared::BINDING_BVH_NODES == shared::BVH_BINDING_NODES &&
                  shared::BINDING_BVH_TRIANGLES == shared::BVH_BINDING_TRIANGLES);
    m_kernels.bind_buffers(
        {scene.bvh_nodes.handle(), scene.bvh_triangles.handle(), m_params.handle(),
         scene.shading.handle(), scene.materials.handle(), scene.lights.handle(), m_paths.handle(),
         m_queues.handle(), m_ray_queue.handle(), m_material_queue.handle(),
         m_shadow_queue.handle(), m_film.buffer().handle(), scene.node_grid.handle(),
         scene.importance.handle(), scene.texture_slots.handle(), scene.texels.handle(),
         scene.texturing.handle()});
    m_kernels.bind_texel_buffer(shared::BINDING_BVH_NODES, *scene.bvh_node_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_BVH_TRIANGLES, *scene.bvh_triangle_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_TEXELS, *scene.texel_view);
    m_command_pool = vk::raii::CommandPool(
        device.device(),
        {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, device.queue_family()});
    m_commands = vk::raii::CommandBuffers(device.device(),
                                          {*m_command_pool, vk::CommandBufferLevel::ePrimary, 1});
    m_fence = vk::raii::Fence(device.device(), vk::FenceCreateInfo{});
    // Per wave: the camera, at most 7 dispatches per bounce, the film.
    if (settings.time_kernels)
        m_timer = std::make_unique<KernelTimer>(device, 7 * (settings.max_depth + 1) + 2);
    // Clear the film and every counter once, before the first sample.
    device.submit_and_wait([&](vk::CommandBuffer cmd) {
        m_film.record_clear(cmd);
        cmd.fillBuffer(m_queues.handle(), 0, VK_WHOLE_SIZE, 0);
    });
}

void Wavefront::render_sample(uint32_t sample_index) {
    uint32_t pixels = m_settings.width * m_settings.height;
    for (uint32_t start = 0; start < pixels; start += m_pool)
        render_pixels(sample_index, start, std::min(m_pool, pixels - start));
}

void Wavefront::render_pixels(uint32_t sample_index, uint32_t first_pixel, uint32_t count) {
    uint32_t pixels = m_settings.width * m_settings.height;
    if (first_pixel >= pixels || count == 0) return;
    count = std::min({count, m_pool, pixels - first_pixel});
    vk::CommandBuffer cmd = *m_commands[0];
    cmd.reset();
    cmd.begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record_wave(cmd, first_pixel, count, sample_index);
    cmd.end();
    m_device.device().resetFences(*m_fence);
    m_device.queue().submit(vk::SubmitInfo({}, {}, cmd), *m_fence);
    if (m_device.device().waitForFences(*m_fence, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw Error("vkWaitForFences failed");
    if (m_timer) m_timer->collect();
}

void Wavefront::set_view(const Camera& camera, bool nee) {
    m_settings.camera = camera;
    m_settings.nee = nee;
    shared::RenderParams params = make_render_params(m_settings, m_light_count);
    m_params.upload(m_device, &params, sizeof params);
    clear_film();
}

void Wavefront::clear_film() {
    m_device.submit_and_wait([&](vk::CommandBuffer cmd) { m_film.record_clear(cmd); });
}

void Wavefront::record_wave(vk::CommandBuffer cmd, uint32_t wave_start, uint32_t wave_size,
                            uint32_t sample_index) {
    WavefrontPush push{};
    push.wave_start = wave_start;
    push.wave_size = wave_size;
    push.sample_index = sample_index;
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, m_kernels.layout(), 0, m_kernels.set(),
                           {});
    barrier(cmd);
    cmd.fillBuffer(m_queues.handle(), 0, offsetof(shared::Queues, dispatch), 0);
    barrier(cmd);
    if (m_timer) m_timer->begin(cmd);
    // Camera rays fill the ray queue; then one pass of the kernel sequence per bounce; the
    // last vertex only collects emission.
    dispatch(cmd, "wf_camera", push, groups_for(wave_size));
    for (uint32_t bounce = 0; bounce <= m_settings.max_depth; ++bounce) {
        push.bounce = bounce;
        record_bounce(cmd, push, bounce < m_settings.max_depth);
    }
    barrier(cmd);
    dispatch(cmd, "wf_film", push, groups_for(wave_size));
    vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost,
                        {}, to_host, {}, {});
}

void Wavefront::record_bounce(vk::CommandBuffer cmd, WavefrontPush push, bool shade) {
    queue_args(cmd, push, 1u << shared::QUEUE_RAY);
    dispatch_queue(cmd, "wf_intersect", push, shared::QUEUE_RAY);
    barrier(cmd);
    dispatch_queue(cmd, "wf_hits", push, shared::QUEUE_RAY);
    if (!shade) return;
    queue_args(cmd, push, 1u << shared::QUEUE_MATERIAL);
    dispatch_queue(cmd, "wf_shade", push, shared::QUEUE_MATERIAL);
    queue_args(cmd, push, 1u << shared::QUEUE_SHADOW);
    dispatch_queue(cmd, "wf_shadow", push, shared::QUEUE_SHADOW);
}

// Snapshots the counts of the queues in `mask`, resets them and writes their dispatch sizes.
void Wavefront::queue_args(vk::CommandBuffer cmd, WavefrontPush push, uint32_t mask) {
    push.queue_mask = mask;
    barrier(cmd);
    dispatch(cmd, "wf_queue_args", push, 1);
    barrier(cmd);
}

void Wavefront::dispatch(vk::CommandBuffer cmd, const char* kernel, const WavefrontPush& push,
                         uint32_t groups) {
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, m_kernels.pipeline(kernel));
    cmd.pushConstants<WavefrontPush>(m_kernels.layout(), vk::ShaderStageFlagBits::eCompute, 0,
                                     push);
    cmd.dispatch(groups, 1, 1);
    if (m_timer) m_timer->end_of(cmd, kernel);
}

void Wavefront::dispatch_queue(vk::CommandBuffer cmd, const char* kernel, const WavefrontPush& push,
                               uint32_t queue) {
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, m_kernels.pipeline(kernel));
    cmd.pushConstants<WavefrontPush>(m_kernels.layout(), vk::ShaderStageFlagBits::eCompute, 0,
                                     push);
    vk::DeviceSize offset = offsetof(shared::Queues, dispatch) + queue * sizeof(glm::uvec4);
    cmd.dispatchIndirect(m_queues.handle(), offset);
    if (m_timer) m_timer->end_of(cmd, kernel);
}

std::vector<std::pair<std::string, double>> Wavefront::kernel_seconds() const {
    return m_timer ? m_timer->seconds() : std::vector<std::pair<std::string, double>>{};
}

RayCounts Wavefront::ray_counts() const {
    auto queues = m_queues.download<shared::Queues>(m_device, 1)[0];
    RayCounts counts;
    counts.extension = uint64_t(queues.totals.x) | (uint64_t(queues.totals.y) << 32);
    counts.shadow = uint64_t(queues.totals.z) | (uint64_t(queues.totals.w) << 32);
    return counts;
}

}  // namespace vkskel
