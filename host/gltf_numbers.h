#pragma once
// Numbers of a glTF file checked for what vkskel makes of them; internal to vkskel_scene. The
// integer properties are checked on the JSON text before tinygltf reads it: tinygltf casts a
// reference such as "mesh": 4294967296 to int (mesh 0), reads "byteOffset": -12 as 0 and ignores
// a "mesh": "0" of the wrong type, each silently; required properties are checked in the same
// pass. Floats are checked as they are converted.
#include <cstddef>
#include <string>

namespace vkskel::gltf {

// Throws Error (naming the property, e.g. "nodes[3].mesh") when an index, count, offset, stride
// or enum of the glTF schema is not an integer in its range: references and enums in
// [0, 2^31 - 1], sizes in [0, 2^64 - 1], a buffer's byteLength at least 1, a byteStride in
// [4, 252]. Integers inside extension objects, which tinygltf keeps as int, must fit 32 bits.
// Also throws when an object lacks a property that the schema requires ("cameras[0].perspective
// has no "yfov""), which tinygltf reports without naming the element.
void check_properties(const char* json, size_t size);

// A number as messages show it (%g: 1e+39, not 40 digits).
std::string number_text(double value);

// A number from the file as a float: throws Error (`what` is ... ) unless it is finite and
// within the float range (1e39 is a finite double but an infinite float).
float finite_float(double value, const std::string& what);

}  // namespace vkskel::gltf
