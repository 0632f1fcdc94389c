// The windowed preview under Xvfb on lavapipe, validation layers on: a fixed number of frames
// gives the headless render's image, scripted keys switch NEE and exposure and say what is not
// there yet, a resize recreates the swapchain cleanly, and without a display --preview fails
// with one line. The window tests skip, saying why, where Xvfb cannot start.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "host/output_exr.h"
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

// N turns NEE off (the image is the --no-nee render's), + raises the exposure, K says that
// the overlay is not there yet and changes nothing.
TEST_F(Preview, KeysSwitchNeeAndExposure) {
    TempDir dir;
    RunResult run =
        preview("--spp 2 --preview-frames 10 --preview-keys 0:n,1:k,2:plus --screenshot " +
                dir.file("shot.png"));
    ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "NEE off")) << run.stderr_text;
    EXPECT_TRUE(contains(run.stderr_text, "skeleton overlay is not available yet"))
        << run.stderr_text;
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
