#include "host/preview_camera.h"

#include <algorithm>
#include <cmath>

namespace vkskel {
namespace {

constexpr float kRadiansPerPixel = 0.005f;
constexpr float kMaxPitch = 1.55f;      // just short of straight up or down
constexpr float kDollyPerStep = 0.85f;  // distance factor per wheel step
constexpr float kFlySpeed = 0.5f;       // scene diagonals per second

const glm::vec3 kWorldUp{0.0f, 1.0f, 0.0f};

// The unit direction of yaw (about +Y, 0 = +Z) and pitch (up from the horizontal).
glm::vec3 direction(float yaw, float pitch) {
    return {std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)};
}

}  // namespace

CameraController::CameraController(const Camera& start, const Bounds& bounds)
    : m_start(start), m_camera(start) {
    m_scale = bounds.empty() ? 1.0f : std::max(glm::length(bounds.extent()), 1e-6f);
    // Orbit about the point of the camera's axis nearest the scene's centre (in front of it).
    float along = bounds.empty()
                      ? 0.0f
                      : glm::dot(bounds.center() - start.position, glm::normalize(start.forward));
    m_start_distance = along > 0.05f * m_scale ? along : 0.5f * m_scale;
    reset();
}

void CameraController::reset() {
    m_camera = m_start;
    glm::vec3 forward = glm::normalize(m_start.forward);
    m_distance = m_start_distance;
    m_target = m_start.position + forward * m_distance;
    m_yaw = std::atan2(forward.x, forward.z);
    m_pitch = std::asin(std::clamp(forward.y, -1.0f, 1.0f));
}

void CameraController::orbit(glm::vec2 pixels) {
    m_yaw -= pixels.x * kRadiansPerPixel;
    m_pitch = std::clamp(m_pitch + pixels.y * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
    place();
}

void CameraController::dolly(float steps) {
    m_distance = std::max(m_distance * std::pow(kDollyPerStep, steps), 1e-4f * m_scale);
    place();
}

void CameraController::fly(glm::vec3 axes, float seconds) {
    glm::vec3 forward = direction(m_yaw, m_pitch);
    glm::vec3 right = glm::normalize(glm::cross(forward, kWorldUp));
    glm::vec3 move = right * axes.x + kWorldUp * axes.y + forward * axes.z;
    m_target += move * (kFlySpeed * m_scale * seconds);
    place();
}

void CameraController::place() {
    glm::vec3 forward = direction(m_yaw, m_pitch);
    glm::vec3 right = glm::normalize(glm::cross(forward, kWorldUp));
    m_camera.forward = forward;
    m_camera.up = glm::cross(right, forward);
    m_camera.position = m_target - forward * m_distance;
}

}  // namespace vkskel
