// The common ground of GLSL 4.60 and C++20 + GLM. Every header in shaders/shared/
// includes this first and is written in the subset both languages accept:
//  - types: float, uint, int, bool, vec2/3/4, uvec2/3/4, mat3; no pointers, no references
//    but through INOUT/OUT; structs built by declaring a local and assigning fields;
//  - float literals with an f suffix (1.0f), uint literals with u (1u);
//  - C++-only code (static_asserts, helpers) under #ifdef __cplusplus.
#ifndef VKSKEL_SHARED_PRELUDE_H
#define VKSKEL_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#define SHARED_BEGIN            \
    namespace vkskel::shared {  \
    using namespace glm;        \
    using uint = std::uint32_t;
#define SHARED_END }
#define INOUT(T) T&
#define OUT(T) T&
#define SHARED_INLINE inline
#else
#define SHARED_BEGIN
#define SHARED_END
#define INOUT(T) inout T
#define OUT(T) out T
#define SHARED_INLINE
#endif

SHARED_BEGIN

const float PI = 3.14159265358979323846f;
const float INV_PI = 0.31830988618379067154f;
const float INV_2PI = 0.15915494309189533577f;
const float FLOAT_MAX = 3.402823466e+38f;
const uint INVALID_INDEX = 0xffffffffu;

SHARED_INLINE float sqr(float x) { return x * x; }
SHARED_INLINE float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }
SHARED_INLINE float luminance(vec3 c) { return dot(c, vec3(0.2126f, 0.7152f, 0.0722f)); }

SHARED_END

#endif
