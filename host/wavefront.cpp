#include "host/wavefront.h"

#include <algorithm>
#include <functional>

#include "shared/bvh.h"

namespace vkskel {
namespace {

using shared::WavefrontPush;

const std::vector<std::string> KERNELS = {"wf_camera",     "wf_queue_args", "wf_intersect",
                                          "wf_first_hits", "wf_hits",       "wf_emitters",
                                          "wf_shade",      "wf_shadow",     "wf_film"};

// Storage buffers but for the scene's read-only arrays (the BVH, shading, materials, lights,
// the skeleton's node grid and importance points, the images and their slots, the texturing)
// and second views of the path state, the queues and the film, read through texel buffers,
// and the parameters, a uniform buffer: lavapipe reads a storage buffer lane by lane, a texel
// buffer with vector fetches, a uniform buffer once for all lanes. The kernels write through
// the storage buffers.
std::vector<vk::DescriptorType> binding_types() {
    std::vector<vk::DescriptorType> types(shared::BINDING_COUNT,
                                          vk::DescriptorType::eStorageBuffer);
    types[shared::BINDING_BVH_NODES] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_BVH_TRIANGLES] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_SHADING] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_MATERIALS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_LIGHTS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_NODE_GRID] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_IMPORTANCE] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_TEXTURE_SLOTS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_TEXTURING] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_PARAMS] = vk::DescriptorType::eUniformBuffer;
    types[shared::BINDING_PATH_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_SHADOW_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_RAY_QUEUE_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_MATERIAL_QUEUE_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_EMITTER_QUEUE_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    types[shared::BINDING_FILM_TEXELS] = vk::DescriptorType::eUniformTexelBuffer;
    return types;
}

// The settings with at least one bounce per submission (a wave must advance).
RenderSettings with_valid_schedule(RenderSettings settings) {
    settings.bounces_per_submit = std::max(settings.bounces_per_submit, 1u);
    return settings;
}

// The most dispatches record_bounces records per bounce: two queue_args, the shadow rays,
// intersect, the first hits, hits, emitters and shade.
constexpr uint32_t kDispatchesPerBounce = 8;

uint32_t groups_for(uint32_t items) {
    return (items + shared::WORKGROUP_SIZE - 1) / shared::WORKGROUP_SIZE;
}

// The largest pool whose biggest per-path buffer fits the device's storage-buffer range,
// capped so that one dispatch stays short on any device.
uint32_t pool_size(const Device& device, const RenderSettings& settings) {
    uint64_t pixels = uint64_t(settings.width) * settings.height;
    uint64_t range = device.limits().maxStorageBufferRange;
    uint64_t fit = range / std::max(sizeof(shared::PathState), sizeof(shared::ShadowRay));
    // The path state is also read through a texel buffer, a texel per vec4 (the shadow rays,
    // with fewer, fit then too).
    fit = std::min<uint64_t>(fit,
                             device.limits().maxTexelBufferElements / shared::PATH_STATE_TEXELS);
    uint64_t cap = settings.pool_paths ? settings.pool_paths : (1u << 18);
    return uint32_t(std::min({pixels, fit, cap}));
}

// The film's pixels in one binding start at a multiple of this, as the storage- and
// texel-buffer offset alignments require (powers of two, at most 256 bytes).
uint32_t film_window_alignment(const Device& device) {
    vk::DeviceSize bytes = std::max(device.limits().minStorageBufferOffsetAlignment,
                                    device.limits().minTexelBufferOffsetAlignment);
    return uint32_t((bytes + sizeof(shared::FilmPixel) - 1) / sizeof(shared::FilmPixel));
}

// The pixels that the kernels see of the film at a time: all of them where the storage-buffer
// range and the texel-buffer size allow, else a window around each wave (a 2048^2 film is
// 256 MiB, lavapipe's range 128 MiB), moved as the waves go. A wave's pixels fit in a window
// of pool + align - 1 from any aligned start, and that fits the limits as the pool does.
uint32_t film_window(const Device& device, const RenderSettings& settings, uint32_t pool,
                     uint32_t align) {
    uint64_t pixels = uint64_t(settings.width) * settings.height;
    uint64_t fit =
        std::min<uint64_t>(device.limits().maxStorageBufferRange / sizeof(shared::FilmPixel),
                           device.limits().maxTexelBufferElements / shared::FILM_PIXEL_TEXELS);
    bool fits = pixels <= fit && !settings.film_in_windows;
    return fits ? uint32_t(pixels) : pool + align - 1;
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

// The kernels' specialization constants (wf_common.glsl), in constant_id order: what the scene
// and the render do not use folds away at pipeline creation.
std::vector<uint32_t> kernel_constants(const SceneBuffers& scene,
                                       const shared::RenderParams& params) {
    const bool guided = (params.image.w & shared::RENDER_GUIDE) != 0u;
    return {scene.alpha_tested,    scene.textured,        guided,
            scene.triangle_lights, scene.punctual_lights, scene.transmissive};
}

}  // namespace

shared::RenderParams make_render_params(const RenderSettings& s, uint32_t light_count) {
    const Camera& c = s.camera;
    glm::vec3 right = glm::normalize(glm::cross(c.forward, c.up));
    glm::vec3 up = glm::cross(right, c.forward);
    shared::RenderParams p{};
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
      m_settings(with_valid_schedule(settings)),
      m_light_count(light_count),
      m_pool(pool_size(device, settings)),
      m_kernels(device, KERNELS, binding_types(), sizeof(WavefrontPush),
                kernel_constants(scene, make_render_params(settings, light_count))),
      m_params(device, sizeof(shared::RenderParams)),
      m_paths(device, uint64_t(m_pool) * sizeof(shared::PathState)),
      m_queues(device, sizeof(shared::Queues)),
      m_ray_queue(device, uint64_t(m_pool) * sizeof(uint32_t)),
      m_material_queue(device, uint64_t(m_pool) * sizeof(uint32_t)),
      m_emitter_queue(device, uint64_t(m_pool) * sizeof(uint32_t)),
      m_shadow_queue(device, uint64_t(m_pool) * sizeof(shared::ShadowRay)),
      m_film(device, settings.width, settings.height),
      m_film_align(film_window_alignment(device)),
      m_film_window(film_window(device, settings, m_pool, m_film_align)) {
    shared::RenderParams params = make_render_params(settings, light_count);
    m_params.upload(device, &params, sizeof params);
    static_assert(shared::BINDING_BVH_NODES == shared::BVH_BINDING_NODES &&
                  shared::BINDING_BVH_TRIANGLES == shared::BVH_BINDING_TRIANGLES);
    m_kernels.bind_buffers({scene.bvh_nodes.handle(),
                            scene.bvh_triangles.handle(),
                            m_params.handle(),
                            scene.shading.handle(),
                            scene.materials.handle(),
                            scene.lights.handle(),
                            m_paths.handle(),
                            m_queues.handle(),
                            m_ray_queue.handle(),
                            m_material_queue.handle(),
                            m_shadow_queue.handle(),
                            {},
                            scene.node_grid.handle(),
                            scene.importance.handle(),
                            scene.texture_slots.handle(),
                            scene.texels.handle(),
                            scene.texturing.handle(),
                            {},
                            m_emitter_queue.handle()});
    m_kernels.bind_texel_buffer(shared::BINDING_BVH_NODES, *scene.bvh_node_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_BVH_TRIANGLES, *scene.bvh_triangle_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_TEXELS, *scene.texel_view);
    m_kernels.bind_texel_buffer(shared::BINDING_SHADING, *scene.shading_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_MATERIALS, *scene.material_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_LIGHTS, *scene.light_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_NODE_GRID, *scene.node_grid_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_IMPORTANCE, *scene.importance_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_TEXTURE_SLOTS, *scene.texture_slot_texels);
    m_kernels.bind_texel_buffer(shared::BINDING_TEXTURING, *scene.texturing_texels);
    bind_read_view(shared::BINDING_PATH_TEXELS, make_uint4_view(device, m_paths));
    bind_read_view(shared::BINDING_SHADOW_TEXELS, make_uint4_view(device, m_shadow_queue));
    bind_read_view(shared::BINDING_RAY_QUEUE_TEXELS, make_uint_view(device, m_ray_queue));
    bind_read_view(shared::BINDING_MATERIAL_QUEUE_TEXELS, make_uint_view(device, m_material_queue));
    bind_read_view(shared::BINDING_EMITTER_QUEUE_TEXELS, make_uint_view(device, m_emitter_queue));
    place_film_window(0, m_film_window);
    // Per submission: the camera and the dispatches of its bounces, or the wave's end.
    if (settings.time_kernels)
        m_timer = std::make_unique<KernelTimer>(
            device, kDispatchesPerBounce * m_settings.bounces_per_submit + 1);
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
    WavefrontPush push{};
    push.wave_start = first_pixel;
    push.wave_size = std::min({count, m_pool, pixels - first_pixel});
    push.sample_index = sample_index;
    place_film_window(push.wave_start, push.wave_size);
    push.film_start = m_film_start;
    // The wave's bounces go in submissions of bounces_per_submit; between them one read of the
    // ray queue's counter tells whether any path is left, so a wave whose paths have all ended
    // does not run the remaining (empty) bounces up to max_depth.
    uint32_t bounce = 0;
    submit([&](vk::CommandBuffer cmd) {
        record_wave_start(cmd, push);
        bounce = record_bounces(cmd, push, bounce);
    });
    while (bounce <= m_settings.max_depth && rays_queued())
        submit([&](vk::CommandBuffer cmd) { bounce = record_bounces(cmd, push, bounce); });
    submit([&](vk::CommandBuffer cmd) { record_wave_end(cmd, push, bounce); });
}

void Wavefront::submit(const std::function<void(vk::CommandBuffer)>& record) {
    m_device.submit_and_wait([&](vk::CommandBuffer cmd) {
        cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, m_kernels.layout(), 0,
                               m_kernels.set(), {});
        if (m_timer) m_timer->begin(cmd);
        record(cmd);
        // The host reads the queue counters (and, at the wave's end, the film) once it is done.
        vk::MemoryBarrier to_host(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader,
                            vk::PipelineStageFlagBits::eHost, {}, to_host, {}, {});
    });
    if (m_timer) m_timer->collect();
}

// Binds the texel view through which the kernels read one of the wavefront's own buffers, and
// keeps it for the wavefront's lifetime.
void Wavefront::bind_read_view(uint32_t binding, vk::raii::BufferView view) {
    m_kernels.bind_texel_buffer(binding, *view);
    m_read_views.push_back(std::move(view));
}

// Binds a window of the film that holds the pixels [first, first + count), unless the bound
// one does (always, when it is the whole film). Submissions wait, so no dispatch is using it.
void Wavefront::place_film_window(uint32_t first, uint32_t count) {
    if (*m_film_texels && first >= m_film_start &&
        uint64_t(first) + count <= uint64_t(m_film_start) + m_film_window)
        return;
    uint32_t pixels = m_settings.width * m_settings.height;
    m_film_start = first - first % m_film_align;
    vk::DeviceSize bytes =
        std::min(m_film_window, pixels - m_film_start) * sizeof(shared::FilmPixel);
    vk::DeviceSize offset = vk::DeviceSize(m_film_start) * sizeof(shared::FilmPixel);
    m_kernels.bind_buffer_range(shared::BINDING_FILM, m_film.buffer().handle(), offset, bytes);
    vk::raii::BufferView view = make_uint4_view(m_device, m_film.buffer(), offset, bytes);
    m_kernels.bind_texel_buffer(shared::BINDING_FILM_TEXELS, *view);
    m_film_texels = std::move(view);
}

bool Wavefront::rays_queued() const {
    return m_queues.download<shared::Queues>(m_device, 1)[0].count[shared::QUEUE_RAY] > 0;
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

// Clears the counters and queues the wave's camera rays.
void Wavefront::record_wave_start(vk::CommandBuffer cmd, const WavefrontPush& push) {
    barrier(cmd);
    cmd.fillBuffer(m_queues.handle(), 0, offsetof(shared::Queues, dispatch), 0);
    barrier(cmd);
    dispatch(cmd, "wf_camera", push, groups_for(push.wave_size));
}

// Records bounces from `first` on, at most bounces_per_submit and up to max_depth; returns the
// next bounce. The last vertex (bounce max_depth) only collects emission.
uint32_t Wavefront::record_bounces(vk::CommandBuffer cmd, WavefrontPush push, uint32_t first) {
    uint32_t end = std::min(first + m_settings.bounces_per_submit, m_settings.max_depth + 1);
    for (push.bounce = first; push.bounce < end; ++push.bounce) {
        // The extension rays, and the shadow rays of the last shade (independent of them).
        queue_args(cmd, push, 1u << shared::QUEUE_RAY | 1u << shared::QUEUE_SHADOW);
        trace_shadows(cmd, push);
        dispatch_queue(cmd, "wf_intersect", push, shared::QUEUE_RAY);
        barrier(cmd);
        // The camera rays' features (they write fields that wf_hits does not touch), misses,
        // then the emitter hits (before shade overwrites the throughput that they read).
        if (push.bounce == 0) dispatch_queue(cmd, "wf_first_hits", push, shared::QUEUE_RAY);
        dispatch_queue(cmd, "wf_hits", push, shared::QUEUE_RAY);
        queue_args(cmd, push, 1u << shared::QUEUE_EMITTER | 1u << shared::QUEUE_MATERIAL);
        dispatch_queue(cmd, "wf_emitters", push, shared::QUEUE_EMITTER);
        if (push.bounce == m_settings.max_depth) break;
        barrier(cmd);
        dispatch_queue(cmd, "wf_shade", push, shared::QUEUE_MATERIAL);
    }
    return end;
}

// The shadow rays of the shade before `push.bounce` (traced with that shade's bounce, which
// their random numbers depend on), once queue_args has snapshot them.
void Wavefront::trace_shadows(vk::CommandBuffer cmd, WavefrontPush push) {
    if (push.bounce == 0) return;
    --push.bounce;
    dispatch_queue(cmd, "wf_shadow", push, shared::QUEUE_SHADOW);
}

// The shadow rays still queued, then the film; `bounce` is the one after the last recorded.
void Wavefront::record_wave_end(vk::CommandBuffer cmd, WavefrontPush push, uint32_t bounce) {
    push.bounce = bounce;
    queue_args(cmd, push, 1u << shared::QUEUE_SHADOW);
    trace_shadows(cmd, push);
    barrier(cmd);
    dispatch(cmd, "wf_film", push, groups_for(push.wave_size));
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
