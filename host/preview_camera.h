#pragma once
// The preview's camera controller: orbit about a target (left drag), dolly toward it (wheel),
// fly (WASD, Q down, E up). It starts at the scene's camera, exactly, and keeps +Y up once moved.
#include <glm/glm.hpp>

#include "host/scene.h"

namespace vkskel {

class CameraController {
public:
    // The target lies on the start camera's axis, at the point nearest the scene's centre.
    CameraController(const Camera& start, const Bounds& bounds);

    const Camera& camera() const { return m_camera; }

    void orbit(glm::vec2 pixels);             // drag in window pixels
    void dolly(float steps);                  // wheel steps: > 0 toward the target
    void fly(glm::vec3 axes, float seconds);  // x right, y up, z forward, each in [-1, 1]
    void reset();                             // back to the start camera

private:
    void place();  // the camera from target, distance, yaw and pitch

    Camera m_start, m_camera;
    float m_scale = 1;  // the scene's size (the diagonal of its bounds)
    glm::vec3 m_target{0.0f};
    float m_start_distance = 1, m_distance = 1, m_yaw = 0, m_pitch = 0;
};

}  // namespace vkskel
