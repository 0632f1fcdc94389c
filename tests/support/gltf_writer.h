#pragma once
// Writes small glTF 2.0 test scenes (one mesh per material, a data: URI buffer, an optional
// perspective camera) so tests can build analytic scenes without committed files.
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vkskel::test {

struct TestMaterial {
    glm::vec3 base_color{0.8f};
    float metallic = 0.0f;
    float roughness = 1.0f;
    glm::vec3 emission{0.0f};     // emissiveFactor (values > 1 go to emissive_strength)
    bool lambert = true;          // KHR_materials_specular specularFactor 0
    bool double_sided = false;
    float transmission = 0.0f;    // KHR_materials_transmission (0: not written)
    float ior = 1.5f;             // KHR_materials_ior, written with transmission
    float thickness = 0.0f;       // KHR_materials_volume thicknessFactor (0: thin-walled)
    glm::vec3 attenuation_color{1.0f};
    float attenuation_distance = 0.0f;  // 0: infinite (no absorption)
};

struct TestCamera {
    glm::vec3 position{0.0f};
    glm::vec3 target{0.0f, 0.0f, -1.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float yfov = 0.8f;
    float aspect = 1.0f;
};

class TestScene {
public:
    // Adds a material; returns its index.
    int material(const TestMaterial& m);
    // A triangle, counter-clockwise seen from its front side.
    void triangle(int material, glm::vec3 a, glm::vec3 b, glm::vec3 c);
    // A quad a-b-c-d (counter-clockwise from the front).
    void quad(int material, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d);
    // A UV sphere whose triangles face outward (or inward).
    void sphere(int material, glm::vec3 center, float radius, int rings, bool inward);
    void camera(const TestCamera& c) { m_camera = c, m_has_camera = true; }

    std::string to_json() const;
    // Writes the scene to `path` (a .gltf file).
    void write(const std::string& path) const;

private:
    std::vector<TestMaterial> m_materials;
    std::vector<std::vector<glm::vec3>> m_triangles;  // per material, 3 per triangle
    TestCamera m_camera;
    bool m_has_camera = false;
};

}  // namespace vkskel::test
