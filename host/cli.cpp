#include "host/cli.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "host/error.h"

#ifndef VKSKEL_VERSION
#define VKSKEL_VERSION "unknown"
#endif

namespace vkskel {
namespace {

constexpr int kUsageExitCode = 2;

// Library messages can span lines; vkskel's are one line.
std::string one_line(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text;
}

// Shortest round-trip text of a number, for messages.
template <typename T>
std::string number_text(T value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

// A decimal integer in [lo, hi], or a one-line error naming the option.
template <typename T>
T parse_integer(const std::string& option, const std::string& text, T lo, T hi) {
    long long value = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc() && ptr == end && value >= 0 && uint64_t(value) >= uint64_t(lo) &&
        uint64_t(value) <= uint64_t(hi))
        return T(value);
    if (ec == std::errc::invalid_argument || ptr != end)
        throw Error(option + ": '" + text + "' is not a whole number");
    throw Error(option + " must be between " + number_text(lo) + " and " + number_text(hi) +
                " (got " + text + ")");
}

// A 64-bit unsigned decimal integer (the seed).
uint64_t parse_u64(const std::string& option, const std::string& text) {
    uint64_t value = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc() && ptr == end) return value;
    if (ec == std::errc::result_out_of_range)
        throw Error(option + " must be between 0 and 18446744073709551615 (got " + text + ")");
    throw Error(option + ": '" + text + "' is not a whole number >= 0");
}

// A finite decimal number.
double parse_real(const std::string& option, const std::string& text) {
    double value = 0;
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || !std::isfinite(value))
        throw Error(option + ": '" + text + "' is not a finite number");
    return value;
}

// A finite number in [lo, hi].
double parse_real_in(const std::string& option, const std::string& text, double lo, double hi) {
    double value = parse_real(option, text);
    if (value < lo || value > hi)
        throw Error(option + " must be between " + number_text(lo) + " and " + number_text(hi) +
                    " (got " + text + ")");
    return value;
}

// --background: one finite number >= 0 for all three channels, or three separated by commas.
std::array<float, 3> parse_background(const std::string& text) {
    std::vector<std::string> parts{""};
    for (char c : text) {
        if (c == ',')
            parts.emplace_back();
        else
            parts.back() += c;
    }
    if (parts.size() != 1 && parts.size() != 3)
        throw Error("--background: '" + text + "' must be one number or R,G,B");
    std::array<float, 3> rgb{};
    for (size_t i = 0; i < 3; ++i) {
        double value = parse_real("--background", parts[parts.size() == 1 ? 0 : i]);
        if (value < 0.0 || value > 3.0e38)
            throw Error("--background: '" + text + "' must be >= 0 and finite in every channel");
        rgb[i] = float(value);
    }
    return rgb;
}

// The extension of path in lower case, with its dot.
std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

// Refuses an output path whose directory does not exist, before any work is done.
void check_output_directory(const std::string& option, const std::string& path) {
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (path.empty() || std::filesystem::path(path).filename().empty())
        throw Error(option + ": '" + path + "' is not a file name");
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        throw Error(option + ": directory '" + dir.string() + "' does not exist");
}

// Refuses an output path without one of the given extensions or without a directory.
void check_output(const std::string& option, const std::string& path,
                  const std::vector<std::string>& extensions) {
    std::string ext = lower_extension(path);
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
        std::string list;
        for (const std::string& e : extensions) list += (list.empty() ? "" : " or ") + e;
        throw Error(option + ": '" + path + "' must end in " + list);
    }
    check_output_directory(option, path);
}

// Whether text is a non-empty run of decimal digits.
bool is_index(const std::string& text) {
    return !text.empty() &&
           std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

// Render option values as typed, before conversion and range checks.
struct RenderText {
    std::string spp = "64", time, width = "512", height, seed = "0", max_depth = "64";
    std::string c_skel = "0.5", strength = "2", voxels = "128", exposure = "0", background = "0";
    std::string preview_frames;
    bool no_nee = false;
    bool skeleton_visibility = false;
    bool no_skeleton_visibility = false;
};

// The CLI11 application with every option of DESIGN.md §3 bound to its value.
class CommandLine {
public:
    CommandLine();
    ParseResult parse(int argc, const char* const* argv);

private:
    void add_render_options();
    void add_skeleton_command();
    Options finish_render() const;
    void finish_preview(Options& o) const;
    SkeletonCommandOptions finish_skeleton() const;
    void refuse_render_options_with_subcommand() const;

    CLI::App m_app{"vkskel: a headless Vulkan path tracer with skeleton-guided sampling", "vkskel"};
    CLI::App* m_skeleton_app = nullptr;
    Options m_render;
    RenderText m_text;
    SkeletonCommandOptions m_skeleton;
    std::string m_skeleton_voxels = "128";
};

CommandLine::CommandLine() {
    // Errors become one line "vkskel: ..."; help and version go to stdout.
    m_app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return "vkskel: " + one_line(e.what()) + "\n";
    });
    m_app.set_version_flag("--version", version_string(), "print the version and exit");
    m_app.require_subcommand(0, 1);
    add_render_options();
    add_skeleton_command();
}

void CommandLine::add_render_options() {
    CLI::App& a = m_app;
    a.add_option("--scene", m_render.scene, "glTF scene (.gltf or .glb)")->type_name("FILE");
    a.add_option("--out", m_render.out, "output image (.exr or .png); default <scene stem>.exr")
        ->type_name("FILE");
    a.add_option("--spp", m_text.spp, "samples per pixel (default 64)")->type_name("N");
    a.add_option("--time", m_text.time, "stop after this many seconds (or at --spp, if first)")
        ->type_name("SECONDS");
    a.add_option("--width", m_text.width, "image width (default 512)")->type_name("W");
    a.add_option("--height", m_text.height, "image height (default: from the camera's aspect)")
        ->type_name("H");
    a.add_option("--camera", m_render.camera, "camera by index or name (default: the first)")
        ->type_name("INDEX|NAME");
    a.add_option("--seed", m_text.seed, "random seed (default 0)")->type_name("S");
    a.add_option("--max-depth", m_text.max_depth, "hard cap on path length (default 64)")
        ->type_name("N");
    a.add_flag("--no-nee", m_text.no_nee, "turn next-event estimation off");
    a.add_option("--background", m_text.background,
                 "constant radiance of rays that escape the scene, one value or R,G,B (default 0); "
                 "it lights the scene but is not light-sampled (no NEE on it)")
        ->type_name("R,G,B");
    a.add_option("--sampling", m_render.sampling, "direction sampling: brdf, skeleton or mis")
        ->type_name("brdf|skeleton|mis");
    a.add_option("--c-skel", m_text.c_skel, "probability of the skeleton lobe (default 0.5)")
        ->type_name("C");
    a.add_option("--skeleton-strength", m_text.strength, "skeleton lobe sharpness (default 2)")
        ->type_name("S");
    a.add_option("--voxels", m_text.voxels, "voxels along the longest axis (default 128)")
        ->type_name("N");
    auto* visibility = a.add_flag(
        "--skeleton-visibility", m_text.skeleton_visibility,
        "leave the skeleton lobe out where its importance point is hidden from the vertex (a "
        "shadow ray per guided vertex; off by default)");
    a.add_flag("--no-skeleton-visibility", m_text.no_skeleton_visibility,
               "keep the skeleton lobe where its importance point is hidden (the default)")
        ->excludes(visibility);
    a.add_option("--device", m_render.device, "auto, cpu, gpu or a device index (default auto)")
        ->type_name("auto|cpu|gpu|INDEX");
    a.add_flag("--list-devices", m_render.list_devices, "list the Vulkan devices and exit");
    a.add_flag("--validate", m_render.validate, "enable the Vulkan validation layers");
    a.add_option("--stats", m_render.stats, "write run statistics as JSON")->type_name("FILE.json");
    a.add_flag("--preview", m_render.preview, "show the image in a window while rendering");
    a.add_option("--preview-frames", m_text.preview_frames, "--preview: close after N frames")
        ->type_name("N");
    a.add_option("--screenshot", m_render.screenshot, "--preview: save the last frame shown")
        ->type_name("FILE.png|FILE.exr");
    // Scripted input for tests: "FRAME:KEY,..." (KEY a key name, or size=WxH); not in --help.
    a.add_option("--preview-keys", m_render.preview_keys)->group("");
    a.add_option("--exposure", m_text.exposure, "PNG exposure in EV (default 0)")->type_name("EV");
    a.add_flag("--quiet", m_render.quiet, "no progress output");
}

void CommandLine::add_skeleton_command() {
    CLI::App* s = m_app.add_subcommand("skeleton", "compute the void's skeleton and export it");
    s->add_option("--scene", m_skeleton.scene, "glTF scene (.gltf or .glb)")
        ->type_name("FILE")
        ->required();
    s->add_option("--voxels", m_skeleton_voxels, "voxels along the longest axis (default 128)")
        ->type_name("N");
    s->add_option("--out", m_skeleton.out_ply, "skeleton graph as PLY")->type_name("SKELETON.ply");
    s->add_option("--void", m_skeleton.void_raw, "void voxels, uint8 raw")->type_name("VOID.raw");
    s->add_option("--complex", m_skeleton.complex_raw, "thin complex, uint8 raw Khalimsky grid")
        ->type_name("COMPLEX.raw");
    s->add_option("--stats", m_skeleton.stats_json, "grid and skeleton statistics as JSON")
        ->type_name("FILE.json");
    m_skeleton_app = s;
}

Options CommandLine::finish_render() const {
    Options o = m_render;
    const RenderText& t = m_text;
    // Scene and output.
    if (o.scene.empty() && !o.list_devices) throw Error("--scene is required (see --help)");
    if (o.out.empty() && !o.scene.empty())
        o.out = std::filesystem::path(o.scene).stem().string() + ".exr";
    if (!o.out.empty()) check_output("--out", o.out, {".exr", ".png"});
    if (!o.stats.empty()) check_output_directory("--stats", o.stats);
    // Samples and time: with --time alone, time is the limit.
    o.spp_given = m_app.count("--spp") > 0;
    o.spp = parse_integer<uint32_t>("--spp", t.spp, 1, kMaxSpp);
    if (!t.time.empty()) {
        double time = parse_real("--time", t.time);
        if (!(time > 0)) throw Error("--time must be > 0 (got " + t.time + ")");
        o.time = time;
        if (!o.spp_given) o.spp = kMaxSpp;
    }
    // Resolution: the height may come later from the camera's aspect ratio.
    o.width = parse_integer<uint32_t>("--width", t.width, 1, kMaxImageSide);
    if (!t.height.empty()) {
        o.height = parse_integer<uint32_t>("--height", t.height, 1, kMaxImageSide);
        check_resolution(o.width, o.height);
    }
    // Transport.
    o.seed = parse_u64("--seed", t.seed);
    o.max_depth = parse_integer<uint32_t>("--max-depth", t.max_depth, 1, kMaxDepthLimit);
    o.nee = !t.no_nee;
    o.background = parse_background(t.background);
    o.skeleton_visibility = t.skeleton_visibility;
    if (o.sampling != "brdf" && o.sampling != "skeleton" && o.sampling != "mis")
        throw Error("--sampling must be brdf, skeleton or mis (got '" + o.sampling + "')");
    o.c_skel = float(parse_real_in("--c-skel", t.c_skel, 0.0, 1.0));
    o.skeleton_strength = float(parse_real_in("--skeleton-strength", t.strength, 0.0, 1e6));
    o.voxels = parse_integer<uint32_t>("--voxels", t.voxels, kMinVoxels, kMaxVoxels);
    // Device and output.
    if (o.device != "auto" && o.device != "cpu" && o.device != "gpu" && !is_index(o.device))
        throw Error("--device must be auto, cpu, gpu or a device index (got '" + o.device + "')");
    if (m_app.count("--camera") && o.camera.empty()) throw Error("--camera: empty name");
    o.exposure = float(parse_real_in("--exposure", t.exposure, -64.0, 64.0));
    o.out_given = m_app.count("--out") > 0;
    finish_preview(o);
    return o;
}

void CommandLine::finish_preview(Options& o) const {
    const char* needs_preview[] = {"--preview-frames", "--screenshot", "--preview-keys"};
    for (const char* option : needs_preview)
        if (m_app.count(option) && !o.preview) throw Error(std::string(option) + " needs --preview");
    if (!m_text.preview_frames.empty())
        o.preview_frames = parse_integer<uint32_t>("--preview-frames", m_text.preview_frames, 1,
                                                   uint32_t(1) << 30);
    if (m_app.count("--screenshot")) check_output("--screenshot", o.screenshot, {".exr", ".png"});
}

SkeletonCommandOptions CommandLine::finish_skeleton() const {
    SkeletonCommandOptions s = m_skeleton;
    s.voxels = parse_integer<uint32_t>("--voxels", m_skeleton_voxels, kMinVoxels, kMaxVoxels);
    if (!s.out_ply.empty()) check_output("--out", s.out_ply, {".ply"});
    if (!s.void_raw.empty()) check_output_directory("--void", s.void_raw);
    if (!s.complex_raw.empty()) check_output_directory("--complex", s.complex_raw);
    if (!s.stats_json.empty()) check_output_directory("--stats", s.stats_json);
    return s;
}

void CommandLine::refuse_render_options_with_subcommand() const {
    for (const CLI::Option* option : m_app.get_options())
        if (option->count() > 0)
            throw Error(option->get_name() + " is a render option; it cannot precede 'skeleton'");
}

ParseResult CommandLine::parse(int argc, const char* const* argv) {
    ParseResult result;
    std::ostringstream out, err;
    // CLI11 syntax errors, help and version.
    try {
        const char* const fallback[] = {"vkskel"};
        if (argc < 1)
            m_app.parse(1, fallback);
        else
            m_app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = m_app.exit(e, out, err);
        result.exit_code = code == 0 ? 0 : kUsageExitCode;
        result.message = code == 0 ? out.str() : err.str();
        return result;
    }
    // vkskel's own checks: ranges, names, extensions.
    try {
        if (m_skeleton_app->parsed()) {
            refuse_render_options_with_subcommand();
            result.skeleton = finish_skeleton();
            result.kind = ParseResult::Kind::skeleton;
        } else {
            result.render = finish_render();
            result.kind = ParseResult::Kind::render;
        }
    } catch (const Error& e) {
        result.exit_code = kUsageExitCode;
        result.message = "vkskel: " + one_line(e.what()) + "\n";
    }
    return result;
}

}  // namespace

ParseResult parse_command_line(int argc, const char* const* argv) {
    CommandLine command_line;
    return command_line.parse(argc, argv);
}

void check_resolution(uint32_t width, uint32_t height) {
    auto side = [](const char* name, uint32_t value) {
        if (value < 1 || value > kMaxImageSide)
            throw Error(std::string(name) + " must be between 1 and " +
                        std::to_string(kMaxImageSide) + " (got " + std::to_string(value) + ")");
    };
    side("--width", width);
    side("--height", height);
    if (uint64_t(width) * height > kMaxImagePixels)
        throw Error("--width x --height must be at most " + std::to_string(kMaxImagePixels) +
                    " pixels (got " + std::to_string(width) + "x" + std::to_string(height) + ")");
}

std::string version_string() {
    return std::string("vkskel ") + VKSKEL_VERSION;
}

}  // namespace vkskel
