// glTF 2.0 -> vkskel::Scene. tinygltf parses the JSON; everything it hands back is validated
// here before use, because tinygltf checks little: the GLB container, JSON nesting, references,
// the node hierarchy, accessor bounds (gltf_accessor.cpp), values and sizes.
#include "host/scene_gltf.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "host/gltf_accessor.h"
#include "host/gltf_images.h"
#include "host/gltf_numbers.h"
#include "host/gltf_materials.h"
#include "host/gltf_textures.h"
#include "host/scene_tangents.h"

namespace vkskel {
namespace {

using gltf::MemoryBudget;

// The extensions whose data the loader reads; a file may require these and no others.
constexpr std::array<const char*, 7> kSupportedExtensions = {"KHR_materials_emissive_strength",
                                                             "KHR_materials_specular",
                                                             "KHR_materials_ior",
                                                             "KHR_materials_transmission",
                                                             "KHR_materials_volume",
                                                             "KHR_texture_transform",
                                                             "KHR_lights_punctual"};

// JSON deeper than this is refused: tinygltf copies extras and extensions recursively.
constexpr int kMaxJsonDepth = 256;

// Bytes of the Scene per triangle: 3 x (position, normal, uv, uv1, tangent), material and
// primitive ids.
constexpr uint64_t kBytesPerTriangle = 3 * (12 + 12 + 8 + 8 + 16) + 4 + 4;

// GLB container constants (glTF 2.0 spec, "Binary glTF Layout").
constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

// Collects warnings, each prefixed by the file, and sends them to LoadOptions::warn (or stderr)
// once the file has loaded: a refused file gets its one error line and nothing else.
class Warner {
public:
    Warner(const LoadOptions& options, std::string path)
        : m_warn(options.warn), m_path(std::move(path)) {}
    void operator()(const std::string& message) const {
        m_lines.push_back(m_path + ": " + message);
    }
    void send() const {
        for (const std::string& line : m_lines) {
            if (m_warn)
                m_warn(line);
            else
                std::cerr << "warning: " << line << "\n";
        }
        m_lines.clear();
    }

private:
    std::function<void(const std::string&)> m_warn;
    std::string m_path;
    mutable std::vector<std::string> m_lines;
};

// Cuts the payload out of "data:...,PAYLOAD" (tinygltf quotes whole URIs in errors).
std::string without_payloads(std::string text) {
    for (size_t at = text.find("data:"); at != std::string::npos; at = text.find("data:", at + 1)) {
        const size_t comma = text.find(',', at);
        if (comma == std::string::npos) break;
        const size_t begin = comma + 1;
        const size_t end = text.find_first_of(" '\"\n", begin);
        text.replace(begin, (end == std::string::npos ? text.size() : end) - begin, "...");
    }
    return text;
}

// tinygltf's messages can span lines and end in newlines: join them into one short line.
std::string one_line(const std::string& text) {
    constexpr size_t kMaxLength = 400;
    std::string out;
    bool pending = false;
    for (char c : without_payloads(text)) {
        if (c == '\n' || c == '\r') {
            pending = !out.empty();
            continue;
        }
        if (pending) out += "; ";
        pending = false;
        out += c;
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == '.' || out.back() == ';'))
        out.pop_back();
    if (out.size() > kMaxLength) out = out.substr(0, kMaxLength) + "...";
    return out.empty() ? std::string("unknown error") : out;
}

// ---- Files ------------------------------------------------------------------------------------

// Reads a whole file after checking that it exists, is a regular file and fits the limit.
std::vector<unsigned char> read_file(const std::string& path, uint64_t limit) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw Error("file not found");
    if (std::filesystem::is_directory(status)) throw Error("is a directory, not a file");
    if (!std::filesystem::is_regular_file(status)) throw Error("not a regular file");
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw Error("cannot read the file size: " + ec.message());
    const uint64_t max = std::min<uint64_t>(limit, std::numeric_limits<uint32_t>::max());
    if (size > max)
        throw Error("file is " + std::to_string(size) + " bytes, more than the limit of " +
                    std::to_string(max));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(std::string("cannot open: ") + std::strerror(errno));
    std::vector<unsigned char> bytes(size);
    if (size && !in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(size)))
        throw Error("cannot read the file");
    return bytes;
}

// tinygltf's callback for external buffers and images: the same checks, errors as text.
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user_data) {
    try {
        *out = read_file(path, *static_cast<const uint64_t*>(user_data));
        return true;
    } catch (const Error& e) {
        if (err) *err += path + ": " + e.what();
        return false;
    }
}

// Refuses JSON nested deeper than kMaxJsonDepth (a deep array would exhaust tinygltf's stack).
void check_json_depth(const unsigned char* text, size_t size) {
    int depth = 0;
    bool in_string = false, escaped = false;
    for (size_t i = 0; i < size; ++i) {
        const char c = char(text[i]);
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth)
                throw Error("malformed JSON: nested deeper than " + std::to_string(kMaxJsonDepth) +
                            " levels");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

// ---- GLB container ------------------------------------------------------------------------------

// Little-endian uint32 at `offset` (the caller has checked the bounds).
uint32_t read_u32(const std::vector<unsigned char>& bytes, size_t offset) {
    return uint32_t(bytes[offset]) | uint32_t(bytes[offset + 1]) << 8 |
           uint32_t(bytes[offset + 2]) << 16 | uint32_t(bytes[offset + 3]) << 24;
}

// Where the JSON chunk is, for the depth check.
struct GlbJson {
    size_t offset = 0;
    size_t length = 0;
};

// Checks the GLB header and chunk table against the file's real size, then trims the data to the
// header, the JSON chunk and the BIN chunk (tinygltf reads past a BIN chunk whose length lies).
GlbJson check_glb(std::vector<unsigned char>& bytes) {
    if (bytes.size() < 12)
        throw Error("truncated GLB: " + std::to_string(bytes.size()) +
                    " bytes, less than the 12-byte header");
    if (read_u32(bytes, 0) != kGlbMagic) throw Error("not a GLB file (bad magic)");
    const uint32_t version = read_u32(bytes, 4);
    if (version != 2) throw Error("unsupported GLB version " + std::to_string(version));
    const uint64_t length = read_u32(bytes, 8);
    if (length != bytes.size())
        throw Error("GLB header says " + std::to_string(length) + " bytes but the file has " +
                    std::to_string(bytes.size()) + (length > bytes.size() ? " (truncated)" : ""));
    GlbJson json;
    uint64_t end = 12;
    for (int chunk = 0; end < length; ++chunk) {
        if (length - end < 8)
            throw Error("truncated GLB: chunk " + std::to_string(chunk) +
                        " has no complete header");
        const uint64_t size = read_u32(bytes, size_t(end));
        const uint32_t type = read_u32(bytes, size_t(end) + 4);
        if (size > length - end - 8)
            throw Error("GLB chunk " + std::to_string(chunk) + " claims " + std::to_string(size) +
                        " bytes, past the end of the file");
        if (chunk == 0 && type != kChunkJson) throw Error("GLB's first chunk is not JSON");
        if (chunk == 0 && size == 0) throw Error("GLB's JSON chunk is empty");
        if (chunk == 1 && type == kChunkBin && size % 4 != 0)
            throw Error("GLB BIN chunk length " + std::to_string(size) + " is not a multiple of 4");
        if (chunk == 0) json = {size_t(end) + 8, size_t(size)};
        end += 8 + size;
        const bool keep = chunk == 0 || (chunk == 1 && type == kChunkBin);
        if (!keep) {
            // Later and unknown chunks are ignored (spec); tinygltf must not see them.
            bytes.resize(size_t(end - 8 - size));
            break;
        }
    }
    if (json.length == 0) throw Error("GLB has no JSON chunk");
    const uint32_t total = uint32_t(bytes.size());
    for (int i = 0; i < 4; ++i) bytes[8 + size_t(i)] = uint8_t(total >> (8 * i));
    return json;
}

// ---- Parsing ------------------------------------------------------------------------------------

// The folder that relative URIs start from.
std::string base_directory(const std::string& path) {
    const std::string base = std::filesystem::path(path).parent_path().string();
    return base.empty() ? "." : base;
}

// Runs tinygltf on validated bytes (GLB or JSON text) with the loader's file callbacks.
tinygltf::Model parse(std::vector<unsigned char>& bytes, const std::string& path,
                      const LoadOptions& options, const Warner& warn) {
    const bool glb = bytes.size() >= 4 && read_u32(bytes, 0) == kGlbMagic;
    const std::string ext = std::filesystem::path(path).extension().string();
    if (!glb && (ext == ".glb" || ext == ".GLB")) throw Error("not a GLB file (bad magic)");
    const GlbJson json = glb ? check_glb(bytes) : GlbJson{0, bytes.size()};
    check_json_depth(bytes.data() + json.offset, json.length);
    gltf::check_properties(reinterpret_cast<const char*>(bytes.data() + json.offset), json.length);
    tinygltf::TinyGLTF loader;
    uint64_t limit = options.max_bytes;
    loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &read_whole_file,
                           &tinygltf::WriteWholeFile, &limit});
    loader.SetImageLoader(&gltf::keep_encoded_image, nullptr);
    const std::string base = base_directory(path);
    tinygltf::Model model;
    std::string err, warnings;
    const unsigned int size = unsigned(bytes.size());
    const bool ok =
        glb ? loader.LoadBinaryFromMemory(&model, &err, &warnings, bytes.data(), size, base)
            : loader.LoadASCIIFromString(&model, &err, &warnings,
                                         reinterpret_cast<const char*>(bytes.data()), size, base);
    if (!ok && err.find("Failed to decode 'uri' for image[") != std::string::npos)
        throw Error("an image's data: URI cannot be decoded (" + one_line(err) + ")");
    // tinygltf takes a data: URI that is not base64 of a media type it knows for a file name.
    if (!ok && err.find("File not found : data:") != std::string::npos)
        throw Error(
            "a data: URI that is not base64 of application/octet-stream or "
            "application/gltf-buffer (buffers), image/png or image/jpeg (images) (" +
            one_line(err) + ")");
    if (!ok && err.find("Failed to decode 'uri'") != std::string::npos)
        throw Error("a buffer's data: URI does not decode to its byteLength (" + one_line(err) +
                    ")");
    // tinygltf also reports problems it works around (a malformed factor ignored): refuse those.
    if (!ok || !err.empty()) throw Error(one_line(err));
    // Unreadable external images are reported when a texture uses them (ImageCache).
    warnings = gltf::without_image_file_warnings(warnings);
    if (!warnings.empty()) warn(one_line(warnings));
    if (model.asset.version.rfind("2.", 0) != 0)
        throw Error("unsupported glTF version '" + model.asset.version + "'");
    return model;
}

// ---- Extensions ---------------------------------------------------------------------------------

bool supported(const std::string& name) {
    return std::find(kSupportedExtensions.begin(), kSupportedExtensions.end(), name) !=
           kSupportedExtensions.end();
}

// Refuses the file when it requires extensions that vkskel does not implement.
void check_required_extensions(const tinygltf::Model& model) {
    std::string missing;
    for (const std::string& name : model.extensionsRequired)
        if (!supported(name)) missing += (missing.empty() ? "" : ", ") + name;
    if (!missing.empty()) throw Error("requires unsupported glTF extensions: " + missing);
}

// Warns once per optional extension that the loader ignores (declared or merely present).
void warn_unknown_extensions(const tinygltf::Model& model, const Warner& warn) {
    std::set<std::string> names(model.extensionsUsed.begin(), model.extensionsUsed.end());
    auto collect = [&names](const tinygltf::ExtensionMap& map) {
        for (const auto& entry : map) names.insert(entry.first);
    };
    collect(model.extensions);
    for (const auto& node : model.nodes) collect(node.extensions);
    for (const auto& material : model.materials) collect(material.extensions);
    for (const auto& mesh : model.meshes) {
        collect(mesh.extensions);
        for (const auto& primitive : mesh.primitives) collect(primitive.extensions);
    }
    for (const std::string& name : names)
        if (!supported(name)) warn("ignoring unsupported optional extension " + name);
}

// ---- Node hierarchy -----------------------------------------------------------------------------

// Checks each node's mesh, camera and light references.
void check_node_references(const tinygltf::Model& model) {
    for (size_t i = 0; i < model.nodes.size(); ++i) {
        const tinygltf::Node& node = model.nodes[i];
        const std::string name = "node " + std::to_string(i);
        if (node.mesh < -1 || node.mesh >= int(model.meshes.size()))
            throw Error(name + " refers to mesh " + std::to_string(node.mesh) +
                        ", which does not exist");
        if (node.camera < -1 || node.camera >= int(model.cameras.size()))
            throw Error(name + " refers to camera " + std::to_string(node.camera) +
                        ", which does not exist");
        for (int child : node.children)
            if (child < 0 || size_t(child) >= model.nodes.size())
                throw Error(name + " has child " + std::to_string(child) +
                            ", which does not exist");
    }
}

// Refuses cycles (tinygltf does not look) with an iterative depth-first search.
void check_acyclic(const tinygltf::Model& model) {
    enum : uint8_t { kNew, kOpen, kDone };
    std::vector<uint8_t> state(model.nodes.size(), kNew);
    std::vector<std::pair<size_t, size_t>> stack;  // (node, next child)
    for (size_t start = 0; start < model.nodes.size(); ++start) {
        if (state[start] != kNew) continue;
        state[start] = kOpen;
        stack.push_back({start, 0});
        while (!stack.empty()) {
            auto& [node, next] = stack.back();
            const auto& children = model.nodes[node].children;
            if (next == children.size()) {
                state[node] = kDone;
                stack.pop_back();
                continue;
            }
            const size_t child = size_t(children[next++]);
            if (state[child] == kOpen)
                throw Error("node hierarchy has a cycle through node " + std::to_string(child));
            if (state[child] == kNew) {
                state[child] = kOpen;
                stack.push_back({child, 0});
            }
        }
    }
}

// The parent of each node (-1: root); a node with two parents is refused (the spec asks for
// disjoint trees, and a DAG would multiply its subtree).
std::vector<int> node_parents(const tinygltf::Model& model) {
    std::vector<int> parent(model.nodes.size(), -1);
    for (size_t i = 0; i < model.nodes.size(); ++i)
        for (int child : model.nodes[i].children) {
            if (parent[size_t(child)] != -1)
                throw Error("node " + std::to_string(child) + " has two parents (nodes " +
                            std::to_string(parent[size_t(child)]) + " and " + std::to_string(i) +
                            ")");
            parent[size_t(child)] = int(i);
        }
    return parent;
}

// The root nodes to render: the default scene's, else scenes[0]'s, else every parentless node.
std::vector<int> scene_roots(const tinygltf::Model& model, const std::vector<int>& parent) {
    if (model.defaultScene >= int(model.scenes.size()))
        throw Error("default scene " + std::to_string(model.defaultScene) + " does not exist");
    const int chosen = model.defaultScene >= 0 ? model.defaultScene : model.scenes.empty() ? -1 : 0;
    std::vector<int> roots;
    if (chosen < 0) {
        for (size_t i = 0; i < parent.size(); ++i)
            if (parent[i] == -1) roots.push_back(int(i));
        return roots;
    }
    std::vector<bool> listed(model.nodes.size(), false);
    const std::string name = "scene " + std::to_string(chosen);
    for (int node : model.scenes[size_t(chosen)].nodes) {
        if (node < 0 || size_t(node) >= model.nodes.size())
            throw Error(name + " refers to node " + std::to_string(node) +
                        ", which does not exist");
        if (parent[size_t(node)] != -1)
            throw Error(name + " lists node " + std::to_string(node) +
                        ", which is a child of node " + std::to_string(parent[size_t(node)]));
        if (listed[size_t(node)])
            throw Error(name + " lists node " + std::to_string(node) + " twice");
        listed[size_t(node)] = true;
        roots.push_back(node);
    }
    return roots;
}

// Checks that a TRS or matrix property has `n` finite numbers.
void check_numbers(const std::vector<double>& values, size_t n, const char* what, size_t node) {
    if (values.empty()) return;
    if (values.size() != n)
        throw Error("node " + std::to_string(node) + ": " + what + " must have " +
                    std::to_string(n) + " numbers");
    for (double v : values)
        if (!std::isfinite(v))
            throw Error("node " + std::to_string(node) + ": " + what + " is not finite");
}

// The node's local transform: its matrix, or T x R x S.
glm::dmat4 local_transform(const tinygltf::Node& node, size_t index) {
    check_numbers(node.matrix, 16, "matrix", index);
    check_numbers(node.translation, 3, "translation", index);
    check_numbers(node.rotation, 4, "rotation", index);
    check_numbers(node.scale, 3, "scale", index);
    if (!node.matrix.empty()) return glm::make_mat4(node.matrix.data());
    glm::dmat4 m(1.0);
    if (!node.translation.empty()) m = glm::translate(m, glm::make_vec3(node.translation.data()));
    if (!node.rotation.empty()) {
        const auto& r = node.rotation;
        const glm::dquat q(r[3], r[0], r[1], r[2]);
        const double length = glm::length(q);
        if (!(length > 1e-12))
            throw Error("node " + std::to_string(index) + ": rotation is a zero quaternion");
        m *= glm::mat4_cast(q / length);
    }
    if (!node.scale.empty()) m = glm::scale(m, glm::make_vec3(node.scale.data()));
    return m;
}

// A node reached from the scene roots, with its world transform.
struct Instance {
    size_t node = 0;
    glm::dmat4 world{1.0};
};

// Walks the scene's trees (iteratively: chains can be long) composing transforms.
std::vector<Instance> instances(const tinygltf::Model& model, const std::vector<int>& roots) {
    std::vector<Instance> out, stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
        stack.push_back({size_t(*it), glm::dmat4(1.0)});
    while (!stack.empty()) {
        Instance instance = stack.back();
        stack.pop_back();
        const tinygltf::Node& node = model.nodes[instance.node];
        instance.world = instance.world * local_transform(node, instance.node);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(instance.world[c][r]))
                    throw Error("node " + std::to_string(instance.node) +
                                ": world transform is not finite");
        out.push_back(instance);
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
            stack.push_back({size_t(*it), instance.world});
    }
    return out;
}

// ---- Meshes -------------------------------------------------------------------------------------

// A decoded triangle primitive in its mesh's local space.
struct Primitive {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;   // empty: flat normals
    std::vector<glm::vec2> uvs;       // TEXCOORD_0; empty: zeros
    std::vector<glm::vec2> uvs1;      // TEXCOORD_1; empty: zeros
    std::vector<glm::vec4> tangents;  // TANGENT or generated; empty or w = 0: any tangent
    std::vector<uint32_t> corners;    // 3 per triangle, counter-clockwise, into positions
    uint32_t material = 0;
};

// Primitives skipped or simplified while decoding, for the warnings.
struct SkipCounts {
    size_t points_lines = 0;
    size_t no_position = 0;
    size_t morph_targets = 0;  // primitives whose targets are not applied
};

// The triangles of a list, strip or fan over `n` vertices (glTF spec, "Meshes" section).
std::vector<uint32_t> triangle_corners(int mode, const std::vector<uint32_t>& v,
                                       const std::string& what, MemoryBudget& budget) {
    const size_t n = v.size();
    const size_t triangles = mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : n >= 3 ? n - 2 : 0;
    budget.take(triangles, 3 * sizeof(uint32_t), what + " triangles");
    std::vector<uint32_t> out;
    out.reserve(3 * triangles);
    for (size_t i = 0; i < triangles; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLES)
            out.insert(out.end(), {v[3 * i], v[3 * i + 1], v[3 * i + 2]});
        else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
            out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
        else
            out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
    }
    return out;
}

// The accessor index of an attribute, or -1.
int attribute(const tinygltf::Primitive& primitive, const char* name) {
    const auto found = primitive.attributes.find(name);
    return found == primitive.attributes.end() ? -1 : found->second;
}

// The vertex list: the indices (checked against the vertex count) or 0..count-1.
std::vector<uint32_t> vertex_list(const tinygltf::Model& model, const tinygltf::Primitive& p,
                                  size_t vertices, const std::string& what, MemoryBudget& budget) {
    if (p.indices < 0) {
        if (vertices > std::numeric_limits<uint32_t>::max())
            throw Error(what + " has more than 2^32 vertices");
        budget.take(vertices, sizeof(uint32_t), what + " vertex list");
        std::vector<uint32_t> list(vertices);
        for (size_t i = 0; i < vertices; ++i) list[i] = uint32_t(i);
        return list;
    }
    std::vector<uint32_t> list = gltf::read_indices(model, p.indices, what + " indices", budget);
    for (size_t i = 0; i < list.size(); ++i)
        if (list[i] >= vertices)
            throw Error(what + ": index " + std::to_string(list[i]) + " (element " +
                        std::to_string(i) + " of accessor " + std::to_string(p.indices) +
                        ") is out of range: POSITION has " + std::to_string(vertices) +
                        " vertices");
    return list;
}

// Reads an optional per-vertex attribute, which must match the POSITION count.
template <class V>
std::vector<V> optional_attribute(const tinygltf::Model& model, int accessor, size_t vertices,
                                  const std::string& what, MemoryBudget& budget) {
    if (accessor < 0) return {};
    if (gltf::accessor_count(model, accessor, what) != vertices)
        throw Error(what + " (accessor " + std::to_string(accessor) + ") has " +
                    std::to_string(model.accessors[size_t(accessor)].count) +
                    " elements but POSITION has " + std::to_string(vertices));
    return gltf::read_vectors<V>(model, accessor, what, budget);
}

// A TEXCOORD_n attribute; non-finite coordinates become 0.
std::vector<glm::vec2> uv_attribute(const tinygltf::Model& model, const tinygltf::Primitive& p,
                                    const char* name, size_t vertices, const std::string& what,
                                    MemoryBudget& budget) {
    std::vector<glm::vec2> uvs = optional_attribute<glm::vec2>(model, attribute(p, name), vertices,
                                                               what + " " + name, budget);
    for (glm::vec2& uv : uvs)
        if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = glm::vec2(0.0f);
    return uvs;
}

// The TANGENT attribute, w reduced to its sign; non-finite ones become "none" (w = 0).
std::vector<glm::vec4> tangent_attribute(const tinygltf::Model& model, const tinygltf::Primitive& p,
                                         size_t vertices, const std::string& what,
                                         MemoryBudget& budget) {
    std::vector<glm::vec4> tangents = optional_attribute<glm::vec4>(
        model, attribute(p, "TANGENT"), vertices, what + " TANGENT", budget);
    for (glm::vec4& t : tangents) {
        const bool finite = std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z);
        t = finite ? glm::vec4(glm::vec3(t), t.w < 0.0f ? -1.0f : 1.0f) : glm::vec4(0.0f);
    }
    return tangents;
}

// Appends a copy of element v to an attribute that the primitive has.
template <class V>
void append_copy(std::vector<V>& attribute, uint32_t v) {
    if (attribute.empty()) return;
    const V copy = attribute[v];
    attribute.push_back(copy);
}

// The vertex for a corner of vertex v that has `tangent`: v, or the copy of v with that tangent
// (the copies of v are chained through `next`), or a new copy where none has it yet.
uint32_t vertex_with_tangent(Primitive& p, uint32_t v, glm::vec4 tangent,
                             std::vector<uint32_t>& next, const std::string& what,
                             MemoryBudget& budget) {
    constexpr uint32_t none = std::numeric_limits<uint32_t>::max();
    uint32_t last = v;
    for (uint32_t u = v; u != none; last = u, u = next[u])
        if (p.tangents[u] == tangent) return u;
    if (p.positions.size() >= none)
        throw Error(what + " has too many vertices once split along its tangent seams");
    // A new vertex: position, normal, two uvs, tangent and its link in the chain.
    budget.take(1, 12 + 12 + 8 + 8 + 16 + 4, what + " vertices split for tangents");
    const uint32_t copy = uint32_t(p.positions.size());
    append_copy(p.positions, v);
    append_copy(p.normals, v);
    append_copy(p.uvs, v);
    append_copy(p.uvs1, v);
    p.tangents.push_back(tangent);
    next.push_back(none);
    next[last] = copy;
    return copy;
}

// Gives every corner its own tangent: a vertex whose corners disagree (on a uv seam or a mirror
// line) is copied once per further tangent and those corners moved to the copies.
void split_by_tangent(Primitive& p, const std::vector<glm::vec4>& corner_tangents,
                      const std::string& what, MemoryBudget& budget) {
    const size_t vertices = p.positions.size();
    budget.take(vertices, 16 + 4 + 1, what + " tangents");
    p.tangents.assign(vertices, glm::vec4(0.0f));
    std::vector<uint32_t> next(vertices, std::numeric_limits<uint32_t>::max());
    std::vector<bool> seen(vertices, false);
    for (size_t c = 0; c < p.corners.size(); ++c) {
        const uint32_t v = p.corners[c];
        if (!seen[v]) {
            seen[v] = true;
            p.tangents[v] = corner_tangents[c];
        } else {
            p.corners[c] = vertex_with_tangent(p, v, corner_tangents[c], next, what, budget);
        }
    }
}

// Tangents from the uv set of the material's normal texture (MikkTSpace, per corner, vertices
// split where they differ); none without a normal texture.
void add_generated_tangents(Primitive& p, const std::vector<Material>& materials,
                            const std::string& what, MemoryBudget& budget) {
    if (p.material >= materials.size() || !materials[p.material].normal_texture.present()) return;
    const std::vector<glm::vec2>& uvs =
        materials[p.material].normal_texture.texcoord == 1 ? p.uvs1 : p.uvs;
    if (uvs.empty()) return;
    budget.take(p.corners.size(), kTangentBytesPerCorner, what + " generated tangents");
    budget.take(p.positions.size(), kTangentBytesPerVertex, what + " generated tangents");
    split_by_tangent(p, generate_tangents(p.positions, p.normals, uvs, p.corners), what, budget);
}

// Decodes one primitive; nullopt for the skipped kinds (points, lines, no POSITION).
std::optional<Primitive> decode_primitive(const tinygltf::Model& model,
                                          const tinygltf::Primitive& p, const std::string& what,
                                          const std::vector<Material>& materials,
                                          SkipCounts& skipped, MemoryBudget& budget) {
    const uint32_t default_material = uint32_t(materials.size());
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode > TINYGLTF_MODE_TRIANGLE_FAN)
        throw Error(what + " has an invalid mode " + std::to_string(mode));
    if (mode < TINYGLTF_MODE_TRIANGLES) return ++skipped.points_lines, std::nullopt;
    if (p.material < -1 || p.material >= int(model.materials.size()))
        throw Error(what + " refers to material " + std::to_string(p.material) +
                    ", which does not exist");
    const int position = attribute(p, "POSITION");
    if (position < 0) return ++skipped.no_position, std::nullopt;
    Primitive out;
    out.material = p.material < 0 ? default_material : uint32_t(p.material);
    out.positions = gltf::read_vectors<glm::vec3>(model, position, what + " POSITION", budget);
    const size_t vertices = out.positions.size();
    for (size_t i = 0; i < vertices; ++i)
        if (!std::isfinite(out.positions[i].x) || !std::isfinite(out.positions[i].y) ||
            !std::isfinite(out.positions[i].z))
            throw Error(what + " POSITION (accessor " + std::to_string(position) + ") vertex " +
                        std::to_string(i) + " is not finite");
    out.normals = optional_attribute<glm::vec3>(model, attribute(p, "NORMAL"), vertices,
                                                what + " NORMAL", budget);
    out.uvs = uv_attribute(model, p, "TEXCOORD_0", vertices, what, budget);
    out.uvs1 = uv_attribute(model, p, "TEXCOORD_1", vertices, what, budget);
    out.corners =
        triangle_corners(mode, vertex_list(model, p, vertices, what, budget), what, budget);
    out.tangents = tangent_attribute(model, p, vertices, what, budget);
    if (out.tangents.empty()) add_generated_tangents(out, materials, what, budget);
    if (!p.targets.empty()) ++skipped.morph_targets;
    return out;
}

// All triangle primitives of mesh `index`.
std::vector<Primitive> decode_mesh(const tinygltf::Model& model, size_t index,
                                   const std::vector<Material>& materials, SkipCounts& skipped,
                                   MemoryBudget& budget) {
    std::vector<Primitive> out;
    const auto& primitives = model.meshes[index].primitives;
    for (size_t i = 0; i < primitives.size(); ++i) {
        const std::string what =
            "mesh " + std::to_string(index) + " primitive " + std::to_string(i);
        if (auto primitive =
                decode_primitive(model, primitives[i], what, materials, skipped, budget))
            out.push_back(std::move(*primitive));
    }
    return out;
}

// ---- Triangle soup ------------------------------------------------------------------------------

// A world-space vertex normal: the transformed one when usable, else the flat one.
glm::vec3 vertex_normal(const std::vector<glm::vec3>& normals, uint32_t v,
                        const glm::dmat3& normal_matrix, glm::vec3 flat) {
    if (normals.empty()) return flat;
    const glm::dvec3 local = normals[v];
    const double length = glm::length(local);
    if (!(length > 1e-6) || !std::isfinite(length)) return flat;
    const glm::dvec3 world = normal_matrix * (local / length);
    const double world_length = glm::length(world);
    if (!(world_length > 0.0) || !std::isfinite(world_length)) return flat;
    return glm::vec3(world / world_length);
}

// Appends one primitive under `world` to the soup: winding kept front-facing when the
// transform mirrors (tangent signs follow), degenerate triangles skipped and counted.
void emit(const Primitive& p, const glm::dmat4& world, size_t node, Scene& scene) {
    const glm::dmat3 linear(world);
    const bool mirrored = glm::determinant(linear) < 0.0;
    const glm::dmat3 normal_matrix = glm::inverseTranspose(linear);
    std::vector<glm::vec3> positions(p.positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
        positions[i] = glm::vec3(world * glm::dvec4(glm::dvec3(p.positions[i]), 1.0));
        if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) ||
            !std::isfinite(positions[i].z))
            throw Error("node " + std::to_string(node) +
                        ": a vertex position is not finite after the node's transform");
    }
    for (size_t t = 0; t + 2 < p.corners.size(); t += 3) {
        uint32_t v[3] = {p.corners[t], p.corners[t + 1], p.corners[t + 2]};
        if (mirrored) std::swap(v[1], v[2]);
        const glm::dvec3 a = positions[v[0]], b = positions[v[1]], c = positions[v[2]];
        const glm::dvec3 cross = glm::cross(b - a, c - a);
        const double area2 = glm::length(cross);
        const double longest =
            std::max({glm::dot(b - a, b - a), glm::dot(c - a, c - a), glm::dot(c - b, c - b)});
        if (!(area2 > 1e-10 * longest) || !std::isfinite(area2)) {
            ++scene.degenerate_triangles;
            continue;
        }
        const glm::vec3 flat(cross / area2);
        for (uint32_t k : v) {
            const glm::vec3 normal = vertex_normal(p.normals, k, normal_matrix, flat);
            const glm::vec4 tangent = p.tangents.empty() ? glm::vec4(0.0f) : p.tangents[k];
            scene.positions.push_back(positions[k]);
            scene.normals.push_back(normal);
            scene.uvs.push_back(p.uvs.empty() ? glm::vec2(0.0f) : p.uvs[k]);
            scene.uvs1.push_back(p.uvs1.empty() ? glm::vec2(0.0f) : p.uvs1[k]);
            scene.tangents.push_back(world_tangent(tangent, linear, mirrored, normal));
            scene.bounds.extend(positions[k]);
        }
        scene.material_ids.push_back(p.material);
        scene.primitive_ids.push_back(scene.primitive_count);
    }
    ++scene.primitive_count;
}

// ---- Cameras and lights -------------------------------------------------------------------------

// Refuses invalid cameras (yfov <= 0 or >= pi, negative aspect ratio) wherever they are.
void check_cameras(const tinygltf::Model& model) {
    for (size_t i = 0; i < model.cameras.size(); ++i) {
        const tinygltf::Camera& camera = model.cameras[i];
        if (camera.type != "perspective") continue;
        const auto& p = camera.perspective;
        const std::string name = "camera " + std::to_string(i);
        // yfov as the float it becomes (1e-300 is a positive double but a zero float).
        if (!(float(p.yfov) > 0.0f && p.yfov < std::numbers::pi))
            throw Error(name + ": yfov " + gltf::number_text(p.yfov) + " is not in (0, pi)");
        if (!(p.aspectRatio >= 0.0))
            throw Error(name + ": aspectRatio " + std::to_string(p.aspectRatio) +
                        " is not positive");
        if (!(p.znear >= 0.0))
            throw Error(name + ": znear " + std::to_string(p.znear) + " is negative");
        gltf::finite_float(p.aspectRatio, name + ": aspectRatio");
        gltf::finite_float(p.znear, name + ": znear");
    }
}

// A frame from a node's world transform: origin, -Z (forward) and +Y (up), orthonormalised.
struct Frame {
    glm::vec3 position, forward, up;
};

Frame node_frame(const glm::dmat4& world, const std::string& what) {
    const glm::dmat3 linear(world);
    const glm::dvec3 forward = glm::normalize(linear * glm::dvec3(0, 0, -1));
    glm::dvec3 up = linear * glm::dvec3(0, 1, 0);
    up = glm::normalize(up - glm::dot(up, forward) * forward);
    if (!std::isfinite(forward.x + forward.y + forward.z + up.x + up.y + up.z))
        throw Error(what + " has a singular transform");
    const glm::vec3 position(world[3]);
    if (!std::isfinite(position.x + position.y + position.z))
        throw Error(what + " lies beyond the 32-bit float range");
    return {position, glm::vec3(forward), glm::vec3(up)};
}

// The camera that node `instance` carries, in world space; false for orthographic ones.
bool add_camera(const tinygltf::Model& model, const Instance& instance, Scene& scene) {
    const tinygltf::Node& node = model.nodes[instance.node];
    const tinygltf::Camera& source = model.cameras[size_t(node.camera)];
    if (source.type != "perspective") return false;
    const Frame frame = node_frame(instance.world, "camera node " + std::to_string(instance.node));
    Camera camera;
    camera.name = !node.name.empty()     ? node.name
                  : !source.name.empty() ? source.name
                                         : "camera " + std::to_string(scene.cameras.size());
    camera.camera_name = source.name;
    camera.position = frame.position;
    camera.forward = frame.forward;
    camera.up = frame.up;
    camera.yfov = float(source.perspective.yfov);
    camera.aspect = float(source.perspective.aspectRatio);
    camera.znear = float(source.perspective.znear);
    scene.cameras.push_back(camera);
    return true;
}

// Refuses invalid KHR_lights_punctual lights (type, color, intensity, cone angles).
void check_lights(const tinygltf::Model& model) {
    for (size_t i = 0; i < model.lights.size(); ++i) {
        const tinygltf::Light& light = model.lights[i];
        const std::string name = "light " + std::to_string(i);
        if (light.type != "point" && light.type != "spot" && light.type != "directional")
            throw Error(name + ": unknown type '" + light.type + "'");
        if (!light.color.empty() && light.color.size() != 3)
            throw Error(name + ": color must have 3 numbers");
        for (double c : light.color)
            if (!(c >= 0.0)) throw Error(name + ": color is not valid");
        for (double c : light.color) gltf::finite_float(c, name + ": color");
        if (!(light.intensity >= 0.0)) throw Error(name + ": intensity is negative or not finite");
        gltf::finite_float(light.intensity, name + ": intensity");
        const double inner = light.spot.innerConeAngle, outer = light.spot.outerConeAngle;
        if (light.type == "spot" &&
            !(inner >= 0.0 && inner < outer && outer <= std::numbers::pi / 2 + 1e-6))
            throw Error(name + ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
    }
}

// The light index in a node's KHR_lights_punctual extension, or -1.
int node_light(const tinygltf::Model& model, size_t index) {
    const tinygltf::Node& node = model.nodes[index];
    const auto found = node.extensions.find("KHR_lights_punctual");
    if (found == node.extensions.end()) return -1;
    static const tinygltf::Value none;
    const tinygltf::Value& light = found->second.IsObject() ? found->second.Get("light") : none;
    if (!light.IsInt() || light.GetNumberAsInt() < 0 ||
        size_t(light.GetNumberAsInt()) >= model.lights.size())
        throw Error("node " + std::to_string(index) + " refers to a light that does not exist");
    return light.GetNumberAsInt();
}

// The punctual light that node `instance` carries, in world space.
void add_light(const tinygltf::Model& model, const Instance& instance, int index, Scene& scene) {
    const tinygltf::Light& source = model.lights[size_t(index)];
    const Frame frame = node_frame(instance.world, "light node " + std::to_string(instance.node));
    PunctualLight light;
    light.name = !source.name.empty() ? source.name : model.nodes[instance.node].name;
    light.type = source.type == "spot"          ? PunctualType::Spot
                 : source.type == "directional" ? PunctualType::Directional
                                                : PunctualType::Point;
    light.position = frame.position;
    light.direction = frame.forward;
    if (source.color.size() == 3)
        light.color = glm::vec3(source.color[0], source.color[1], source.color[2]);
    light.intensity = float(source.intensity);
    light.inner_cone = float(source.spot.innerConeAngle);
    light.outer_cone = float(source.spot.outerConeAngle);
    scene.lights.push_back(light);
}

// ---- Assembly -----------------------------------------------------------------------------------

// Checks everything that does not depend on the chosen scene.
void validate_model(const tinygltf::Model& model, const Warner& warn) {
    check_required_extensions(model);
    warn_unknown_extensions(model, warn);
    check_node_references(model);
    check_acyclic(model);
    check_cameras(model);
    check_lights(model);
    for (size_t i = 0; i < model.nodes.size(); ++i) node_light(model, i);
}

// The decoded meshes (by glTF index) and the most triangles the soup can get from them.
struct DecodedMeshes {
    std::vector<std::vector<Primitive>> meshes;
    size_t triangles = 0;
};

// Decodes the meshes the instances use, once each, and sizes the soup before filling it.
DecodedMeshes decode_used_meshes(const tinygltf::Model& model,
                                 const std::vector<Instance>& instances,
                                 const std::vector<Material>& materials, SkipCounts& skipped,
                                 MemoryBudget& budget) {
    std::vector<std::vector<Primitive>> meshes(model.meshes.size());
    std::vector<bool> decoded(model.meshes.size(), false);
    uint64_t triangles = 0;
    for (const Instance& instance : instances) {
        const int mesh = model.nodes[instance.node].mesh;
        if (mesh < 0) continue;
        if (!decoded[size_t(mesh)])
            meshes[size_t(mesh)] = decode_mesh(model, size_t(mesh), materials, skipped, budget);
        decoded[size_t(mesh)] = true;
        for (const Primitive& p : meshes[size_t(mesh)]) triangles += p.corners.size() / 3;
    }
    budget.take(triangles, kBytesPerTriangle,
                "the scene's " + std::to_string(triangles) + " triangles");
    return {std::move(meshes), size_t(triangles)};
}

// The materials with their textures; images decoded as textures use them, into scene.images.
std::vector<Material> load_materials(const tinygltf::Model& model, const std::string& path,
                                     const LoadOptions& options, const Warner& warn,
                                     MemoryBudget& budget, Scene& scene) {
    const uint64_t limit = options.max_bytes;
    gltf::ImageCache images(
        model, base_directory(path),
        [limit](const std::string& file) { return read_file(file, limit); }, budget, scene.images);
    const gltf::Warn warn_line = [&warn](const std::string& line) { warn(line); };
    gltf::TextureReader textures(model, images, warn_line);
    return gltf::convert_materials(model, textures, warn_line);
}

// Room for `triangles` in the soup.
void reserve(Scene& scene, size_t triangles) {
    scene.positions.reserve(3 * triangles);
    scene.normals.reserve(3 * triangles);
    scene.uvs.reserve(3 * triangles);
    scene.uvs1.reserve(3 * triangles);
    scene.tangents.reserve(3 * triangles);
    scene.material_ids.reserve(triangles);
    scene.primitive_ids.reserve(triangles);
}

// What the loader left out or simplified, one line each.
struct Omissions {
    SkipCounts primitives;
    size_t orthographic = 0;
    size_t skinned = 0;
};

// One warning per kind of omission.
void warn_omissions(const Omissions& o, const Warner& warn) {
    if (o.primitives.points_lines)
        warn("skipped " + std::to_string(o.primitives.points_lines) +
             " point or line primitive(s)");
    if (o.primitives.no_position)
        warn("skipped " + std::to_string(o.primitives.no_position) +
             " primitive(s) without POSITION");
    if (o.primitives.morph_targets)
        warn(std::to_string(o.primitives.morph_targets) +
             " primitive(s) have morph targets: not applied (loaded in their base shape)");
    if (o.skinned)
        warn(std::to_string(o.skinned) +
             " skinned mesh node(s): skins not applied (loaded at their bind pose)");
    if (o.orthographic)
        warn("skipped " + std::to_string(o.orthographic) + " orthographic camera(s) (unsupported)");
}

// The spec's default material (every factor at its default).
Material default_material_named(const std::string& name) {
    Material m;
    m.name = name;
    return m;
}

// Builds the scene from a validated model.
Scene assemble(const tinygltf::Model& model, const std::string& path, const LoadOptions& options,
               const Warner& warn, MemoryBudget& budget) {
    Scene scene;
    scene.path = path;
    scene.materials = load_materials(model, path, options, warn, budget, scene);
    const uint32_t default_material = uint32_t(scene.materials.size());
    const std::vector<Instance> all = instances(model, scene_roots(model, node_parents(model)));
    Omissions omitted;
    const auto [meshes, triangles] =
        decode_used_meshes(model, all, scene.materials, omitted.primitives, budget);
    reserve(scene, triangles);
    for (const Instance& instance : all) {
        const tinygltf::Node& node = model.nodes[instance.node];
        if (node.mesh >= 0)
            for (const Primitive& p : meshes[size_t(node.mesh)])
                emit(p, instance.world, instance.node, scene);
        if (node.mesh >= 0 && node.skin >= 0) ++omitted.skinned;
        if (node.camera >= 0 && !add_camera(model, instance, scene)) ++omitted.orthographic;
        if (const int light = node_light(model, instance.node); light >= 0)
            add_light(model, instance, light, scene);
    }
    if (std::find(scene.material_ids.begin(), scene.material_ids.end(), default_material) !=
            scene.material_ids.end() ||
        scene.materials.empty())
        scene.materials.push_back(default_material_named("default"));
    warn_omissions(omitted, warn);
    return scene;
}

// The final checks on the soup: refuse an empty one, warn about dropped triangles and darkness.
void check_scene(const Scene& scene, const Warner& warn, bool external_light) {
    if (scene.triangle_count() == 0)
        throw Error(
            "the scene has no triangles" +
            (scene.degenerate_triangles
                 ? " (all " + std::to_string(scene.degenerate_triangles) + " are degenerate)"
                 : std::string()));
    if (scene.degenerate_triangles)
        warn("skipped " + std::to_string(scene.degenerate_triangles) + " degenerate triangle(s)");
    const bool emitter =
        std::any_of(scene.material_ids.begin(), scene.material_ids.end(),
                    [&](uint32_t id) { return scene.materials[id].is_emissive(); });
    if (!emitter && scene.lights.empty() && !external_light)
        warn("no emissive material and no light: the image will be black");
}

}  // namespace

// Reads, validates and flattens; every Error names the file.
Scene load_scene(const std::string& path, const LoadOptions& options) {
    const Warner warn(options, path);
    try {
        MemoryBudget budget(options.max_bytes);
        std::vector<unsigned char> bytes = read_file(path, options.max_bytes);
        if (bytes.empty()) throw Error("file is empty");
        budget.take(bytes.size(), 1, "the file");
        const tinygltf::Model model = parse(bytes, path, options, warn);
        bytes = {};
        for (const tinygltf::Buffer& buffer : model.buffers)
            budget.take(buffer.data.size(), 1, "buffer " + buffer.name);
        for (const tinygltf::Image& image : model.images)
            budget.take(image.image.size(), 1, "image " + image.name);
        validate_model(model, warn);
        Scene scene = assemble(model, path, options, warn, budget);
        check_scene(scene, warn, options.external_light);
        warn.send();
        return scene;
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    } catch (const std::bad_alloc&) {
        throw Error(path + ": out of memory");
    } catch (const std::exception& e) {
        // tinygltf throws on some malformed files (it did on a GLB buffer of byteLength 0).
        throw Error(path + ": malformed glTF (" + one_line(e.what()) + ")");
    }
}

}  // namespace vkskel
