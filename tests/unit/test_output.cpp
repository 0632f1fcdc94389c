// Image output: EXR round trips (layers, attributes, channel names in the file itself),
// PNG values through the sRGB curve, and atomic writes that never leave a partial file.
#include <gtest/gtest.h>
#include <unistd.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "host/atomic_file.h"
#include "host/error.h"
#include "host/output_exr.h"
#include "host/output_png.h"

namespace fs = std::filesystem;
using namespace vkskel;

namespace {

// A fresh, empty directory per test, removed afterwards.
class OutputTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::temp_directory_path() /
                ("vkskel-output-" + std::to_string(getpid()) + "-" + info->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override {
        std::error_code ec;
        fs::permissions(m_dir, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(m_dir, ec);
    }
    std::string path(const std::string& name) const { return (m_dir / name).string(); }
    // The names of all entries in the directory (to spot leftover temporaries).
    std::set<std::string> entries() const {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(m_dir)) names.insert(e.path().filename());
        return names;
    }
    fs::path m_dir;
};

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A w×h image whose every value is distinct; layers as asked.
Image make_image(uint32_t w, uint32_t h, bool layers) {
    Image image;
    image.width = w;
    image.height = h;
    size_t n = size_t(w) * h;
    for (size_t i = 0; i < 3 * n; ++i) image.rgb.push_back(float(i) * 0.37f - 1.5f);
    if (layers) {
        for (size_t i = 0; i < 3 * n; ++i) image.albedo.push_back(float(i) / float(3 * n));
        for (size_t i = 0; i < 3 * n; ++i) image.normal.push_back(std::sin(float(i)));
        for (size_t i = 0; i < n; ++i) image.depth.push_back(1e3f + float(i));
    }
    return image;
}

ImageMetadata make_meta() {
    ImageMetadata meta;
    meta.spp = 4096;
    meta.seed = (uint64_t(1) << 63) + 12345;  // does not fit an int attribute
    meta.version = "0.1.0";
    meta.scene = "scenes/cornell-box.gltf";
    meta.sampling = "mis";
    return meta;
}

// The header attributes of an EXR file, parsed by hand (independent of OpenEXR):
// name -> (type name, value bytes).
std::map<std::string, std::pair<std::string, std::string>> exr_attributes(const std::string& file) {
    std::string data = read_all(file);
    std::map<std::string, std::pair<std::string, std::string>> attributes;
    size_t at = 8;  // magic number and version
    auto cstring = [&]() {
        size_t end = data.find('\0', at);
        std::string s = data.substr(at, end - at);
        at = end + 1;
        return s;
    };
    while (at < data.size() && data[at] != '\0') {
        std::string name = cstring();
        std::string type = cstring();
        int32_t size = 0;
        std::memcpy(&size, data.data() + at, 4);
        at += 4;
        attributes[name] = {type, data.substr(at, size_t(size))};
        at += size_t(size);
    }
    return attributes;
}

// The channels of a "chlist" value: name -> pixel type (0 uint, 1 half, 2 float).
std::map<std::string, int> exr_channels(const std::string& chlist) {
    std::map<std::string, int> channels;
    size_t at = 0;
    while (at < chlist.size() && chlist[at] != '\0') {
        size_t end = chlist.find('\0', at);
        std::string name = chlist.substr(at, end - at);
        int32_t type = 0;
        std::memcpy(&type, chlist.data() + end + 1, 4);
        channels[name] = type;
        at = end + 1 + 16;
    }
    return channels;
}

}  // namespace

// RGB only: values and size survive exactly, absent layers stay absent.
TEST_F(OutputTest, ExrRoundTripRgbOnly) {
    Image image = make_image(5, 3, false);
    write_exr(path("a.exr"), image, make_meta());
    ImageMetadata meta;
    Image back = read_exr(path("a.exr"), &meta);
    EXPECT_EQ(back.width, 5u);
    EXPECT_EQ(back.height, 3u);
    EXPECT_EQ(back.rgb, image.rgb);
    EXPECT_TRUE(back.albedo.empty());
    EXPECT_TRUE(back.normal.empty());
    EXPECT_TRUE(back.depth.empty());
    EXPECT_EQ(entries(), std::set<std::string>{"a.exr"});
}

// All layers and all attributes survive exactly, rows top to bottom.
TEST_F(OutputTest, ExrRoundTripLayersAndAttributes) {
    Image image = make_image(7, 4, true);
    image.rgb[0] = std::numeric_limits<float>::infinity();
    image.rgb[1] = 1e-30f;
    write_exr(path("b.exr"), image, make_meta());
    ImageMetadata meta;
    Image back = read_exr(path("b.exr"), &meta);
    EXPECT_EQ(back.rgb, image.rgb);
    EXPECT_EQ(back.albedo, image.albedo);
    EXPECT_EQ(back.normal, image.normal);
    EXPECT_EQ(back.depth, image.depth);
    ImageMetadata expected = make_meta();
    EXPECT_EQ(meta.spp, expected.spp);
    EXPECT_EQ(meta.seed, expected.seed);
    EXPECT_EQ(meta.version, expected.version);
    EXPECT_EQ(meta.scene, expected.scene);
    EXPECT_EQ(meta.sampling, expected.sampling);
}

// The file itself carries the DESIGN.md §3 channel names (float32) and attribute types.
TEST_F(OutputTest, ExrFileHasContractChannelsAndAttributes) {
    write_exr(path("c.exr"), make_image(2, 2, true), make_meta());
    auto attributes = exr_attributes(path("c.exr"));
    ASSERT_EQ(attributes.count("channels"), 1u);
    std::map<std::string, int> expected;
    for (const char* name : {"R", "G", "B", "albedo.R", "albedo.G", "albedo.B", "normal.X",
                             "normal.Y", "normal.Z", "depth.Z"})
        expected[name] = 2;
    EXPECT_EQ(exr_channels(attributes["channels"].second), expected);
    EXPECT_EQ(attributes["vkskel.spp"].first, "int");
    int32_t spp = 0;
    std::memcpy(&spp, attributes["vkskel.spp"].second.data(), 4);
    EXPECT_EQ(spp, 4096);
    EXPECT_EQ(attributes["vkskel.seed"],
              std::make_pair(std::string("string"), std::string("9223372036854788153")));
    EXPECT_EQ(attributes["vkskel.version"].second, "0.1.0");
    EXPECT_EQ(attributes["vkskel.scene"].second, "scenes/cornell-box.gltf");
    EXPECT_EQ(attributes["vkskel.sampling"].second, "mis");
}

// A layer of the wrong size is refused and nothing is written.
TEST_F(OutputTest, ExrRefusesInconsistentImage) {
    Image image = make_image(3, 3, true);
    image.depth.pop_back();
    EXPECT_THROW(write_exr(path("d.exr"), image, make_meta()), Error);
    EXPECT_TRUE(entries().empty());
}

// Reading a missing or malformed file is a one-line vkskel::Error.
TEST_F(OutputTest, ReadExrRefusesBadFiles) {
    EXPECT_THROW(read_exr(path("missing.exr")), Error);
    std::ofstream(path("junk.exr")) << "not an exr\nat all";
    try {
        read_exr(path("junk.exr"));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
}

// Known linear inputs -> 8-bit values of the piecewise sRGB curve (not gamma 2.2).
TEST(Srgb, KnownValues) {
    EXPECT_EQ(encode_srgb8(0.0f, 0), 0);
    EXPECT_EQ(encode_srgb8(0.002f, 0), 7);  // linear segment: 12.92 x (gamma 2.2 gives 15)
    EXPECT_EQ(encode_srgb8(0.18f, 0), 118);
    EXPECT_EQ(encode_srgb8(0.5f, 0), 188);  // gamma 2.2 gives 186
    EXPECT_EQ(encode_srgb8(1.0f, 0), 255);
    EXPECT_EQ(encode_srgb8(4.0f, 0), 255);
    EXPECT_EQ(encode_srgb8(-1.0f, 0), 0);
    EXPECT_EQ(encode_srgb8(std::nanf(""), 0), 0);
    EXPECT_EQ(encode_srgb8(0.25f, 1.0f), 188);  // +1 EV doubles
    EXPECT_EQ(encode_srgb8(1.0f, -1.0f), 188);
    EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5f);  // the two pieces meet
}

// The PNG file holds those values, in row order, 3 channels.
TEST_F(OutputTest, PngValuesThroughTheSrgbCurve) {
    Image image;
    image.width = 3;
    image.height = 2;
    image.rgb = {0.0f,  0.002f, 0.18f, 0.5f, 1.0f, 4.0f, -1.0f, 0.25f, 0.5f,
                 0.18f, 0.18f,  0.18f, 1.0f, 0.0f, 0.0f, 0.0f,  0.0f,  1.0f};
    write_png(path("a.png"), image, 0.0f);
    int w = 0, h = 0, n = 0;
    unsigned char* pixels = stbi_load(path("a.png").c_str(), &w, &h, &n, 0);
    ASSERT_NE(pixels, nullptr);
    std::vector<int> got(pixels, pixels + w * h * n);
    stbi_image_free(pixels);
    EXPECT_EQ(w, 3);
    EXPECT_EQ(h, 2);
    EXPECT_EQ(n, 3);
    std::vector<int> expected = {0,   7,   118, 188, 255, 255, 0, 137, 188,
                                 118, 118, 118, 255, 0,   0,   0, 0,   255};
    EXPECT_EQ(got, expected);
}

// write_image picks the format by extension and refuses others with one line.
TEST_F(OutputTest, WriteImageByExtension) {
    Image image = make_image(2, 2, false);
    write_image(path("x.EXR"), image, make_meta(), 0.0f);
    write_image(path("x.png"), image, make_meta(), 0.0f);
    EXPECT_EQ(read_all(path("x.EXR")).substr(0, 4), std::string("\x76\x2f\x31\x01", 4));
    EXPECT_EQ(read_all(path("x.png")).substr(1, 3), "PNG");
    EXPECT_THROW(write_image(path("x.tif"), image, make_meta(), 0.0f), Error);
    EXPECT_EQ(entries(), (std::set<std::string>{"x.EXR", "x.png"}));
}

// A writer that throws leaves neither a target nor a temporary, and an old target intact.
TEST_F(OutputTest, AtomicWriteLeavesNoPartialFile) {
    auto failing = [](const std::string& temp) {
        std::ofstream(temp) << "half";
        throw std::runtime_error("writer failed");
    };
    EXPECT_THROW(write_file_atomically(path("new.txt"), failing), std::runtime_error);
    EXPECT_TRUE(entries().empty());
    write_text_atomically(path("old.txt"), "complete");
    EXPECT_THROW(write_file_atomically(path("old.txt"), failing), std::runtime_error);
    EXPECT_EQ(read_all(path("old.txt")), "complete");
    EXPECT_EQ(entries(), std::set<std::string>{"old.txt"});
}

// The content appears under the target name only, complete.
TEST_F(OutputTest, AtomicWriteReplacesTarget) {
    write_text_atomically(path("t.json"), "first");
    write_text_atomically(path("t.json"), "second, longer");
    EXPECT_EQ(read_all(path("t.json")), "second, longer");
    EXPECT_EQ(entries(), std::set<std::string>{"t.json"});
}

// A missing directory, a failing rename (target is a directory) or an unwritable directory
// is a vkskel::Error, and no temporary is left behind.
TEST_F(OutputTest, AtomicWriteFailuresThrowError) {
    EXPECT_THROW(write_text_atomically(path("no/such/dir/x.txt"), "x"), Error);
    fs::create_directory(path("occupied"));
    EXPECT_THROW(write_text_atomically(path("occupied"), "x"), Error);
    EXPECT_EQ(entries(), std::set<std::string>{"occupied"});
    EXPECT_THROW(write_exr(path("occupied"), make_image(2, 2, false), make_meta()), Error);
    EXPECT_THROW(write_png(path("occupied"), make_image(2, 2, false), 0.0f), Error);
    EXPECT_EQ(entries(), std::set<std::string>{"occupied"});
    // Read-only directory (root ignores permissions, so only when not root).
    if (geteuid() != 0) {
        fs::create_directory(path("ro"));
        fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
        EXPECT_THROW(write_text_atomically(path("ro/x.txt"), "x"), Error);
    }
}
