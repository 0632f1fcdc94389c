#pragma once
// The power of a KHR_lights_punctual light (watts, as luminance), which next-event estimation
// chooses lights in proportion to and skeleton guidance weights its lobes by. Intensities are
// radiant intensity (candela read as W/sr) and irradiance (lux read as W/m^2), no 683 factor.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "host/scene.h"

namespace vkskel {

inline double luminance_of(glm::vec3 c) {
    return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
}

// The spot attenuation's scale and offset (KHR_lights_punctual): clamp(cos scale + offset, 0,
// 1)^2, where cos is the angle from the spot's axis; 1 inside the inner cone, 0 outside the
// outer one. The spread is kept at 0.001 at least, as the extension's sample code does.
inline glm::vec2 spot_cone(float inner_cone, float outer_cone) {
    float cos_outer = std::cos(outer_cone);
    float scale = 1.0f / std::max(0.001f, std::cos(inner_cone) - cos_outer);
    return {scale, -cos_outer * scale};
}

// The integral of the spot attenuation over the cosine, from -1 to 1: the power of a spot of
// unit intensity is 2 pi times it. With d = 1 / scale and c = cos outer, the attenuation rises
// as ((cos - c) / d)^2 up to c + d and is 1 above.
inline double spot_cosine_integral(float inner_cone, float outer_cone) {
    double c = std::cos(double(outer_cone));
    double d = 1.0 / double(spot_cone(inner_cone, outer_cone).x);
    if (c + d <= 1.0) return 1.0 - c - 2.0 * d / 3.0;
    return std::pow(1.0 - c, 3.0) / (3.0 * d * d);
}

// Point: 4 pi I; spot: 2 pi I times the cone's integral; directional: E pi r^2 over the disk
// of the scene's bounding sphere (radius `scene_radius`).
inline double punctual_power(const PunctualLight& light, double scene_radius) {
    double intensity = double(light.intensity) * luminance_of(light.color);
    switch (light.type) {
        case PunctualType::Point:
            return 4.0 * std::numbers::pi * intensity;
        case PunctualType::Spot:
            return 2.0 * std::numbers::pi * intensity *
                   spot_cosine_integral(light.inner_cone, light.outer_cone);
        case PunctualType::Directional:
            return std::numbers::pi * scene_radius * scene_radius * intensity;
    }
    return 0.0;
}

}  // namespace vkskel
