// Camera choice for a loaded Scene: the framing default and --camera INDEX|NAME.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "host/scene_gltf.h"

namespace vkskel {

// Looks down -Z (the glTF viewing direction) from far enough along +Z that the bounding sphere
// fits the vertical field of view.
Camera default_camera(const Scene& scene) {
    Camera camera;
    camera.name = "default";
    const glm::vec3 center = scene.bounds.empty() ? glm::vec3(0.0f) : scene.bounds.center();
    float radius = scene.bounds.empty() ? 0.0f : 0.5f * glm::length(scene.bounds.extent());
    if (!(radius > 0.0f) || !std::isfinite(radius)) radius = 1.0f;
    const float distance = radius / std::sin(0.5f * camera.yfov);
    camera.position = center + glm::vec3(0.0f, 0.0f, distance);
    camera.forward = glm::vec3(0.0f, 0.0f, -1.0f);
    camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    camera.znear = 0.001f * radius;
    return camera;
}

namespace {

// "0 'Main', 1 'Side'": what --camera accepts, for the error message.
std::string camera_list(const Scene& scene) {
    std::string list;
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        list += (i ? ", " : "") + std::to_string(i) + " '" + scene.cameras[i].name + "'";
    return list;
}

}  // namespace

// An all-digit argument is an index; anything else is matched against node and camera names.
const Camera& choose_camera(const Scene& scene, const std::string& index_or_name) {
    const std::string where = scene.path.empty() ? "the scene" : scene.path;
    if (scene.cameras.empty())
        throw Error("--camera " + index_or_name + ": " + where + " has no cameras");
    const bool digits =
        !index_or_name.empty() && std::all_of(index_or_name.begin(), index_or_name.end(),
                                              [](char c) { return c >= '0' && c <= '9'; });
    if (digits) {
        size_t index = 0;
        const char* end = index_or_name.data() + index_or_name.size();
        const auto result = std::from_chars(index_or_name.data(), end, index);
        if (result.ec == std::errc() && result.ptr == end && index < scene.cameras.size())
            return scene.cameras[index];
    }
    for (const Camera& camera : scene.cameras)
        if (camera.name == index_or_name) return camera;
    for (const Camera& camera : scene.cameras)
        if (!camera.camera_name.empty() && camera.camera_name == index_or_name) return camera;
    throw Error("--camera " + index_or_name + ": no such camera in " + where +
                " (cameras: " + camera_list(scene) + ")");
}

}  // namespace vkskel
