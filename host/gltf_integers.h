#pragma once
// The integer-valued properties of a glTF JSON text, checked before tinygltf reads them:
// tinygltf casts a reference such as "mesh": 4294967296 to int (mesh 0), reads "byteOffset": -12
// as 0 and ignores a "mesh": "0" of the wrong type, each silently. Internal to vkskel_scene.
#include <cstddef>

namespace vkskel::gltf {

// Throws Error (naming the property, e.g. "nodes[3].mesh") when an index, count, offset, stride
// or enum of the glTF schema is not an integer in its range: references and enums in
// [0, 2^31 - 1], sizes in [0, 2^64 - 1], a buffer's byteLength at least 1, a byteStride in
// [4, 252]. Integers inside extension objects, which tinygltf keeps as int, must fit 32 bits.
void check_integers(const char* json, size_t size);

}  // namespace vkskel::gltf
