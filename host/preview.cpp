#include "host/preview.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "host/error.h"
#include "host/output_png.h"
#include "host/preview_camera.h"
#include "host/preview_frame.h"
#include "host/preview_overlay.h"
#include "host/preview_refine.h"
#include "host/preview_swapchain.h"
#include "host/preview_text.h"
#include "host/preview_window.h"
#include "host/progress.h"
#include "host/render.h"
#include "host/stats.h"

namespace vkskel {
namespace {

constexpr float kExposureStep = 0.5f;    // EV per + or - press
constexpr double kStatusInterval = 0.5;  // seconds between Mrays/s and title updates
constexpr double kMessageSeconds = 3.0;  // how long a key's message stays on screen
constexpr double kIdleWait = 0.05;       // event wait once the image is done
constexpr float kMaxFlyStep = 0.1f;      // seconds of flight per frame at most

const std::vector<std::string> HELP = {
    "drag: orbit",   "wheel: dolly",  "WASD QE: fly",        "1 2 3: brdf skeleton mis",
    "N: NEE",        "+ -: exposure", "K: skeleton overlay", "P: screenshot",
    "R: reset view", "Esc: quit"};

// The render's device state, opened with the extensions a window needs, and with the skeleton
// built whatever --sampling says, so that the strategy keys can switch to it.
RenderState open_for_window(Options options, const Glfw& glfw) {
    if (options.sampling == "brdf") options.sampling = "mis";
    try {
        return open_render(options, glfw.instance_extensions(), {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
    } catch (const vk::ExtensionNotPresentError& e) {
        throw Error(std::string("--preview: this Vulkan driver cannot show a window (") + e.what() +
                    ")");
    }
}

// The image the window shows: each pixel's sums over its own sample count, so that a pass in
// progress leaves no seam; `spp` becomes the samples that every pixel has.
Image shown_image(const Device& device, const Film& film, uint32_t& spp) {
    size_t count = size_t(film.width()) * film.height();
    auto pixels = film.buffer().download<shared::FilmPixel>(device, count);
    Image image;
    image.width = film.width();
    image.height = film.height();
    image.rgb.resize(3 * count);
    image.albedo.resize(3 * count);
    image.normal.resize(3 * count);
    image.depth.resize(count);
    float fewest = pixels.empty() ? 0.0f : pixels[0].radiance.w;
    for (size_t i = 0; i < count; ++i) {
        const shared::FilmPixel& p = pixels[i];
        fewest = std::min(fewest, p.radiance.w);
        float scale = p.radiance.w > 0 ? 1.0f / p.radiance.w : 0.0f;
        for (int c = 0; c < 3; ++c) {
            image.rgb[3 * i + c] = p.radiance[c] * scale;
            image.albedo[3 * i + c] = p.albedo[c] * scale;
            image.normal[3 * i + c] = p.normal[c] * scale;
        }
        image.depth[i] = p.albedo.w * scale;
    }
    spp = uint32_t(fewest);
    return image;
}

// Whether a path names a PNG (by its extension, any case).
bool is_png(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext == ".png";
}

// "+1.5" for an exposure.
std::string signed_text(float value) {
    char text[32];
    std::snprintf(text, sizeof text, "%+.1f", value);
    return text;
}

class Preview {
public:
    Preview(const Options& options, const Glfw& glfw);
    int run();

private:
    bool finished() const;
    void frame();
    void play_script();
    void handle_key(int key);
    void move_camera(const Input& input);
    void restart_view();
    void toggle_overlay();
    void refresh_overlay();
    void resize(vk::Extent2D size);
    void match_film();
    void rebuild_wavefront(vk::Extent2D size);
    void refine();
    void update_status();
    std::vector<uint32_t> text();
    void set_sampling(const std::string& sampling);
    void apply_sampling();
    void say(const std::string& message);
    void screenshot();
    std::filesystem::path shot_base() const;
    void capture();
    void write(const std::string& path, bool with_overlay);
    void finish();
    void write_stats_file() const;
    Wavefront& wavefront() { return *m_state.wavefront; }
    uint32_t pixels() const { return m_state.settings.width * m_state.settings.height; }

    const Options& m_options;
    double m_start = monotonic_seconds();
    std::vector<ScriptedInput> m_script;
    size_t m_script_next = 0;
    RenderState m_state;
    Window m_window;
    vk::raii::SurfaceKHR m_surface;
    Swapchain m_swapchain;
    FramePresenter m_presenter;
    CameraController m_camera;
    Refiner m_refiner;

    bool m_nee;
    std::string m_sampling;
    float m_exposure;
    bool m_close = false, m_recreate = false;
    uint32_t m_frames = 0, m_shots = 0, m_captures = 0;
    bool m_capture = false;  // a scripted capture is due after this frame
    double m_last_frame;
    // Status: rays per second over the last interval, and the last message of a key.
    double m_status_time, m_mrays = 0;
    uint64_t m_status_rays = 0;
    std::string m_message;
    double m_message_until = 0;
    std::string m_text_key;
    std::vector<uint32_t> m_text;
    // The skeleton overlay (K): on or off, and its pixels for the current view and film.
    bool m_overlay = false, m_overlay_stale = true;
    OverlayImage m_overlay_pixels;
    // For --stats: the rays of the wavefronts already replaced, the seconds spent rendering,
    // and when the first complete pass was done.
    RayCounts m_rays_before;
    double m_render_seconds = 0;
    std::optional<double> m_first_pass;
};

Preview::Preview(const Options& options, const Glfw& glfw)
    : m_options(options),
      m_script(parse_preview_keys(options.preview_keys)),
      m_state(open_for_window(options, glfw)),
      m_window(m_state.settings.width, m_state.settings.height,
               "vkskel - " + std::filesystem::path(options.scene).filename().string()),
      m_surface(m_window.create_surface(m_state.device->instance())),
      m_swapchain(*m_state.device, m_surface, m_window.framebuffer_size()),
      m_presenter(*m_state.device),
      m_camera(m_state.settings.camera, m_state.scene.bounds),
      m_refiner({pixels(), wavefront().pool_paths(), options.spp_given ? options.spp : kMaxSpp,
                 options.time.value_or(0.0)},
                monotonic_seconds),
      m_nee(options.nee),
      m_sampling(options.sampling),
      m_exposure(options.exposure),
      m_last_frame(monotonic_seconds()),
      m_status_time(monotonic_seconds()) {
    std::stable_sort(
        m_script.begin(), m_script.end(),
        [](const ScriptedInput& a, const ScriptedInput& b) { return a.frame < b.frame; });
    // The window manager may have given another size than asked for: the film follows it.
    if (m_sampling == "brdf") apply_sampling();
    match_film();
}

int Preview::run() {
    while (!finished()) frame();
    finish();
    return interrupt_requested() ? 130 : 0;
}

bool Preview::finished() const {
    if (m_options.preview_frames && m_frames >= m_options.preview_frames) return true;
    return m_close || m_window.should_close() || interrupt_requested();
}

// One frame: input, a bounded piece of rendering, the tone-mapped film on screen.
void Preview::frame() {
    play_script();
    poll_events(m_refiner.done() ? kIdleWait : 0.0);
    Input input = m_window.take_input();
    for (int key : input.pressed) handle_key(key);
    if (finished()) return;
    move_camera(input);
    vk::Extent2D size = m_window.framebuffer_size();
    if (size.width == 0 || size.height == 0) return poll_events(kIdleWait);  // minimized
    vk::Extent2D extent = m_swapchain.extent();
    if (m_recreate || size.width != extent.width || size.height != extent.height) resize(size);
    refine();
    update_status();
    refresh_overlay();
    auto shown = m_presenter.show(m_swapchain, wavefront().film(), m_exposure, text());
    if (shown != FramePresenter::Shown::recreate) ++m_frames;
    m_recreate = shown != FramePresenter::Shown::frame;
    if (m_capture && shown != FramePresenter::Shown::recreate) capture();
}

// A scripted capture: the frame just shown as <screenshot stem>-window-N.ppm (binary P6).
void Preview::capture() {
    m_capture = false;
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgb = m_presenter.shown_rgb(width, height);
    std::string path = shot_base().string() + "-window-" + std::to_string(++m_captures) + ".ppm";
    std::ofstream out(path, std::ios::binary);
    out << "P6\n" << width << " " << height << "\n255\n";
    out.write(reinterpret_cast<const char*>(rgb.data()), std::streamsize(rgb.size()));
    if (!out) throw Error("cannot write " + path);
}

// The --preview-keys events due by this frame.
void Preview::play_script() {
    for (; m_script_next < m_script.size() && m_script[m_script_next].frame <= m_frames;
         ++m_script_next) {
        const ScriptedInput& input = m_script[m_script_next];
        if (input.key) {
            handle_key(input.key);
        } else if (input.capture) {
            m_capture = true;
        } else if (input.width) {
            m_window.set_size(input.width, input.height);
        } else {
            m_camera.orbit(input.drag);
            restart_view();
        }
    }
}

void Preview::handle_key(int key) {
    switch (key) {
        case GLFW_KEY_ESCAPE:
            m_close = true;
            break;
        case GLFW_KEY_1:
            set_sampling("brdf");
            break;
        case GLFW_KEY_2:
            set_sampling("skeleton");
            break;
        case GLFW_KEY_3:
            set_sampling("mis");
            break;
        case GLFW_KEY_N:
            m_nee = !m_nee;
            say(m_nee ? "NEE on" : "NEE off");
            restart_view();
            break;
        case GLFW_KEY_EQUAL:
        case GLFW_KEY_KP_ADD:
            m_exposure += kExposureStep;
            break;
        case GLFW_KEY_MINUS:
        case GLFW_KEY_KP_SUBTRACT:
            m_exposure -= kExposureStep;
            break;
        case GLFW_KEY_K:
            toggle_overlay();
            break;
        case GLFW_KEY_P:
            screenshot();
            break;
        case GLFW_KEY_R:
            m_camera.reset();
            restart_view();
            break;
        default:
            break;
    }
}

// Left drag orbits, the wheel dollies, WASD and QE fly; any move starts accumulation over.
void Preview::move_camera(const Input& input) {
    double now = monotonic_seconds();
    float seconds = std::min(float(now - m_last_frame), kMaxFlyStep);
    m_last_frame = now;
    glm::vec3 axes(0.0f);
    auto axis = [&](int plus, int minus) {
        return float(m_window.key_down(plus)) - float(m_window.key_down(minus));
    };
    axes = {axis(GLFW_KEY_D, GLFW_KEY_A), axis(GLFW_KEY_E, GLFW_KEY_Q),
            axis(GLFW_KEY_W, GLFW_KEY_S)};
    bool moved = false;
    if (input.drag != glm::vec2(0.0f)) m_camera.orbit(input.drag), moved = true;
    if (input.wheel != 0) m_camera.dolly(input.wheel), moved = true;
    if (axes != glm::vec3(0.0f)) m_camera.fly(axes, seconds), moved = true;
    if (moved) restart_view();
}

void Preview::restart_view() {
    wavefront().set_view(m_camera.camera(), m_nee);
    m_refiner.restart(pixels(), wavefront().pool_paths());
    m_overlay_stale = true;
}

// K: the skeleton overlay on or off; the preview builds the skeleton whatever --sampling says
// (for the keys 2 and 3), so it is there unless the scene has none.
void Preview::toggle_overlay() {
    const Guide* guide = m_state.guide.get();
    if (!guide || guide->node_positions.empty())
        return say("skeleton overlay: not available (this scene has no skeleton)");
    m_overlay = !m_overlay;
    m_overlay_stale = true;
    std::string unused = m_sampling == "brdf" ? " (brdf sampling does not use it)" : "";
    say(m_overlay ? "skeleton overlay on" + unused : "skeleton overlay off");
}

// The overlay's pixels for the current camera and film, given to the presenter.
void Preview::refresh_overlay() {
    if (!m_overlay_stale) return;
    m_overlay_stale = false;
    if (!m_overlay) return m_presenter.set_overlay(nullptr);
    m_overlay_pixels = draw_overlay(*m_state.guide, m_camera.camera(), m_state.settings.width,
                                    m_state.settings.height);
    m_presenter.set_overlay(&m_overlay_pixels);
}

// A new swapchain for the window's size, and a film of the swapchain's size.
void Preview::resize(vk::Extent2D size) {
    m_presenter.wait();
    m_swapchain.recreate(size);
    match_film();
    m_recreate = false;
}

void Preview::match_film() {
    vk::Extent2D extent = m_swapchain.extent();
    if (extent.width != m_state.settings.width || extent.height != m_state.settings.height)
        rebuild_wavefront(extent);
}

void Preview::rebuild_wavefront(vk::Extent2D size) {
    RenderSettings& settings = m_state.settings;
    settings.width = size.width;
    settings.height = size.height;
    settings.camera = m_camera.camera();
    settings.nee = m_nee;
    RayCounts done = wavefront().ray_counts();
    m_rays_before.extension += done.extension;
    m_rays_before.shadow += done.shadow;
    m_state.wavefront.reset();
    m_state.wavefront = std::make_unique<Wavefront>(*m_state.device, m_state.buffers,
                                                    m_state.light_count, settings);
    m_refiner.restart(pixels(), wavefront().pool_paths());
    m_status_rays = 0;
    m_overlay_stale = true;
}

void Preview::refine() {
    Wavefront& w = wavefront();
    double start = monotonic_seconds();
    m_refiner.refine([&w](uint32_t sample, uint32_t first, uint32_t count) {
        w.render_pixels(sample, first, count);
    });
    double now = monotonic_seconds();
    m_render_seconds += now - start;
    if (!m_first_pass && m_refiner.complete_passes() > 0) m_first_pass = now - m_start;
}

// Mrays/s over the last interval, and the window's title.
void Preview::update_status() {
    double now = monotonic_seconds();
    if (now - m_status_time < kStatusInterval) return;
    RayCounts counts = wavefront().ray_counts();
    uint64_t rays = counts.extension + counts.shadow;
    m_mrays =
        rays >= m_status_rays ? double(rays - m_status_rays) / (now - m_status_time) * 1e-6 : 0.0;
    m_status_rays = rays;
    m_status_time = now;
    char title[256];
    std::snprintf(title, sizeof title, "vkskel - %s - %u spp - %.2f Mrays/s",
                  std::filesystem::path(m_options.scene).filename().string().c_str(),
                  m_refiner.complete_passes(), m_mrays);
    m_window.set_title(title);
}

// The text band: the status, a key's message for a while, the help.
std::vector<uint32_t> Preview::text() {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.2f Mrays/s", m_mrays);
    std::vector<std::string> items = {std::to_string(m_refiner.complete_passes()) + " spp", rate,
                                      m_sampling, m_nee ? "NEE on" : "NEE off",
                                      "EV " + signed_text(m_exposure)};
    if (monotonic_seconds() < m_message_until) items.push_back(m_message);
    items.insert(items.end(), HELP.begin(), HELP.end());
    std::string key;
    for (const std::string& item : items) key += item + '\n';
    key += std::to_string(m_state.settings.width) + "x" + std::to_string(m_state.settings.height);
    // Laid out again only when something in it changed.
    if (key != m_text_key) {
        m_text = text_band(wrap_items(items, m_state.settings.width), m_state.settings.width,
                           m_state.settings.height);
        m_text_key = key;
    }
    return m_text;
}

// 1, 2, 3: brdf, skeleton, mis; accumulation starts over with the new estimator.
void Preview::set_sampling(const std::string& sampling) {
    if (sampling == m_sampling) return;
    if (sampling != "brdf" && !m_state.guide)
        return say("no skeleton for this scene; staying on brdf");
    m_sampling = sampling;
    say("sampling " + sampling);
    apply_sampling();
}

// The wavefront again with the guidance of m_sampling (its parameters are set at creation).
void Preview::apply_sampling() {
    Options options = m_options;
    options.sampling = m_sampling;
    RenderSettings& settings = m_state.settings;
    settings.guide_options = guide_options(options, settings.guide_options.camera);
    settings.guide = m_sampling == "brdf" ? nullptr : m_state.guide.get();
    m_presenter.wait();
    rebuild_wavefront({settings.width, settings.height});
}

// One line on stderr, and on screen for a few seconds.
void Preview::say(const std::string& message) {
    std::cerr << "vkskel: " << message << "\n";
    m_message = message;
    m_message_until = monotonic_seconds() + kMessageSeconds;
}

// Where P's files go: beside --screenshot, or <scene>-preview in the current directory.
std::filesystem::path Preview::shot_base() const {
    namespace fs = std::filesystem;
    return m_options.screenshot.empty()
               ? fs::path(fs::path(m_options.scene).stem().string() + "-preview")
               : fs::path(m_options.screenshot).replace_extension();
}

// P: the image shown so far as EXR and PNG, beside --screenshot or as <scene>-preview-N.
void Preview::screenshot() {
    std::string stem = shot_base().string() + "-" + std::to_string(++m_shots);
    write(stem + ".exr", true);
    write(stem + ".png", true);
    say("saved " + stem + ".exr and " + stem + ".png");
}

// The image shown; a PNG with the overlay when it is on (an EXR keeps the film's values alone).
void Preview::write(const std::string& path, bool with_overlay) {
    m_presenter.wait();
    uint32_t spp = 0;
    Image image = shown_image(*m_state.device, m_state.wavefront->film(), spp);
    if (with_overlay && m_overlay && is_png(path)) {
        refresh_overlay();
        apply_overlay(image, m_overlay_pixels, m_exposure);
    }
    ImageMetadata meta{spp, m_options.seed, version_string(), m_options.scene, m_sampling};
    write_image(path, image, meta, m_exposure);
}

// The window has closed: --screenshot and --out get the last frame shown.
void Preview::finish() {
    m_presenter.wait();
    m_state.device->device().waitIdle();
    if (!m_options.screenshot.empty()) write(m_options.screenshot, true);
    if (m_options.out_given) write(m_options.out, false);
    if (!m_options.quiet)
        std::cerr << "vkskel: preview closed after " << m_frames << " frames at "
                  << m_refiner.complete_passes() << " spp"
                  << (m_options.out_given ? "; wrote " + m_options.out : std::string()) << "\n";
    if (uint32_t messages = m_state.device->validation_messages())
        throw Error(std::to_string(messages) + " Vulkan validation messages");
    if (!m_options.stats.empty()) write_stats_file();
}

// --stats as the headless render writes it, for the last view: its size, sampling and complete
// passes; the rays and rendering seconds of the whole session.
void Preview::write_stats_file() const {
    RayCounts rays = m_state.wavefront->ray_counts();
    rays.extension += m_rays_before.extension;
    rays.shadow += m_rays_before.shadow;
    RunStats stats =
        render_stats(m_options, m_state, m_refiner.complete_passes(), rays, m_render_seconds);
    stats.sampling = m_sampling;
    stats.seconds.total = monotonic_seconds() - m_start;
    stats.seconds.first_sample = m_first_pass;
    write_stats(m_options.stats, stats);
}

}  // namespace

int run_preview(const Options& options) {
    check_display();
    Glfw glfw;
    Preview preview(options, glfw);
    return preview.run();
}

}  // namespace vkskel
