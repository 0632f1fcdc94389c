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

// A glTF sampler: wrap modes and the magnification filter (minification is bilinear too: the
// renderer has no mip chain; pixel filtering over many samples averages the texture).
enum class Wrap : uint32_t { Repeat = 0, ClampToEdge = 1, MirroredRepeat = 2 };

struct Sampler {
    Wrap wrap_s = Wrap::Repeat;
    Wrap wrap_t = Wrap::Repeat;
    bool nearest = false;          // magFilter NEAREST; bilinear otherwise
};

// A decoded image: 8-bit RGBA, rows top to bottom (glTF uv (0,0) is the top-left texel).
struct TextureImage {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba;     // width x height x 4
};

// A material's textureInfo: which image, sampled how, through which uv set and transform.
struct TextureRef {
    int32_t image = -1;            // index into Scene::images; -1 = no texture
    Sampler sampler;
    uint32_t texcoord = 0;         // TEXCOORD_n (0 or 1)
    // KHR_texture_transform as a 3x3 matrix: uv' = transform * (u, v, 1).
    glm::mat3 transform{1.0f};
    bool present() const { return image >= 0; }
};

enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };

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
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha_cutoff = 0.5f;
    // KHR_materials_transmission / _volume: thin-walled unless a volume gives a thickness.
    float transmission = 0.0f;
    float thickness = 0.0f;        // thicknessFactor; 0 = thin-walled
    glm::vec3 attenuation_color{1.0f};
    float attenuation_distance = 1e30f;  // +inf in glTF terms: no absorption
    float normal_scale = 1.0f;     // normalTexture.scale
    TextureRef base_color_texture;         // sRGB; rgb x base_color, a x alpha
    TextureRef metallic_roughness_texture; // linear; B x metallic, G x roughness
    TextureRef emissive_texture;           // sRGB; x emission
    TextureRef normal_texture;             // linear, tangent space
    TextureRef transmission_texture;       // linear; R x transmission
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
    std::vector<glm::vec2> uvs;        // per vertex: TEXCOORD_0 (0 when absent)
    std::vector<glm::vec2> uvs1;       // per vertex: TEXCOORD_1 (0 when absent)
    // Per vertex, world space: xyz unit tangent (along +u, orthogonal to the normal), w = bitangent
    // sign (+1 or -1): bitangent = w * cross(normal, xyz), pointing along -v (up the image). From
    // TANGENT, or generated from the uv set of the material's normal texture, else any unit
    // tangent orthogonal to the normal with w = +1 (host/scene_tangents.h).
    std::vector<glm::vec4> tangents;
    std::vector<uint32_t> material_ids;  // per triangle
    std::vector<uint32_t> primitive_ids; // per triangle: the glTF primitive instance it came from
    uint32_t primitive_count = 0;
    std::vector<Material> materials;     // never empty after loading (a default is added)
    std::vector<Camera> cameras;         // world space, in glTF node order
    std::vector<PunctualLight> lights;
    std::vector<TextureImage> images;          // decoded, referenced by materials' TextureRefs
    Bounds bounds;
    size_t degenerate_triangles = 0;     // skipped while loading

    size_t triangle_count() const { return material_ids.size(); }
};

}  // namespace vkskel
