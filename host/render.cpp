#include "host/render.h"

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>

#include "host/bvh.h"
#include "host/device.h"
#include "host/error.h"
#include "host/guide.h"
#include "host/output_png.h"
#include "host/progress.h"
#include "host/scene_gltf.h"
#include "host/stats.h"
#include "host/upload.h"
#include "host/wavefront.h"

namespace vkskel {
namespace {

std::atomic<bool> g_interrupted{false};

void on_interrupt(int) {
    g_interrupted = true;
}

// Seconds since `start` on the monotonic clock.
double since(double start) {
    return monotonic_seconds() - start;
}

// The output path: --out, or <scene stem>.exr in the current directory.
std::string output_path(const Options& options) {
    if (!options.out.empty()) return options.out;
    return std::filesystem::path(options.scene).stem().string() + ".exr";
}

// Resolution: --height, or from the camera's aspect ratio (square when it has none).
void resolve_resolution(const Options& options, const Camera& camera, RenderSettings& settings) {
    settings.width = options.width;
    float aspect = camera.aspect > 0.0f ? camera.aspect : 1.0f;
    float height = std::round(float(options.width) / aspect);
    settings.height = options.height ? options.height : uint32_t(std::max(1.0f, height));
    check_resolution(settings.width, settings.height);
}

RenderSettings make_settings(const Options& options, const Scene& scene) {
    RenderSettings settings;
    if (!options.camera.empty())
        settings.camera = choose_camera(scene, options.camera);
    else
        settings.camera = scene.cameras.empty() ? default_camera(scene) : scene.cameras.front();
    resolve_resolution(options, settings.camera, settings);
    settings.seed = uint32_t(options.seed ^ (options.seed >> 32));
    settings.max_depth = options.max_depth;
    settings.nee = options.nee;
    settings.background =
        glm::vec3(options.background[0], options.background[1], options.background[2]);
    settings.time_kernels = !options.stats.empty();
    return settings;
}

// Samples until the spp is reached, the time is up, or SIGINT; returns the samples taken and
// sets when the first one was done.
uint32_t render_samples(Wavefront& wavefront, const Options& options,
                        const RenderSettings& settings, double start, double& first_sample_done) {
    ProgressSettings ps;
    ps.pixels = uint64_t(settings.width) * settings.height;
    ps.spp = (options.spp_given || !options.time) ? options.spp : 0;
    ps.time_limit = options.time.value_or(0.0);
    ps.quiet = options.quiet;
    Progress progress(std::cerr, stderr_is_terminal(), ps);
    uint32_t spp = 0;
    while (spp < options.spp && !g_interrupted) {
        if (options.time && spp > 0 && since(start) >= *options.time) break;
        wavefront.render_sample(spp++);
        if (spp == 1) first_sample_done = monotonic_seconds();
        RayCounts rays = wavefront.ray_counts();
        progress.update(spp * ps.pixels, rays.extension + rays.shadow);
    }
    RayCounts rays = wavefront.ray_counts();
    progress.finish(spp * ps.pixels, rays.extension + rays.shadow);
    return spp;
}

}  // namespace

void install_interrupt_handler() {
    std::signal(SIGINT, on_interrupt);
}

bool interrupt_requested() {
    return g_interrupted;
}

// The probability of the skeleton lobe that --sampling skeleton uses: nearly all, but the BRDF
// keeps covering the directions the lobe cannot reach, so the estimate stays unbiased.
const float SKELETON_ONLY_C = 0.95f;

GuideOptions guide_options(const Options& options, const Camera& camera) {
    GuideOptions g;
    g.voxels = int(options.voxels);
    g.c = options.sampling == "skeleton" ? SKELETON_ONLY_C : options.c_skel;
    g.exponent = options.skeleton_strength;
    g.visibility = options.skeleton_visibility;
    g.camera = camera;
    return g;
}

void print_devices() {
    for (const auto& d : list_devices())
        std::cout << d.index << ": " << d.name << " (" << d.type << ", " << d.driver << ")\n";
}

RenderState open_render(const Options& options, const std::vector<std::string>& instance_extensions,
                        const std::vector<std::string>& device_extensions) {
    RenderState state;
    double t = monotonic_seconds();
    LoadOptions load;
    load.external_light = options.background != std::array<float, 3>{0.0f, 0.0f, 0.0f};
    state.scene = load_scene(options.scene, load);
    state.settings = make_settings(options, state.scene);
    state.seconds_load = since(t);

    t = monotonic_seconds();
    Bvh bvh = build_bvh(state.scene.positions);
    mark_alpha_triangles(state.scene, bvh);
    GpuScene gpu = build_gpu_scene(state.scene, bvh);
    state.light_count = uint32_t(gpu.lights.size());
    state.seconds_bvh = since(t);

    if (options.sampling != "brdf") {
        state.settings.guide_options = guide_options(options, state.settings.camera);
        state.guide =
            std::make_unique<Guide>(build_guide(state.scene, bvh, state.settings.guide_options));
        state.settings.guide = state.guide.get();
        if (state.guide->probe_only && !options.quiet)
            std::cerr << "vkskel: skeleton: every node of the " << kGuideProbeVoxels
                      << "-voxel probe sees every light; nothing to guide toward, the full "
                         "skeleton is skipped\n";
    }

    t = monotonic_seconds();
    state.device = std::make_unique<Device>(
        DeviceOptions{options.device, options.validate, instance_extensions, device_extensions});
    state.buffers = upload_scene(*state.device, gpu, bvh, state.guide.get());
    state.wavefront = std::make_unique<Wavefront>(*state.device, state.buffers, state.light_count,
                                                  state.settings);
    state.seconds_pipelines = since(t);
    return state;
}

RunStats render_stats(const Options& options, const RenderState& state, uint32_t spp,
                      RayCounts rays, double seconds_render) {
    RunStats stats;
    stats.version = version_string();
    stats.device = DeviceStats{state.device->info().name, state.device->info().type};
    stats.scene = options.scene;
    stats.width = state.settings.width;
    stats.height = state.settings.height;
    stats.spp = spp;
    stats.seed = options.seed;
    stats.sampling = options.sampling;
    stats.seconds.load = state.seconds_load;
    stats.seconds.bvh = state.seconds_bvh;
    stats.seconds.pipelines = state.seconds_pipelines;
    stats.seconds.render = seconds_render;
    if (const Guide* guide = state.guide.get()) {
        stats.seconds.voxelize = guide->seconds_voxelize;
        stats.seconds.skeleton = guide->seconds_skeleton;
        stats.seconds.importance = guide->seconds_importance;
        stats.skeleton = guide->stats;
    }
    stats.kernel_seconds = state.wavefront->kernel_seconds();
    stats.rays = rays;
    stats.mrays_per_second =
        double(rays.extension + rays.shadow) / std::max(seconds_render, 1e-9) * 1e-6;
    return stats;
}

int run_render(const Options& options) {
    double start = monotonic_seconds();
    std::string out = output_path(options);

    RenderState state = open_render(options);
    const Device& device = *state.device;
    const RenderSettings& settings = state.settings;
    Wavefront& wavefront = *state.wavefront;

    double t = monotonic_seconds();
    double first_sample_done = t;
    uint32_t spp = render_samples(wavefront, options, settings, t, first_sample_done);
    double seconds_render = since(t);

    Image image = wavefront.film().read(device, spp);
    ImageMetadata meta{spp, options.seed, version_string(), options.scene, options.sampling};
    write_image(out, image, meta, options.exposure);

    if (device.validation_messages() > 0)
        throw Error(std::to_string(device.validation_messages()) + " Vulkan validation messages");
    if (!options.stats.empty()) {
        RunStats stats = render_stats(options, state, spp, wavefront.ray_counts(), seconds_render);
        stats.seconds.total = since(start);
        stats.seconds.first_sample = first_sample_done - start;
        write_stats(options.stats, stats);
    }
    if (g_interrupted) {
        std::cerr << "vkskel: interrupted; wrote " << out << " with " << spp << " spp\n";
        return 130;
    }
    return 0;
}

}  // namespace vkskel
