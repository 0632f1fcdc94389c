#pragma once
// The wavefront path tracer: a bounded pool of paths in buffers and the kernel sequence camera
// rays, then per bounce intersect -> (the first hits' features) -> misses, routing the hits ->
// emitter hits -> shade (sample + NEE) -> shadow rays (traced alongside the next bounce's
// intersect), then film; linked by queues whose counters live on the device. A wave's bounces
// go in a few submissions, and the wave ends once no path is left.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "host/buffer.h"
#include "host/film.h"
#include "host/guide.h"
#include "host/kernel_timer.h"
#include "host/pipeline.h"
#include "host/stats.h"
#include "host/upload.h"
#include "shared/wavefront.h"

namespace vkskel {

struct RenderSettings {
    uint32_t width = 512, height = 512;
    uint32_t seed = 0;
    uint32_t max_depth = 64;
    bool nee = true;
    glm::vec3 background{0.0f};  // radiance of the rays that escape (--background)
    Camera camera;
    uint32_t pool_paths = 0;       // 0: as many as the device's storage-buffer range allows
    const Guide* guide = nullptr;  // skeleton guidance, or none (BRDF sampling)
    GuideOptions guide_options;
    bool time_kernels = false;  // device seconds per kernel (timestamp queries)
    // Bounces per submission: a bound on the work of one submit, and how often the wave checks
    // whether any path is left. The image does not depend on it.
    uint32_t bounces_per_submit = 8;
    // For tests: the film is bound a window at a time even where all of it would fit.
    bool film_in_windows = false;
};

class Wavefront {
public:
    Wavefront(const Device& device, const SceneBuffers& scene, uint32_t light_count,
              const RenderSettings& settings);

    // Adds sample `sample_index` to every pixel of the film; returns when it is done.
    void render_sample(uint32_t sample_index);

    // Adds sample `sample_index` to the pixels [first_pixel, first_pixel + count) (row-major),
    // at most pool_paths() of them: a bounded piece of work, for progressive display.
    void render_pixels(uint32_t sample_index, uint32_t first_pixel, uint32_t count);
    uint32_t pool_paths() const { return m_pool; }

    // Starts accumulation over (after a camera change, say).
    void clear_film();

    // A new camera or NEE switch (same resolution); clears the film.
    void set_view(const Camera& camera, bool nee);
    const RenderSettings& settings() const { return m_settings; }

    const Film& film() const { return m_film; }
    RayCounts ray_counts() const;
    // Device seconds per kernel so far; empty unless settings().time_kernels.
    std::vector<std::pair<std::string, double>> kernel_seconds() const;

private:
    void submit(const std::function<void(vk::CommandBuffer)>& record);
    bool rays_queued() const;
    void bind_read_view(uint32_t binding, vk::raii::BufferView view);
    void place_film_window(uint32_t first, uint32_t count);
    void record_wave_start(vk::CommandBuffer cmd, const shared::WavefrontPush& push);
    uint32_t record_bounces(vk::CommandBuffer cmd, shared::WavefrontPush push, uint32_t first);
    void trace_shadows(vk::CommandBuffer cmd, shared::WavefrontPush push);
    void record_wave_end(vk::CommandBuffer cmd, shared::WavefrontPush push, uint32_t bounce);
    void dispatch(vk::CommandBuffer cmd, const char* kernel, const shared::WavefrontPush& push,
                  uint32_t groups);
    void dispatch_queue(vk::CommandBuffer cmd, const char* kernel,
                        const shared::WavefrontPush& push, uint32_t queue);
    void queue_args(vk::CommandBuffer cmd, shared::WavefrontPush push, uint32_t mask);

    const Device& m_device;
    RenderSettings m_settings;
    uint32_t m_light_count;
    uint32_t m_pool;
    Kernels m_kernels;
    Buffer m_params, m_paths, m_queues, m_ray_queue, m_material_queue, m_emitter_queue,
        m_shadow_queue;
    Film m_film;
    std::vector<vk::raii::BufferView> m_read_views;  // of the paths and the queues
    // The window of the film that the kernels see (all of it unless it is too large).
    uint32_t m_film_align, m_film_window, m_film_start = 0;
    vk::raii::BufferView m_film_texels{nullptr};
    std::unique_ptr<KernelTimer> m_timer;  // null unless settings.time_kernels
};

// The camera as the kernels see it, for an image of width x height.
shared::RenderParams make_render_params(const RenderSettings& settings, uint32_t light_count);

}  // namespace vkskel
