#pragma once
// Validated reads of glTF accessors; internal to vkskel_scene (scene_gltf.cpp).
// Every offset, stride, count and index is checked against the buffers tinygltf holds before a
// byte is read, and every size against a MemoryBudget before anything is allocated. Problems
// throw vkskel::Error without the file name (load_scene adds it).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

namespace vkskel::gltf {

// The bytes the loader holds, checked against LoadOptions::max_bytes before each allocation.
class MemoryBudget {
public:
    explicit MemoryBudget(uint64_t limit) : m_limit(limit) {}
    // Accounts count x size bytes for `what`; throws Error when the sum would pass the limit.
    void take(uint64_t count, uint64_t size, const std::string& what);
    // Gives back `bytes` taken for a temporary that has been freed.
    void release(uint64_t bytes) { m_used -= bytes < m_used ? bytes : m_used; }
    uint64_t used() const { return m_used; }

private:
    uint64_t m_limit;
    uint64_t m_used = 0;
};

// The bytes of bufferView `index` after checking that it exists and lies inside its buffer.
std::span<const unsigned char> buffer_view(const tinygltf::Model& model, int index,
                                           const std::string& what);

// The element count of accessor `index` after checking that it exists.
size_t accessor_count(const tinygltf::Model& model, int index, const std::string& what);

// Reads accessor `index` as vectors V (glm::vec2, vec3 or vec4) of floats: normalized integers
// are mapped to [0, 1] or [-1, 1], other integers converted as they are, sparse substitution
// applied.
template <class V>
std::vector<V> read_vectors(const tinygltf::Model& model, int index, const std::string& what,
                            MemoryBudget& budget);

// Reads a SCALAR accessor of unsigned 8/16/32-bit integers (primitive indices).
std::vector<uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& what,
                                   MemoryBudget& budget);

}  // namespace vkskel::gltf
