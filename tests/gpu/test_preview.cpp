// The windowed preview under Xvfb on lavapipe, validation layers on: a fixed number of frames
// gives the headless render's image, scripted keys switch NEE and exposure, K draws the
// skeleton overlay over the image (not into the film) and takes it away again, a resize
// recreates the swapchain cleanly, a window larger than one storage-buffer binding shows without
// a validation message, --stats records the session, and without a display
// --preview fails with one line. The window tests skip, saying why, where Xvfb cannot start.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "host/output_exr.h"
#include "host/preview_overlay.h"
#include "host/preview_text.h"
#include "support/gltf_writer.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

std::string cornell() {
    return std::string(VKSKEL_SCENES_DIR) + "/cornell-box.gltf";
}

// A scene where the skeleton guides (in the Cornell box every node sees the light: no lobe).
std::string door() {
    return std::string(VKSKEL_SCENES_DIR) + "/door.gltf";
}

// Sets (or, with nullopt, unsets) an environment variable for the scope.
class ScopedEnv {
public:
    ScopedEnv(const char* name, std::optional<std::string> value) : m_name(name) {
        if (const char* old = std::getenv(name)) m_old = old;
        if (value)
            setenv(name, value->c_str(), 1);
        else
            unsetenv(name);
    }
    ~ScopedEnv() {
        if (m_old)
            setenv(m_name, m_old->c_str(), 1);
        else
            unsetenv(m_name);
    }

private:
    const char* m_name;
    std::optional<std::string> m_old;
};

// An Xvfb server on a free display number (it picks one and reports it through -displayfd),
// killed when the object goes. display() is empty when it could not start; why() says why.
class Xvfb {
public:
    Xvfb() { start(); }
    ~Xvfb() {
        if (m_pid <= 0) return;
        kill(m_pid, SIGTERM);
        waitpid(m_pid, nullptr, 0);
    }
    const std::string& display() const { return m_display; }
    const std::string& why() const { return m_why; }

private:
    void start() {
        int fds[2];
        if (pipe(fds) != 0) return void(m_why = "pipe() failed");
        m_pid = fork();
        if (m_pid == 0) {
            close(fds[0]);
            std::string fd = std::to_string(fds[1]);
            execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "320x240x24",
                   "-nolisten", "tcp", "-noreset", static_cast<char*>(nullptr));
            _exit(127);
        }
        close(fds[1]);
        if (m_pid < 0) return close(fds[0]), void(m_why = "fork() failed");
        read_display(fds[0]);
        close(fds[0]);
    }

    // The display number, written by Xvfb once it is ready (10 s at most).
    void read_display(int fd) {
        std::string text;
        pollfd p{fd, POLLIN, 0};
        while (text.find('\n') == std::string::npos && poll(&p, 1, 10000) > 0) {
            char buffer[16];
            ssize_t n = read(fd, buffer, sizeof buffer);
            if (n <= 0) break;
            text.append(buffer, size_t(n));
        }
        if (text.find('\n') != std::string::npos)
            m_display = ":" + text.substr(0, text.find('\n'));
        else
            m_why = "Xvfb did not start (Debian: apt-get install xvfb, or scripts/setup.sh)";
    }

    pid_t m_pid = -1;
    std::string m_display, m_why;
};

// An 8-bit RGB image read from a PNG; empty when it cannot be read.
struct Png {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

Png read_png(const std::string& path) {
    Png png;
    int channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &png.width, &png.height, &channels, 3);
    if (!data) return {};
    png.rgb.assign(data, data + size_t(png.width) * png.height * 3);
    stbi_image_free(data);
    return png;
}

// The mean absolute difference of two images of the same size, in 8-bit levels.
double mean_abs_difference(const Png& a, const Png& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1e9;
    double sum = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
    return sum / double(a.rgb.size());
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

using Rgb = std::array<unsigned char, 3>;

Rgb pixel(const Png& png, size_t i) {
    return {png.rgb[3 * i], png.rgb[3 * i + 1], png.rgb[3 * i + 2]};
}

// An OverlayPixel colour as 8-bit RGB (its channels are 0 or 255).
Rgb rgb_of(uint32_t color) {
    return {static_cast<unsigned char>(color & 0xffu),
            static_cast<unsigned char>((color >> 8) & 0xffu),
            static_cast<unsigned char>((color >> 16) & 0xffu)};
}

// Where `with` differs from `without`, the count of each colour `with` has there.
std::map<Rgb, size_t> changed_colors(const Png& with, const Png& without) {
    std::map<Rgb, size_t> colors;
    if (with.rgb.size() != without.rgb.size()) return {{Rgb{1, 2, 3}, 1}};
    for (size_t i = 0; i < with.rgb.size() / 3; ++i)
        if (pixel(with, i) != pixel(without, i)) ++colors[pixel(with, i)];
    return colors;
}

// The indices of the pixels of colour `color`.
std::vector<size_t> pixels_of(const Png& png, Rgb color) {
    std::vector<size_t> found;
    for (size_t i = 0; i < png.rgb.size() / 3; ++i)
        if (pixel(png, i) == color) found.push_back(i);
    return found;
}

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) return {};
    return nlohmann::json::parse(in, nullptr, false);
}

// A headless PNG of the Cornell box, 64 wide, with extra options (BRDF sampling unless they say).
Png headless(const TempDir& dir, const std::string& name, const std::string& extra,
             const std::string& scene = cornell()) {
    std::string sampling = contains(extra, "--sampling") ? "" : " --sampling brdf";
    RunResult run = run_vkskel("--scene " + scene + " --out " + dir.file(name) +
                               " --width 64 --seed 7 --quiet" + sampling + " " + extra);
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    return read_png(dir.file(name));
}

class Preview : public ::testing::Test {
protected:
    void SetUp() override {
        if (m_xvfb.display().empty())
            GTEST_SKIP() << "no X server for the preview: " << m_xvfb.why();
        m_env.emplace("DISPLAY", m_xvfb.display());
    }

    // `vkskel --preview` on the Cornell box, 64 wide, with extra options (BRDF sampling unless
    // they say).
    RunResult preview(const std::string& extra, const std::string& scene = cornell()) {
        std::string sampling = contains(extra, "--sampling") ? "" : " --sampling brdf";
        return run_vkskel("--scene " + scene + " --preview --width 64 --seed 7" + sampling +
                          " " + extra);
    }

    Xvfb m_xvfb;
    std::optional<ScopedEnv> m_env;
    ScopedEnv m_no_wayland{"WAYLAND_DISPLAY", std::nullopt};
};

// With the same seed and complete passes, the screenshot is the headless render's image.
TEST_F(Preview, ScreenshotMatchesHeadlessRender) {
    TempDir dir;
    RunResult run = preview("--spp 2 --preview-frames 10 --screenshot " + dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "closed after 10 frames at 2 spp")) << run.stderr_text;
    Png shot = read_png(dir.file("shot.png"));
    ASSERT_FALSE(shot.rgb.empty()) << "no screenshot";
    EXPECT_LE(mean_abs_difference(shot, headless(dir, "head.png", "--spp 2")), 0.5);
    // And the check can fail: another number of samples is another image.
    EXPECT_GT(mean_abs_difference(shot, headless(dir, "head1.png", "--spp 1")), 2.0);
}

// N turns NEE off (the image is the --no-nee render's), + raises the exposure.
TEST_F(Preview, KeysSwitchNeeAndExposure) {
    TempDir dir;
    RunResult run = preview("--spp 2 --preview-frames 10 --preview-keys 0:n,2:plus --screenshot " +
                            dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "NEE off")) << run.stderr_text;
    Png shot = read_png(dir.file("shot.png"));
    EXPECT_LE(
        mean_abs_difference(shot, headless(dir, "off.png", "--spp 2 --no-nee --exposure 0.5")),
        0.5);
    EXPECT_GT(mean_abs_difference(shot, headless(dir, "on.png", "--spp 2 --exposure 0.5")), 2.0);
}

// 2 switches BRDF sampling to the skeleton's: the image is the --sampling skeleton render's.
TEST_F(Preview, KeyTwoSwitchesToSkeletonSampling) {
    TempDir dir;
    RunResult run = preview(
        "--spp 2 --preview-frames 10 --preview-keys 0:2 --screenshot " + dir.file("shot.png"), door());
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "sampling skeleton")) << run.stderr_text;
    Png shot = read_png(dir.file("shot.png"));
    EXPECT_LE(mean_abs_difference(
                  shot, headless(dir, "skel.png", "--spp 2 --sampling skeleton", door())),
              0.5);
    EXPECT_GT(mean_abs_difference(shot, headless(dir, "brdf.png", "--spp 2", door())), 2.0);
}

// 1 switches mis (the default) to BRDF sampling alone.
TEST_F(Preview, KeyOneSwitchesMisToBrdf) {
    TempDir dir;
    RunResult run =
        preview("--sampling mis --spp 2 --preview-frames 10 --preview-keys 0:1 --screenshot " +
                    dir.file("shot.png"),
                door());
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    Png shot = read_png(dir.file("shot.png"));
    EXPECT_LE(mean_abs_difference(shot, headless(dir, "brdf.png", "--spp 2", door())), 0.5);
    EXPECT_GT(
        mean_abs_difference(shot, headless(dir, "mis.png", "--spp 2 --sampling mis", door())), 1.0);
}

// A resize recreates the swapchain and the film at the new size, P saves EXR and PNG, Esc
// closes and --out gets the image so far; no validation message on the way (--validate).
TEST_F(Preview, ResizeScreenshotKeyAndEscape) {
    TempDir dir;
    RunResult run =
        preview("--spp 1 --preview-frames 200 --preview-keys 2:size=96x48,12:p,14:esc --out " +
                dir.file("out.exr") + " --screenshot " + dir.file("shot.exr"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_FALSE(contains(run.stderr_text, "validation")) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "closed after 14 frames")) << run.stderr_text;
    ImageMetadata meta;
    Image out = read_exr(dir.file("out.exr"), &meta);
    EXPECT_EQ(out.width, 96u);
    EXPECT_EQ(out.height, 48u);
    EXPECT_EQ(meta.spp, 1u);
    EXPECT_EQ(read_exr(dir.file("shot.exr")).width, 96u);
    EXPECT_EQ(read_exr(dir.file("shot-1.exr")).width, 96u);
    EXPECT_EQ(read_png(dir.file("shot-1.png")).width, 96);
}

// A window whose film is larger than one storage-buffer binding (lavapipe: 128 MiB, 2^21
// pixels of 64 bytes) is shown without a validation message: the tone map reads the film
// through a texel view.
TEST_F(Preview, WindowLargerThanOneStorageBufferBinding) {
    TempDir dir;
    RunResult run = run_vkskel("--scene " + cornell() +
                               " --preview --width 1600 --height 1400 --max-depth 1 --spp 1 "
                               "--preview-frames 3 --screenshot " +
                               dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_FALSE(contains(run.stderr_text, "validation")) << run.stderr_text;
    Png shot = read_png(dir.file("shot.png"));
    EXPECT_EQ(shot.width, 1600);
    EXPECT_EQ(shot.height, 1400);
}

// K with mis: screenshots (P) before, with and after the overlay. With it, the PNG differs
// from the one before only in pixels of the overlay's colours, the skeleton's and the light's
// among them; the EXR (the film) does not differ at all; without it again the PNG is the one
// before to the bit, and the headless render's image.
TEST_F(Preview, OverlayKeyDrawsOverTheImageAndTakesItAway) {
    TempDir dir;
    RunResult run = preview(
        "--sampling mis --spp 1 --preview-frames 32 --preview-keys "
        "25:p,26:k,27:p,28:k,29:p --screenshot " +
        dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_FALSE(contains(run.stderr_text, "validation")) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "skeleton overlay on\n")) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "skeleton overlay off")) << run.stderr_text;
    ImageMetadata meta;
    Image film_before = read_exr(dir.file("shot-1.exr"), &meta);
    ASSERT_EQ(meta.spp, 1u) << "the first pass was not done by frame 25";
    Png before = read_png(dir.file("shot-1.png")), with = read_png(dir.file("shot-2.png")),
        after = read_png(dir.file("shot-3.png"));
    ASSERT_FALSE(before.rgb.empty() || with.rgb.empty() || after.rgb.empty());

    std::map<Rgb, size_t> changed = changed_colors(with, before);
    Rgb skeleton = rgb_of(kOverlaySkeletonColor), light = rgb_of(overlay_light_color(0));
    EXPECT_GT(changed[skeleton], 0u) << "no skeleton drawn";
    EXPECT_GT(changed[light], 0u) << "no light drawn";
    size_t total = 0;
    for (const auto& [color, count] : changed) {
        total += count;
        EXPECT_TRUE(color == skeleton || color == light)
            << count << " changed pixels of colour " << int(color[0]) << " " << int(color[1]) << " "
            << int(color[2]);
    }
    EXPECT_GE(total, 9u);
    EXPECT_LT(total, before.rgb.size() / 3 / 4) << "the overlay covers a quarter of the image";
    EXPECT_EQ(read_exr(dir.file("shot-2.exr")).rgb, film_before.rgb) << "the film changed";

    EXPECT_EQ(after.rgb, before.rgb) << "the overlay stayed";
    EXPECT_EQ(read_png(dir.file("shot.png")).rgb, before.rgb);
    EXPECT_LE(mean_abs_difference(before, headless(dir, "mis.png", "--spp 1 --sampling mis")), 0.5);
}

// The rows of an image from `first` on.
Png rows_from(const Png& png, size_t first) {
    Png rows = png;
    rows.height = png.height - int(first);
    rows.rgb.erase(rows.rgb.begin(), rows.rgb.begin() + long(3 * first * size_t(png.width)));
    return rows;
}

// What the window shows (scripted captures of the kernel's output) has the overlay exactly
// where the screenshots have it, in the same colours, below the text band (the window is tall
// enough for the Cornell box's skeleton node to be there).
TEST_F(Preview, OverlayOnScreenIsTheScreenshots) {
    TempDir dir;
    const uint32_t width = 128;
    RunResult run =
        run_vkskel("--scene " + cornell() +
                   " --preview --width 128 --height 240 --seed 7 --sampling mis --spp 1 "
                   "--preview-frames 30 --preview-keys "
                   "0:k,25:p,25:capture,26:k,27:p,27:capture --screenshot " +
                   dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    Png shot_on = read_png(dir.file("shot-1.png")), shot_off = read_png(dir.file("shot-2.png"));
    Png window_on = read_png(dir.file("shot-window-1.ppm"));
    Png window_off = read_png(dir.file("shot-window-2.ppm"));
    ASSERT_EQ(window_on.width, int(width));
    ASSERT_EQ(window_off.rgb.size(), shot_on.rgb.size());
    size_t band = (text_band_capacity(width, uint32_t(shot_on.height)) - 1) / width;
    size_t overlay = 0;
    for (size_t i = band * width; i < shot_on.rgb.size() / 3; ++i) {
        bool in_shot = pixel(shot_on, i) != pixel(shot_off, i);
        bool on_screen = pixel(window_on, i) != pixel(window_off, i);
        ASSERT_EQ(on_screen, in_shot) << "pixel " << i % width << ", " << i / width;
        if (!in_shot) continue;
        ASSERT_EQ(pixel(window_on, i), pixel(shot_on, i)) << "pixel " << i % width;
        ++overlay;
    }
    EXPECT_GT(overlay, 0u) << "no overlay below the text band";
    EXPECT_LE(mean_abs_difference(rows_from(window_off, band), rows_from(shot_off, band)), 0.5)
        << "the window is not the film";
}

// The overlay follows the camera: after an orbit (a scripted drag) it is drawn elsewhere.
TEST_F(Preview, OverlayMovesWithTheCamera) {
    TempDir dir;
    RunResult run = preview(
        "--sampling mis --spp 1 --preview-frames 60 --preview-keys "
        "0:k,25:p,26:drag=-60x0,55:p --screenshot " +
        dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ImageMetadata meta;
    read_exr(dir.file("shot-2.exr"), &meta);
    ASSERT_EQ(meta.spp, 1u) << "the first pass after the orbit was not done by frame 55";
    Rgb skeleton = rgb_of(kOverlaySkeletonColor);
    std::vector<size_t> before = pixels_of(read_png(dir.file("shot-1.png")), skeleton);
    std::vector<size_t> after = pixels_of(read_png(dir.file("shot-2.png")), skeleton);
    EXPECT_FALSE(before.empty());
    EXPECT_FALSE(after.empty());
    EXPECT_NE(before, after);
}

// The preview builds the skeleton whatever --sampling says (keys 2 and 3 switch to it), so
// with brdf sampling K shows it too, and says that this sampling does not use it.
TEST_F(Preview, OverlayWithBrdfSamplingShowsTheSkeleton) {
    TempDir dir;
    RunResult run = preview("--spp 1 --preview-frames 30 --preview-keys 0:k,25:p --screenshot " +
                            dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "skeleton overlay on (brdf sampling does not use it)"))
        << run.stderr_text;
    EXPECT_FALSE(
        pixels_of(read_png(dir.file("shot-1.png")), rgb_of(kOverlaySkeletonColor)).empty());
}

// A closed room around a floating ball, lit from the ceiling: the void is a shell whose thin
// complex is a closed surface, so the skeleton graph has no node at all.
TestScene shell_scene() {
    TestScene scene;
    int grey = scene.material({});
    TestMaterial lamp;
    lamp.base_color = glm::vec3(0.0f);
    lamp.emission = glm::vec3(1.0f);
    int light = scene.material(lamp);
    scene.sphere(grey, glm::vec3(0.0f), 2.0f, 12, true);
    scene.sphere(grey, glm::vec3(0.0f), 0.6f, 12, false);
    float y = 1.7f, h = 0.3f;  // facing down
    scene.quad(light, {-h, y, -h}, {h, y, -h}, {h, y, h}, {-h, y, h});
    TestCamera camera;
    camera.position = glm::vec3(0.0f, 0.0f, 1.5f);
    camera.target = glm::vec3(0.0f);
    camera.yfov = 1.2f;
    scene.camera(camera);
    return scene;
}

// Without a skeleton graph K says that there is no overlay and draws nothing.
TEST_F(Preview, OverlayNotAvailableWithoutASkeleton) {
    TempDir dir;
    shell_scene().write(dir.file("shell.gltf"));
    RunResult run = run_vkskel("--scene " + dir.file("shell.gltf") +
                               " --preview --width 48 --spp 1 --voxels 32 --preview-frames 30 "
                               "--preview-keys 24:p,25:k,26:p --screenshot " +
                               dir.file("shot.png") + " --stats " + dir.file("s.json"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    ASSERT_EQ(read_json(dir.file("s.json"))["skeleton"]["nodes"], 0) << "the scene has a graph";
    EXPECT_TRUE(contains(run.stderr_text, "skeleton overlay: not available")) << run.stderr_text;
    EXPECT_EQ(read_png(dir.file("shot-2.png")).rgb, read_png(dir.file("shot-1.png")).rgb);
}

// --stats in the preview: the headless render's keys, for the last view (1 switches mis to
// brdf here), with the rays of the whole session: exactly those of the two headless renders.
TEST_F(Preview, StatsRecordTheSession) {
    TempDir dir;
    RunResult run = preview(
        "--sampling mis --spp 1 --preview-frames 50 --preview-keys 25:1 "
        "--stats " +
        dir.file("s.json"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    nlohmann::json stats = read_json(dir.file("s.json"));
    ASSERT_TRUE(stats.is_object()) << "no valid JSON";
    for (const char* key : {"version", "device", "scene", "width", "height", "spp", "seed",
                            "sampling", "seconds", "rays", "mrays_per_second", "skeleton"})
        EXPECT_TRUE(stats.contains(key)) << key;
    for (const char* key :
         {"load", "bvh", "voxelize", "skeleton", "importance", "pipelines", "render", "total"})
        EXPECT_TRUE(stats["seconds"].contains(key)) << key;
    EXPECT_TRUE(stats["device"].contains("name") && stats["device"].contains("type"));
    EXPECT_EQ(stats["width"], 64);
    EXPECT_EQ(stats["height"], 64);
    EXPECT_EQ(stats["spp"], 1);
    EXPECT_EQ(stats["seed"], 7);
    EXPECT_EQ(stats["sampling"], "brdf");
    EXPECT_GT(stats["mrays_per_second"].get<double>(), 0.0);
    EXPECT_GT(stats["skeleton"]["nodes"].get<int>(), 0);

    uint64_t extension = 0, shadow = 0;
    for (const char* sampling : {"mis", "brdf"}) {
        std::string file = dir.file(std::string(sampling) + ".json");
        headless(dir, std::string(sampling) + ".png",
                 "--spp 1 --sampling " + std::string(sampling) + " --stats " + file);
        nlohmann::json one = read_json(file);
        extension += one["rays"]["extension"].get<uint64_t>();
        shadow += one["rays"]["shadow"].get<uint64_t>();
    }
    EXPECT_EQ(stats["rays"]["extension"].get<uint64_t>(), extension);
    EXPECT_EQ(stats["rays"]["shadow"].get<uint64_t>(), shadow);
}

// No display at all: one line naming the problem, non-zero; a headless render still works.
TEST(PreviewWithoutDisplay, FailsWithOneLine) {
    ScopedEnv no_x("DISPLAY", std::nullopt), no_wayland("WAYLAND_DISPLAY", std::nullopt);
    RunResult run = run_vkskel("--scene " + cornell() + " --preview --width 32 --spp 1");
    EXPECT_NE(run.exit_code, 0);
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "needs a display")) << run.stderr_text;
    TempDir dir;
    RunResult render = run_vkskel("--scene " + cornell() + " --out " + dir.file("x.png") +
                                  " --width 16 --spp 1 --quiet --sampling brdf");
    EXPECT_EQ(render.exit_code, 0) << render.stderr_text;
}

// A display that cannot be opened: one line from GLFW's failure, non-zero.
TEST(PreviewWithoutDisplay, UnreachableDisplayFailsWithOneLine) {
    ScopedEnv bad_x("DISPLAY", ":4093"), no_wayland("WAYLAND_DISPLAY", std::nullopt);
    RunResult run = run_vkskel("--scene " + cornell() + " --preview --width 32 --spp 1");
    EXPECT_NE(run.exit_code, 0);
    EXPECT_EQ(line_count(run.stderr_text), 1) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "cannot open the display")) << run.stderr_text;
}

}  // namespace
}  // namespace vkskel::test
