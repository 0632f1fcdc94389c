#pragma once
// Builds glTF documents in memory for the loader's unit tests (JSON with a data: URI buffer, or
// GLB), writes them to temporary folders, and checks errors and warnings.
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "host/scene_gltf.h"

namespace vkskel::gltf_test {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;

// ---- Documents, files, warnings and errors ----------------------------------------------------

// A fresh directory per test, removed afterwards.
class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        m_path = fs::temp_directory_path() /
                 ("vkskel_scene_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
        fs::create_directories(m_path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    // Writes `bytes` to `name` and returns the full path.
    std::string write(const std::string& name, const std::string& bytes) const {
        const fs::path path = m_path / name;
        std::ofstream(path, std::ios::binary) << bytes;
        return path.string();
    }
    std::string path(const std::string& name) const { return (m_path / name).string(); }

private:
    fs::path m_path;
};

// Standard base64, for data: URIs.
inline std::string base64(const std::string& bytes) {
    static const char* const table =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 |
                           uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        out += std::string{table[v >> 18], table[(v >> 12) & 63], '=', '='};
    } else if (i + 2 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += std::string{table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], '='};
    }
    return out;
}

// Little-endian uint32 as 4 bytes.
inline std::string u32(uint32_t v) {
    std::string out(4, '\0');
    for (int i = 0; i < 4; ++i) out[size_t(i)] = char((v >> (8 * i)) & 0xFF);
    return out;
}

// Builds a glTF document and its single binary buffer.
class Gltf {
public:
    Gltf() : m_doc({{"asset", {{"version", "2.0"}}}}) {}

    json& doc() { return m_doc; }
    std::string& bin() { return m_bin; }

    // Appends `value` to the array `key` and returns its index.
    int push(const std::string& key, json value) {
        m_doc[key].push_back(std::move(value));
        return int(m_doc[key].size()) - 1;
    }

    // Appends raw bytes (4-byte aligned) as a bufferView.
    int view(const void* data, size_t size, int stride = 0) {
        while (m_bin.size() % 4) m_bin.push_back('\0');
        json v = {{"buffer", 0}, {"byteOffset", m_bin.size()}, {"byteLength", size}};
        if (stride) v["byteStride"] = stride;
        m_bin.append(static_cast<const char*>(data), size);
        return push("bufferViews", v);
    }

    int accessor(int view, int component, size_t count, const std::string& type, size_t offset = 0,
                 bool normalized = false) {
        json a = {{"bufferView", view},
                  {"componentType", component},
                  {"count", count},
                  {"type", type},
                  {"byteOffset", offset}};
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }

    int vec3s(const std::vector<glm::vec3>& v) {
        return accessor(view(v.data(), v.size() * 12), kFloat, v.size(), "VEC3");
    }
    int vec2s(const std::vector<glm::vec2>& v) {
        return accessor(view(v.data(), v.size() * 8), kFloat, v.size(), "VEC2");
    }
    int indices(const std::vector<uint16_t>& v) {
        return accessor(view(v.data(), v.size() * 2), kUnsignedShort, v.size(), "SCALAR");
    }

    // A mesh with one primitive over `attributes`.
    int mesh(json attributes, int indices = -1, int material = -1, int mode = -1) {
        json p = {{"attributes", attributes}};
        if (indices >= 0) p["indices"] = indices;
        if (material >= 0) p["material"] = material;
        if (mode >= 0) p["mode"] = mode;
        return push("meshes", {{"primitives", {p}}});
    }

    int node(json n) { return push("nodes", std::move(n)); }
    void scene(std::vector<int> roots) { push("scenes", {{"nodes", roots}}); }

    // The .gltf text, the buffer as a data: URI.
    std::string text() const {
        json d = m_doc;
        if (!m_bin.empty())
            d["buffers"] = {{{"byteLength", m_bin.size()},
                             {"uri", "data:application/octet-stream;base64," + base64(m_bin)}}};
        return d.dump();
    }

    // The .glb bytes: header, JSON chunk, BIN chunk.
    std::string glb() const {
        json d = m_doc;
        if (!m_bin.empty()) d["buffers"] = {{{"byteLength", m_bin.size()}}};
        std::string text = d.dump();
        while (text.size() % 4) text += ' ';
        std::string bin = m_bin;
        while (bin.size() % 4) bin += '\0';
        std::string body = u32(uint32_t(text.size())) + u32(0x4E4F534A) + text;
        if (!bin.empty()) body += u32(uint32_t(bin.size())) + u32(0x004E4942) + bin;
        return "glTF" + u32(2) + u32(uint32_t(12 + body.size())) + body;
    }

private:
    json m_doc;
    std::string m_bin;
};

// The unit right triangle in z = 0, counter-clockwise seen from +Z.
inline const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

// A glowing material so that a scene loads without the "no emitter" warning.
inline int emissive_material(Gltf& g) {
    return g.push("materials", {{"name", "glow"}, {"emissiveFactor", {1, 1, 1}}});
}

// One emissive triangle on one node (extra node properties merged in).
inline Gltf lit_triangle(json node_extra = json::object()) {
    Gltf g;
    const int material = emissive_material(g);
    const int mesh = g.mesh({{"POSITION", g.vec3s(kTriangle)}}, -1, material);
    json node = {{"mesh", mesh}};
    node.update(node_extra);
    g.scene({g.node(node)});
    return g;
}

// Collects warnings instead of printing them.
struct Warnings {
    std::vector<std::string> lines;
    LoadOptions options() {
        LoadOptions o;
        o.warn = [this](const std::string& line) { lines.push_back(line); };
        return o;
    }
    size_t count(const std::string& needle) const {
        size_t n = 0;
        for (const auto& line : lines) n += line.find(needle) != std::string::npos;
        return n;
    }
};

// Loads and expects an Error whose message is one line naming the file and `needle`.
inline std::string expect_error(const std::string& path, const std::string& needle,
                                LoadOptions options = Warnings().options()) {
    try {
        load_scene(path, options);
        ADD_FAILURE() << "no error for " << path << " (expected '" << needle << "')";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.find_first_of("\r\n"), std::string::npos) << message;
        EXPECT_EQ(message.rfind(path, 0), 0u) << message;
        EXPECT_NE(message.find(needle), std::string::npos)
            << "'" << needle << "' not in: " << message;
        return message;
    }
    return {};
}

// Writes the document as .gltf and expects the error.
inline void expect_gltf_error(const Gltf& g, const std::string& needle, LoadOptions options = {}) {
    TempDir dir;
    if (!options.warn) options.warn = [](const std::string&) {};
    expect_error(dir.write("bad.gltf", g.text()), needle, options);
}

// Writes and loads a document, with warnings collected.
inline Scene load_text(const std::string& text, Warnings& warnings,
                       const std::string& name = "s.gltf") {
    TempDir dir;
    return load_scene(dir.write(name, text), warnings.options());
}

inline Scene load(const Gltf& g, Warnings& warnings) {
    return load_text(g.text(), warnings);
}

inline void expect_near(glm::vec3 a, glm::vec3 b, float tolerance = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, tolerance) << "x";
    EXPECT_NEAR(a.y, b.y, tolerance) << "y";
    EXPECT_NEAR(a.z, b.z, tolerance) << "z";
}

// The geometric normal of triangle t as stored (counter-clockwise = front).
inline glm::vec3 winding_normal(const Scene& s, size_t t) {
    const glm::vec3 a = s.positions[3 * t], b = s.positions[3 * t + 1], c = s.positions[3 * t + 2];
    return glm::normalize(glm::cross(b - a, c - a));
}

// Vectors of the soup stay in step.
inline void expect_consistent(const Scene& s) {
    EXPECT_EQ(s.positions.size(), 3 * s.triangle_count());
    EXPECT_EQ(s.normals.size(), s.positions.size());
    EXPECT_EQ(s.uvs.size(), s.positions.size());
    for (uint32_t id : s.material_ids) EXPECT_LT(id, s.materials.size());
    for (const glm::vec3& n : s.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
    EXPECT_EQ(s.uvs1.size(), s.positions.size());
    ASSERT_EQ(s.tangents.size(), s.positions.size());
    for (size_t i = 0; i < s.tangents.size(); ++i) {
        const glm::vec3 t(s.tangents[i]);
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-4f) << "tangent " << i;
        EXPECT_NEAR(glm::dot(t, s.normals[i]), 0.0f, 1e-4f) << "tangent " << i;
        EXPECT_EQ(std::abs(s.tangents[i].w), 1.0f) << "tangent " << i;
    }
}

}  // namespace vkskel::gltf_test
