#pragma once
// A headless render from the command line's options to the image and stats files.
#include <memory>
#include <string>
#include <vector>

#include "host/cli.h"
#include "host/device.h"
#include "host/scene.h"
#include "host/stats.h"
#include "host/upload.h"
#include "host/wavefront.h"

namespace vkskel {

// What a render keeps: the scene, the device, the scene's buffers on it and the wavefront
// (in that order, so the wavefront goes before what it uses), and how long each took.
struct RenderState {
    Scene scene;
    std::unique_ptr<Guide> guide;  // skeleton guidance (null with --sampling brdf)
    RenderSettings settings;
    uint32_t light_count = 0;
    std::unique_ptr<Device> device;
    SceneBuffers buffers;
    std::unique_ptr<Wavefront> wavefront;
    double seconds_load = 0, seconds_bvh = 0, seconds_pipelines = 0;
};

// Loads the scene, builds its BVH, opens the device that `options` name (with the given extra
// Vulkan extensions, for a window), uploads the scene and builds the wavefront.
RenderState open_render(const Options& options, const std::vector<std::string>& instance_extensions = {},
                        const std::vector<std::string>& device_extensions = {});

// The skeleton guidance that --sampling and the guide options ask for, seen from `camera`.
GuideOptions guide_options(const Options& options, const Camera& camera);

// The --stats object of the render `state` holds, after `spp` samples that took
// `seconds_render` seconds and traced `rays`; the caller adds the total and first-sample seconds.
RunStats render_stats(const Options& options, const RenderState& state, uint32_t spp,
                      RayCounts rays, double seconds_render);

// Renders as `options` say; returns the exit status (0, or 130 when interrupted). Throws
// vkskel::Error (or vk::SystemError) for anything that stops the render.
int run_render(const Options& options);

// Prints the Vulkan devices, one line each, to stdout.
void print_devices();

// Set by SIGINT: the render stops after the current sample and writes what it has.
void install_interrupt_handler();

// Whether SIGINT has come (the preview closes its window then).
bool interrupt_requested();

}  // namespace vkskel
