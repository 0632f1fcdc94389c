#include "support/gltf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

namespace vkskel::test {
namespace {

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) v |= bytes[i + 2];
        out += table[(v >> 18) & 63];
        out += table[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? table[v & 63] : '=';
    }
    return out;
}

std::string vec(glm::vec3 v) {
    std::ostringstream s;
    s.precision(9);
    s << "[" << v.x << "," << v.y << "," << v.z << "]";
    return s.str();
}

std::string material_json(const TestMaterial& m) {
    float strength = std::max({m.emission.x, m.emission.y, m.emission.z, 1.0f});
    std::ostringstream s;
    s.precision(9);
    s << "{\"pbrMetallicRoughness\":{\"baseColorFactor\":[" << m.base_color.x << ","
      << m.base_color.y << "," << m.base_color.z << ",1],\"metallicFactor\":" << m.metallic
      << ",\"roughnessFactor\":" << m.roughness << "},\"emissiveFactor\":" << vec(m.emission / strength)
      << ",\"doubleSided\":" << (m.double_sided ? "true" : "false") << ",\"extensions\":{"
      << "\"KHR_materials_emissive_strength\":{\"emissiveStrength\":" << strength << "}";
    if (m.lambert) s << ",\"KHR_materials_specular\":{\"specularFactor\":0}";
    if (m.transmission > 0.0f)
        s << ",\"KHR_materials_transmission\":{\"transmissionFactor\":" << m.transmission
          << "},\"KHR_materials_ior\":{\"ior\":" << m.ior << "}";
    if (m.thickness > 0.0f) {
        s << ",\"KHR_materials_volume\":{\"thicknessFactor\":" << m.thickness
          << ",\"attenuationColor\":" << vec(m.attenuation_color);
        if (m.attenuation_distance > 0.0f) s << ",\"attenuationDistance\":" << m.attenuation_distance;
        s << "}";
    }
    s << "}}";
    return s.str();
}

// The camera node's rotation: local -Z toward the target, +Y toward up.
glm::quat look_rotation(const TestCamera& c) {
    glm::vec3 back = glm::normalize(c.position - c.target);
    glm::vec3 right = glm::normalize(glm::cross(c.up, back));
    glm::vec3 up = glm::cross(back, right);
    return glm::quat_cast(glm::mat3(right, up, back));
}

}  // namespace

int TestScene::material(const TestMaterial& m) {
    m_materials.push_back(m);
    m_triangles.emplace_back();
    return int(m_materials.size()) - 1;
}

void TestScene::triangle(int material, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    auto& list = m_triangles.at(material);
    list.insert(list.end(), {a, b, c});
}

void TestScene::quad(int material, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    triangle(material, a, b, c);
    triangle(material, a, c, d);
}

void TestScene::sphere(int material, glm::vec3 center, float radius, int rings, bool inward) {
    auto point = [&](int ring, int seg) {
        float theta = float(M_PI) * ring / rings, phi = 2.0f * float(M_PI) * seg / (2 * rings);
        return center + radius * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                           std::sin(theta) * std::sin(phi));
    };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < 2 * rings; ++s) {
            glm::vec3 a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1), d = point(r, s + 1);
            // Outward winding is a, d, c, b seen from outside (theta grows downward); the
            // poles get one triangle per segment, not a degenerate pair.
            auto add = [&](glm::vec3 p, glm::vec3 q, glm::vec3 w) {
                if (inward) triangle(material, p, w, q);
                else triangle(material, p, q, w);
            };
            if (r > 0) add(a, d, c);
            if (r < rings - 1) add(a, c, b);
        }
}

std::string TestScene::to_json() const {
    std::vector<unsigned char> bytes;
    std::ostringstream views, accessors, meshes, nodes;
    size_t mesh_count = 0;
    for (size_t m = 0; m < m_triangles.size(); ++m) {
        const auto& tris = m_triangles[m];
        if (tris.empty()) continue;
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (auto p : tris) lo = glm::min(lo, p), hi = glm::max(hi, p);
        size_t offset = bytes.size();
        bytes.resize(offset + tris.size() * 12);
        std::memcpy(bytes.data() + offset, tris.data(), tris.size() * 12);
        std::string sep = mesh_count ? "," : "";
        views << sep << "{\"buffer\":0,\"byteOffset\":" << offset << ",\"byteLength\":" << tris.size() * 12 << "}";
        accessors << sep << "{\"bufferView\":" << mesh_count << ",\"componentType\":5126,\"count\":"
                  << tris.size() << ",\"type\":\"VEC3\",\"min\":" << vec(lo) << ",\"max\":" << vec(hi) << "}";
        meshes << sep << "{\"primitives\":[{\"attributes\":{\"POSITION\":" << mesh_count
               << "},\"material\":" << m << "}]}";
        nodes << sep << "{\"mesh\":" << mesh_count << "}";
        ++mesh_count;
    }
    std::ostringstream s;
    s.precision(9);
    s << "{\"asset\":{\"version\":\"2.0\"},"
      << "\"extensionsUsed\":[\"KHR_materials_emissive_strength\",\"KHR_materials_specular\"],"
      << "\"buffers\":[{\"byteLength\":" << bytes.size()
      << ",\"uri\":\"data:application/octet-stream;base64," << base64(bytes) << "\"}],"
      << "\"bufferViews\":[" << views.str() << "],\"accessors\":[" << accessors.str() << "],"
      << "\"meshes\":[" << meshes.str() << "],\"materials\":[";
    for (size_t m = 0; m < m_materials.size(); ++m) s << (m ? "," : "") << material_json(m_materials[m]);
    s << "],";
    std::string node_list = nodes.str();
    std::string roots;
    for (size_t i = 0; i < mesh_count + (m_has_camera ? 1 : 0); ++i) roots += (i ? "," : "") + std::to_string(i);
    if (m_has_camera) {
        glm::quat q = look_rotation(m_camera);
        s << "\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":" << m_camera.yfov
          << ",\"aspectRatio\":" << m_camera.aspect << ",\"znear\":0.001}}],";
        node_list += std::string(mesh_count ? "," : "") + "{\"camera\":0,\"translation\":" +
                     vec(m_camera.position) + ",\"rotation\":[" + std::to_string(q.x) + "," +
                     std::to_string(q.y) + "," + std::to_string(q.z) + "," + std::to_string(q.w) + "]}";
    }
    s << "\"nodes\":[" << node_list << "],\"scenes\":[{\"nodes\":[" << roots << "]}],\"scene\":0}";
    return s.str();
}

void TestScene::write(const std::string& path) const {
    std::ofstream out(path);
    out << to_json();
    if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace vkskel::test
