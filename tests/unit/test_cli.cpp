// The command line: defaults, every range check, the skeleton subcommand, --help/--version.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "host/cli.h"
#include "host/error.h"

using namespace vkskel;

namespace {

// Parses {"vkskel", args...}.
ParseResult parse(std::initializer_list<std::string> args) {
    std::vector<std::string> words{"vkskel"};
    words.insert(words.end(), args);
    std::vector<const char*> argv;
    for (const std::string& w : words) argv.push_back(w.c_str());
    return parse_command_line(int(argv.size()), argv.data());
}

// A render of scene.gltf with extra arguments.
ParseResult render(std::initializer_list<std::string> extra) {
    std::vector<std::string> args{"--scene", "scene.gltf"};
    args.insert(args.end(), extra);
    std::vector<const char*> argv{"vkskel"};
    for (const std::string& w : args) argv.push_back(w.c_str());
    return parse_command_line(int(argv.size()), argv.data());
}

// The result is a refusal: non-zero, one line "vkskel: ..." that mentions what.
void expect_refused(const ParseResult& r, const std::string& what) {
    EXPECT_EQ(r.kind, ParseResult::Kind::exit);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_EQ(r.message.rfind("vkskel: ", 0), 0u) << r.message;
    EXPECT_EQ(std::count(r.message.begin(), r.message.end(), '\n'), 1) << r.message;
    EXPECT_EQ(r.message.back(), '\n');
    EXPECT_NE(r.message.find(what), std::string::npos) << r.message;
}

}  // namespace

// Defaults of DESIGN.md §3.
TEST(Cli, Defaults) {
    ParseResult r = parse({"--scene", "some/dir/room.glb"});
    ASSERT_EQ(r.kind, ParseResult::Kind::render) << r.message;
    const Options& o = r.render;
    EXPECT_EQ(o.scene, "some/dir/room.glb");
    EXPECT_EQ(o.out, "room.exr");
    EXPECT_EQ(o.spp, 64u);
    EXPECT_FALSE(o.spp_given);
    EXPECT_FALSE(o.time.has_value());
    EXPECT_EQ(o.width, 512u);
    EXPECT_EQ(o.height, 0u);
    EXPECT_EQ(o.camera, "");
    EXPECT_EQ(o.seed, 0u);
    EXPECT_EQ(o.max_depth, 64u);
    EXPECT_TRUE(o.nee);
    EXPECT_EQ(o.background, (std::array<float, 3>{0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(o.sampling, "mis");
    EXPECT_FLOAT_EQ(o.c_skel, 0.5f);
    EXPECT_FLOAT_EQ(o.skeleton_strength, 2.0f);
    EXPECT_EQ(o.voxels, 128u);
    EXPECT_EQ(o.device, "auto");
    EXPECT_FALSE(o.list_devices);
    EXPECT_FALSE(o.validate);
    EXPECT_EQ(o.stats, "");
    EXPECT_FALSE(o.preview);
    EXPECT_FLOAT_EQ(o.exposure, 0.0f);
    EXPECT_FALSE(o.quiet);
}

// Every option, set.
TEST(Cli, EveryOption) {
    ParseResult r = render({"--out",       "x.PNG",
                            "--spp",       "16",
                            "--time",      "2.5",
                            "--width",     "320",
                            "--height",    "200",
                            "--camera",    "Top",
                            "--seed",      "18446744073709551615",
                            "--max-depth", "7",
                            "--no-nee",    "--sampling",
                            "skeleton",    "--c-skel",
                            "0.25",        "--skeleton-strength",
                            "3.5",         "--voxels",
                            "256",         "--device",
                            "1",           "--validate",
                            "--stats",     "s.json",
                            "--preview",   "--exposure=-1.5",
                            "--quiet"});
    ASSERT_EQ(r.kind, ParseResult::Kind::render) << r.message;
    const Options& o = r.render;
    EXPECT_EQ(o.out, "x.PNG");
    EXPECT_EQ(o.spp, 16u);
    EXPECT_TRUE(o.spp_given);
    EXPECT_DOUBLE_EQ(o.time.value_or(0), 2.5);
    EXPECT_EQ(o.width, 320u);
    EXPECT_EQ(o.height, 200u);
    EXPECT_EQ(o.camera, "Top");
    EXPECT_EQ(o.seed, 18446744073709551615ull);
    EXPECT_EQ(o.max_depth, 7u);
    EXPECT_FALSE(o.nee);
    EXPECT_EQ(o.sampling, "skeleton");
    EXPECT_FLOAT_EQ(o.c_skel, 0.25f);
    EXPECT_FLOAT_EQ(o.skeleton_strength, 3.5f);
    EXPECT_EQ(o.voxels, 256u);
    EXPECT_EQ(o.device, "1");
    EXPECT_TRUE(o.validate);
    EXPECT_EQ(o.stats, "s.json");
    EXPECT_TRUE(o.preview);
    EXPECT_FLOAT_EQ(o.exposure, -1.5f);
    EXPECT_TRUE(o.quiet);
}

// --time alone: time is the limit (spp at its maximum); with --spp both apply.
TEST(Cli, TimeAndSpp) {
    ParseResult alone = render({"--time", "10"});
    ASSERT_EQ(alone.kind, ParseResult::Kind::render) << alone.message;
    EXPECT_EQ(alone.render.spp, kMaxSpp);
    EXPECT_FALSE(alone.render.spp_given);
    ParseResult both = render({"--time", "10", "--spp", "8"});
    EXPECT_EQ(both.render.spp, 8u);
    EXPECT_DOUBLE_EQ(both.render.time.value_or(0), 10.0);
}

// The preview's options: frames, screenshot, scripted keys; each needs --preview.
TEST(Cli, PreviewOptions) {
    ParseResult r = render({"--preview", "--preview-frames", "12", "--screenshot", "shot.png",
                            "--preview-keys", "0:n,3:size=96x64"});
    ASSERT_EQ(r.kind, ParseResult::Kind::render) << r.message;
    EXPECT_EQ(r.render.preview_frames, 12u);
    EXPECT_EQ(r.render.screenshot, "shot.png");
    EXPECT_EQ(r.render.preview_keys, "0:n,3:size=96x64");
    EXPECT_FALSE(r.render.out_given);
    EXPECT_TRUE(render({"--out", "x.exr"}).render.out_given);
    ParseResult defaults = render({"--preview"});
    EXPECT_EQ(defaults.render.preview_frames, 0u);
    EXPECT_EQ(defaults.render.screenshot, "");
    EXPECT_TRUE(render({"--preview", "--screenshot", "s.EXR"}).kind == ParseResult::Kind::render);
}

TEST(Cli, PreviewOptionRefusals) {
    expect_refused(render({"--preview-frames", "3"}), "--preview-frames needs --preview");
    expect_refused(render({"--screenshot", "s.png"}), "--screenshot needs --preview");
    expect_refused(render({"--preview-keys", "0:n"}), "--preview-keys needs --preview");
    expect_refused(render({"--preview", "--preview-frames", "0"}), "--preview-frames");
    expect_refused(render({"--preview", "--preview-frames", "x"}), "--preview-frames");
    expect_refused(render({"--preview", "--screenshot", "s.jpg"}), "--screenshot");
    expect_refused(render({"--preview", "--screenshot", "/no/such/dir/s.png"}), "does not exist");
    ParseResult help = parse({"--help"});
    EXPECT_NE(help.message.find("--preview-frames"), std::string::npos);
    EXPECT_NE(help.message.find("--screenshot"), std::string::npos);
    EXPECT_EQ(help.message.find("--preview-keys"), std::string::npos) << "a test hook, not in --help";
}

// Boundary values that are allowed.
TEST(Cli, LimitsAccepted) {
    for (auto args : {std::initializer_list<std::string>{"--width", "1", "--height", "1"},
                      {"--width", "16384", "--height", "4096"},
                      {"--width", "8192", "--height", "8192"},
                      {"--spp", "1"},
                      {"--spp", "1048576"},
                      {"--max-depth", "1"},
                      {"--max-depth", "1024"},
                      {"--voxels", "8"},
                      {"--voxels", "1024"},
                      {"--c-skel", "0"},
                      {"--c-skel", "1"},
                      {"--device", "gpu"},
                      {"--device", "cpu"},
                      {"--sampling", "brdf"}}) {
        ParseResult r = render(args);
        EXPECT_EQ(r.kind, ParseResult::Kind::render) << r.message;
    }
}

// Each range check, one line naming the option.
TEST(Cli, RangeChecks) {
    struct Case {
        std::initializer_list<std::string> args;
        std::string what;
    };
    const Case cases[] = {
        {{"--width", "0"}, "--width"},
        {{"--width", "16385"}, "--width"},
        {{"--width", "-3"}, "--width"},
        {{"--width", "abc"}, "--width"},
        {{"--width", "99999999999999999999999"}, "--width"},
        {{"--height", "0"}, "--height"},
        {{"--height", "16385"}, "--height"},
        {{"--width", "16384", "--height", "8192"}, "pixels"},
        {{"--spp", "0"}, "--spp"},
        {{"--spp", "1048577"}, "--spp"},
        {{"--spp", "1.5"}, "--spp"},
        {{"--time", "0"}, "--time"},
        {{"--time", "-1"}, "--time"},
        {{"--time", "nan"}, "--time"},
        {{"--time", "inf"}, "--time"},
        {{"--max-depth", "0"}, "--max-depth"},
        {{"--max-depth", "1025"}, "--max-depth"},
        {{"--voxels", "7"}, "--voxels"},
        {{"--voxels", "1025"}, "--voxels"},
        {{"--c-skel", "-0.1"}, "--c-skel"},
        {{"--c-skel", "1.01"}, "--c-skel"},
        {{"--skeleton-strength", "-1"}, "--skeleton-strength"},
        {{"--exposure", "nan"}, "--exposure"},
        {{"--seed", "-1"}, "--seed"},
        {{"--seed", "18446744073709551616"}, "--seed"},
        {{"--sampling", "bdpt"}, "--sampling"},
        {{"--device", "fastest"}, "--device"},
        {{"--out", "x.jpg"}, "--out"},
        {{"--out", "x"}, "--out"},
        {{"--out", "/no/such/dir/x.exr"}, "does not exist"},
        {{"--stats", "/no/such/dir/s.json"}, "does not exist"},
        {{"--camera", ""}, "--camera"},
        {{"--bogus"}, "--bogus"},
        {{"--spp"}, "--spp"},
        {{"--spp", "4", "--spp", "8"}, "--spp"},
        {{"stray"}, "stray"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(*(c.args.begin()) + " " + (c.args.size() > 1 ? *(c.args.begin() + 1) : ""));
        expect_refused(render(c.args), c.what);
    }
}

// No --scene: refused, unless only listing devices.
TEST(Cli, SceneRequiredUnlessListingDevices) {
    expect_refused(parse({}), "--scene");
    expect_refused(parse({"--spp", "4"}), "--scene");
    ParseResult r = parse({"--list-devices"});
    ASSERT_EQ(r.kind, ParseResult::Kind::render) << r.message;
    EXPECT_TRUE(r.render.list_devices);
    EXPECT_EQ(r.render.out, "");
}

// A resolution that only becomes known from the camera is checked by the same rule.
TEST(Cli, CheckResolution) {
    EXPECT_NO_THROW(check_resolution(512, 384));
    EXPECT_NO_THROW(check_resolution(8192, 8192));
    EXPECT_THROW(check_resolution(16384, 4097), Error);
    EXPECT_THROW(check_resolution(512, 0), Error);
    EXPECT_THROW(check_resolution(0, 512), Error);
    EXPECT_THROW(check_resolution(512, 16385), Error);
}

// `vkskel skeleton`: every option, and its defaults.
TEST(Cli, SkeletonSubcommand) {
    ParseResult r = parse({"skeleton", "--scene", "s.gltf", "--voxels", "64", "--out", "k.ply",
                           "--void", "v.raw", "--complex", "c.raw", "--stats", "k.json"});
    ASSERT_EQ(r.kind, ParseResult::Kind::skeleton) << r.message;
    EXPECT_EQ(r.skeleton.scene, "s.gltf");
    EXPECT_EQ(r.skeleton.voxels, 64u);
    EXPECT_EQ(r.skeleton.out_ply, "k.ply");
    EXPECT_EQ(r.skeleton.void_raw, "v.raw");
    EXPECT_EQ(r.skeleton.complex_raw, "c.raw");
    EXPECT_EQ(r.skeleton.stats_json, "k.json");
    ParseResult d = parse({"skeleton", "--scene", "s.gltf"});
    ASSERT_EQ(d.kind, ParseResult::Kind::skeleton) << d.message;
    EXPECT_EQ(d.skeleton.voxels, 128u);
    EXPECT_EQ(d.skeleton.out_ply, "");
    EXPECT_EQ(d.skeleton.void_raw, "");
    EXPECT_EQ(d.skeleton.complex_raw, "");
    EXPECT_EQ(d.skeleton.stats_json, "");
}

// `vkskel skeleton` refusals: no scene, voxels out of range, wrong extension, render options.
TEST(Cli, SkeletonSubcommandRefusals) {
    expect_refused(parse({"skeleton"}), "--scene");
    expect_refused(parse({"skeleton", "--scene", "s.gltf", "--voxels", "7"}), "--voxels");
    expect_refused(parse({"skeleton", "--scene", "s.gltf", "--voxels", "2000"}), "--voxels");
    expect_refused(parse({"skeleton", "--scene", "s.gltf", "--out", "k.obj"}), "--out");
    expect_refused(parse({"skeleton", "--scene", "s.gltf", "--void", "/no/such/v.raw"}), "--void");
    expect_refused(parse({"skeleton", "--scene", "s.gltf", "--spp", "4"}), "--spp");
    expect_refused(parse({"--spp", "4", "skeleton", "--scene", "s.gltf"}), "--spp");
}

// --help: the usage on stdout (exit 0) with every option; the subcommand has its own.
TEST(Cli, Help) {
    ParseResult r = parse({"--help"});
    EXPECT_EQ(r.kind, ParseResult::Kind::exit);
    EXPECT_EQ(r.exit_code, 0);
    for (const char* option : {"--scene",
                               "--out",
                               "--spp",
                               "--time",
                               "--width",
                               "--height",
                               "--camera",
                               "--seed",
                               "--max-depth",
                               "--no-nee",
                               "--background",
                               "--sampling",
                               "--c-skel",
                               "--skeleton-strength",
                               "--voxels",
                               "--device",
                               "--list-devices",
                               "--validate",
                               "--stats",
                               "--preview",
                               "--exposure",
                               "--quiet",
                               "--version",
                               "--help",
                               "skeleton"})
        EXPECT_NE(r.message.find(option), std::string::npos) << option;
    ParseResult s = parse({"skeleton", "--help"});
    EXPECT_EQ(s.exit_code, 0);
    EXPECT_NE(s.message.find("--complex"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find("--void"), std::string::npos) << s.message;
}

// --background: one value for every channel or R,G,B; finite and >= 0; --help says it is not
// light-sampled.
TEST(Cli, Background) {
    EXPECT_EQ(render({"--background", "2.5"}).render.background,
              (std::array<float, 3>{2.5f, 2.5f, 2.5f}));
    EXPECT_EQ(render({"--background", "0.1,0.2,3"}).render.background,
              (std::array<float, 3>{0.1f, 0.2f, 3.0f}));
    EXPECT_EQ(render({"--background=0,0,0"}).render.background,
              (std::array<float, 3>{0.0f, 0.0f, 0.0f}));
    expect_refused(render({"--background", "1,2"}), "--background");
    expect_refused(render({"--background", "1,2,3,4"}), "--background");
    expect_refused(render({"--background", "-1"}), "--background");
    expect_refused(render({"--background", "1,x,1"}), "--background");
    expect_refused(render({"--background", "inf"}), "--background");
    expect_refused(render({"--background", "1,,1"}), "--background");
    std::string help = parse({"--help"}).message;
    EXPECT_NE(help.find("no NEE"), std::string::npos) << help;
}

// --version: one line on stdout, exit 0.
TEST(Cli, Version) {
    ParseResult r = parse({"--version"});
    EXPECT_EQ(r.kind, ParseResult::Kind::exit);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.message, version_string() + "\n");
    EXPECT_EQ(version_string().rfind("vkskel ", 0), 0u);
    EXPECT_NE(version_string(), "vkskel unknown");
}

namespace vkskel {
namespace {

// The skeleton's visibility fallback is off by default (measured: it costs up to a fifth of the
// render time and reduces no error), on with its flag; --no-skeleton-visibility says the default.
TEST(Cli, SkeletonVisibilityFlag) {
    const char* plain[] = {"vkskel", "--scene", "x.gltf"};
    const char* on[] = {"vkskel", "--scene", "x.gltf", "--skeleton-visibility"};
    const char* off[] = {"vkskel", "--scene", "x.gltf", "--no-skeleton-visibility"};
    const char* both[] = {"vkskel", "--scene", "x.gltf", "--skeleton-visibility",
                          "--no-skeleton-visibility"};
    EXPECT_FALSE(parse_command_line(3, plain).render.skeleton_visibility);
    EXPECT_TRUE(parse_command_line(4, on).render.skeleton_visibility);
    EXPECT_FALSE(parse_command_line(4, off).render.skeleton_visibility);
    EXPECT_NE(parse_command_line(5, both).exit_code, 0);
}

}  // namespace
}  // namespace vkskel
