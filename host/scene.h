#pragma once
// The scene as the host holds it after loading: world-space triangle soup, materials,
// cameras, lights. Produced by scene_gltf, consumed by bvh, skeleton and upload.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel {

struct Bounds {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};
    void extend(glm::vec3 p) { min = glm::min(min, p), max = glm::max(max, p); }
    bool empty() const { return min.x > max.x; }
    glm::vec3 center() const { return 0.5f * (min + max); }
    glm::vec3 extent() const { return max - min; }
};

struct Material {
    std::string name;
    glm::vec3 base_color{1.0f};
    float alpha = 1.0f;
    float metallic = 1.0f;
    float roughness = 1.0f;        // perceptual, as in glTF
    glm::vec3 emission{0.0f};      // emissiveFactor x emissive_strength
    float specular = 1.0f;         // KHR_materials_specular specularFactor
    glm::vec3 specular_color{1.0f};
    float ior = 1.5f;
    bool double_sided = false;
    bool is_emissive() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
};

struct Camera {
    std::string name;              // the node's name, else the glTF camera's, else "camera N"
    glm::vec3 position{0.0f};
    glm::vec3 forward{0, 0, -1};   // unit
    glm::vec3 up{0, 1, 0};         // unit, orthogonal to forward
    float yfov = 0.8f;             // radians
    float aspect = 0.0f;           // width / height; 0 when the file gives none
    float znear = 0.0f;            // 0 when the file gives none
    std::string camera_name;       // the glTF camera's own name (may be empty)
};

enum class PunctualType { Point, Spot, Directional };

struct PunctualLight {
    std::string name;
    PunctualType type = PunctualType::Point;
    glm::vec3 position{0.0f};
    glm::vec3 direction{0, 0, -1}; // the direction the light shines (spot, directional)
    glm::vec3 color{1.0f};
    float intensity = 1.0f;        // candela (point, spot) or lux (directional)
    float inner_cone = 0.0f;
    float outer_cone = 0.785398f;
};

// Triangle soup: triangle t has vertices 3t, 3t+1, 3t+2 in positions/normals/uvs.
struct Scene {
    std::string path;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // per vertex, world space, unit (flat when absent)
    std::vector<glm::vec2> uvs;        // per vertex (0 when absent)
    std::vector<uint32_t> material_ids;  // per triangle
    std::vector<uint32_t> primitive_ids; // per triangle: the glTF primitive instance it came from
    uint32_t primitive_count = 0;
    std::vector<Material> materials;     // never empty after loading (a default is added)
    std::vector<Camera> cameras;         // world space, in glTF node order
    std::vector<PunctualLight> lights;
    Bounds bounds;
    size_t degenerate_triangles = 0;     // skipped while loading

    size_t triangle_count() const { return material_ids.size(); }
};

}  // namespace vkskel
