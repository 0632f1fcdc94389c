#pragma once
// The command line of DESIGN.md §3: `vkskel [render options]` and `vkskel skeleton [options]`,
// parsed with CLI11 and checked for ranges. Nothing here touches the scene or the device.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace vkskel {

// Limits that the command line enforces (DESIGN.md §3, issue 2 "Bad input").
inline constexpr uint32_t kMaxImageSide = 16384;
inline constexpr uint64_t kMaxImagePixels = uint64_t(1) << 26;
inline constexpr uint32_t kMaxSpp = uint32_t(1) << 20;
inline constexpr uint32_t kMaxDepthLimit = 1024;
inline constexpr uint32_t kMinVoxels = 8;
inline constexpr uint32_t kMaxVoxels = 1024;

// Options of a render (the default command).
struct Options {
    std::string scene;               // --scene (required unless --list-devices)
    std::string out;                 // --out; default <scene stem>.exr in the current directory
    bool out_given = false;          // --out was on the command line
    uint32_t spp = 64;               // --spp; kMaxSpp when only --time is given
    bool spp_given = false;          // --spp was on the command line
    std::optional<double> time;      // --time SECONDS: stop at whichever of spp/time comes first
    uint32_t width = 512;            // --width
    uint32_t height = 0;             // --height; 0 = from the camera's aspect ratio
    std::string camera;              // --camera INDEX|NAME; empty = the first camera
    uint64_t seed = 0;               // --seed
    uint32_t max_depth = 64;         // --max-depth: a hard cap only; Russian roulette ends paths
    bool nee = true;                 // off with --no-nee
    std::array<float, 3> background{};  // --background R,G,B: radiance of escaped rays
    // --skeleton-visibility: a shadow ray to imp_n before the lobe is used (off by default).
    bool skeleton_visibility = false;
    std::string sampling = "mis";    // --sampling brdf|skeleton|mis
    float c_skel = 0.5f;             // --c-skel: probability of the skeleton lobe
    float skeleton_strength = 2.0f;  // --skeleton-strength
    uint32_t voxels = 128;           // --voxels along the scene's longest axis
    std::string device = "auto";     // --device auto|cpu|gpu|INDEX
    bool list_devices = false;       // --list-devices
    bool validate = false;           // --validate: Vulkan validation layers
    std::string stats;               // --stats FILE.json; empty = none
    bool preview = false;            // --preview
    uint32_t preview_frames = 0;     // --preview-frames N: close after N frames; 0 = never
    std::string screenshot;          // --screenshot FILE.png|.exr: the last frame shown, at close
    std::string preview_keys;        // --preview-keys (hidden): scripted input, "FRAME:KEY,..."
    float exposure = 0.0f;           // --exposure EV (PNG only)
    bool quiet = false;              // --quiet
};

// Options of `vkskel skeleton`; strings are empty when not given.
struct SkeletonCommandOptions {
    std::string scene;
    uint32_t voxels = 128;
    std::string out_ply;      // --out SKELETON.ply
    std::string void_raw;     // --void VOID.raw
    std::string complex_raw;  // --complex COMPLEX.raw
    std::string stats_json;   // --stats FILE.json
};

struct ParseResult {
    enum class Kind { render, skeleton, exit };
    Kind kind = Kind::exit;
    Options render;                   // kind == render
    SkeletonCommandOptions skeleton;  // kind == skeleton
    int exit_code = 0;                // kind == exit
    // kind == exit: the text to print as it is (it ends in a newline): help or version for
    // stdout when exit_code is 0, otherwise one line "vkskel: ..." for stderr.
    std::string message;
};

// Parses argv; never throws for bad input and never prints.
ParseResult parse_command_line(int argc, const char* const* argv);

// Throws vkskel::Error unless 1 <= width, height <= kMaxImageSide and width·height <=
// kMaxImagePixels; main calls it again once the height follows from the camera's aspect.
void check_resolution(uint32_t width, uint32_t height);

// The program's version string.
std::string version_string();

}  // namespace vkskel
