#include "host/gltf_accessor.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "host/error.h"

namespace vkskel::gltf {
namespace {

// An accessor's bytes after validation: element i starts at data + i * stride.
struct Layout {
    const unsigned char* data = nullptr;  // null: every element is zero (no bufferView)
    size_t count = 0;
    size_t stride = 0;
    int components = 0;
    int component_type = 0;
    size_t component_size = 0;
    bool normalized = false;
};

// A bufferView's bytes after checking that they lie inside their buffer.
struct ViewBytes {
    const unsigned char* data = nullptr;
    size_t length = 0;
    size_t stride = 0;  // 0: tightly packed
};

// a x b into product; false when it does not fit in 64 bits.
bool multiply(uint64_t a, uint64_t b, uint64_t& product) {
    return !__builtin_mul_overflow(a, b, &product);
}

// a + b with the same overflow check.
bool add(uint64_t a, uint64_t b, uint64_t& sum) {
    return !__builtin_add_overflow(a, b, &sum);
}

// Bytes per component of the glTF component types (DOUBLE is not glTF: refused).
size_t component_size(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

// Components per element of the vector types the loader reads (matrices are never read).
int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;
    }
}

// The glTF spelling of a component count, for messages.
const char* type_name(int components) {
    static const char* const names[] = {"?", "SCALAR", "VEC2", "VEC3", "VEC4"};
    return names[components >= 1 && components <= 4 ? components : 0];
}

// Checks that bufferView `index` exists and lies inside its buffer.
ViewBytes view_bytes(const tinygltf::Model& model, int index, const std::string& what) {
    if (index < 0 || size_t(index) >= model.bufferViews.size())
        throw Error(what + " refers to bufferView " + std::to_string(index) +
                    ", which does not exist");
    const tinygltf::BufferView& view = model.bufferViews[size_t(index)];
    const std::string name = "bufferView " + std::to_string(index);
    if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
        throw Error(name + " refers to buffer " + std::to_string(view.buffer) +
                    ", which does not exist");
    const std::vector<unsigned char>& data = model.buffers[size_t(view.buffer)].data;
    uint64_t end = 0;
    if (!add(view.byteOffset, view.byteLength, end) || end > data.size())
        throw Error(name + " (bytes " + std::to_string(view.byteOffset) + " to " +
                    std::to_string(view.byteOffset) + "+" + std::to_string(view.byteLength) +
                    ") reaches past the end of buffer " + std::to_string(view.buffer) + " (" +
                    std::to_string(data.size()) + " bytes)");
    return {data.data() + view.byteOffset, view.byteLength, view.byteStride};
}

// Checks that `count` elements of `element` bytes, `stride` apart from `offset`, fit in `length`.
bool fits(uint64_t offset, uint64_t count, uint64_t stride, uint64_t element, uint64_t length) {
    if (count == 0) return offset <= length;
    uint64_t span = 0, end = 0;
    return multiply(count - 1, stride, span) && add(offset, span, end) && add(end, element, end) &&
           end <= length;
}

// Validates accessor `index` (type, component type, view, bounds) and returns where it lives.
Layout layout(const tinygltf::Model& model, int index, int components, const std::string& what) {
    const size_t count = accessor_count(model, index, what);
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    const std::string name = what + " (accessor " + std::to_string(index) + ")";
    Layout out;
    out.count = count;
    out.components = component_count(accessor.type);
    out.component_type = accessor.componentType;
    out.component_size = component_size(accessor.componentType);
    out.normalized = accessor.normalized;
    if (out.components != components) throw Error(name + " must be " + type_name(components));
    if (out.component_size == 0)
        throw Error(name + " has an invalid componentType " +
                    std::to_string(accessor.componentType));
    if (out.normalized && out.component_size > 2)
        throw Error(name + " is normalized but not 8- or 16-bit");
    const size_t element = out.component_size * size_t(components);
    out.stride = element;
    if (accessor.bufferView < 0) return out;
    const ViewBytes view = view_bytes(model, accessor.bufferView, name);
    if (view.stride != 0) out.stride = view.stride;
    if (out.stride < element)
        throw Error(name + ": byteStride " + std::to_string(out.stride) +
                    " is smaller than its element (" + std::to_string(element) + " bytes)");
    if (!fits(accessor.byteOffset, count, out.stride, element, view.length))
        throw Error(name + ": " + std::to_string(count) + " elements from byteOffset " +
                    std::to_string(accessor.byteOffset) + " reach past the end of bufferView " +
                    std::to_string(accessor.bufferView) + " (" + std::to_string(view.length) +
                    " bytes)");
    out.data = view.data + accessor.byteOffset;
    return out;
}

// One component as a double: raw integers, normalized integers per the glTF formulas, floats.
double component(const unsigned char* p, int type, bool normalized) {
    auto load = [p](auto value) {
        std::memcpy(&value, p, sizeof(value));
        return value;
    };
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const double v = load(int8_t());
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const double v = load(uint8_t());
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const double v = load(int16_t());
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const double v = load(uint16_t());
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_INT:
            return load(int32_t());
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return load(uint32_t());
        default:
            return load(float());
    }
}

// Decodes `count` elements of `layout` into out (components values each).
template <class T>
void decode(const Layout& layout, T* out) {
    const size_t n = size_t(layout.components);
    if (layout.data == nullptr) {
        std::fill(out, out + layout.count * n, T(0));
        return;
    }
    for (size_t i = 0; i < layout.count; ++i) {
        const unsigned char* element = layout.data + i * layout.stride;
        for (size_t c = 0; c < n; ++c)
            out[i * n + c] = T(component(element + c * layout.component_size, layout.component_type,
                                         layout.normalized));
    }
}

// The layout of a tightly packed sparse block inside bufferView `view` from `offset`.
Layout sparse_layout(const tinygltf::Model& model, int view_index, int offset, size_t count,
                     int components, int type, bool normalized, const std::string& what) {
    Layout out;
    out.count = count;
    out.components = components;
    out.component_type = type;
    out.component_size = component_size(type);
    out.normalized = normalized;
    out.stride = out.component_size * size_t(components);
    const ViewBytes view = view_bytes(model, view_index, what);
    if (offset < 0 || !fits(uint64_t(offset), count, out.stride, out.stride, view.length))
        throw Error(what + " reaches past the end of bufferView " + std::to_string(view_index));
    out.data = view.data + offset;
    return out;
}

// Replaces the elements that a sparse accessor lists by its substitute values.
template <class T>
void apply_sparse(const tinygltf::Model& model, int index, const Layout& base, T* out,
                  const std::string& name, MemoryBudget& budget) {
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || size_t(sparse.count) > base.count)
        throw Error(name + ": sparse count " + std::to_string(sparse.count) + " is not in 1.." +
                    std::to_string(base.count));
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        throw Error(name + ": sparse indices must be unsigned integers");
    const size_t count = size_t(sparse.count);
    const Layout indices =
        sparse_layout(model, sparse.indices.bufferView, sparse.indices.byteOffset, count, 1,
                      index_type, false, name + " sparse indices");
    const Layout values = sparse_layout(model, sparse.values.bufferView, sparse.values.byteOffset,
                                        count, base.components, base.component_type,
                                        base.normalized, name + " sparse values");
    budget.take(count, sizeof(uint32_t) + sizeof(T) * size_t(base.components), name);
    std::vector<uint32_t> targets(count);
    decode(indices, targets.data());
    std::vector<T> substitutes(count * size_t(base.components));
    decode(values, substitutes.data());
    const size_t n = size_t(base.components);
    for (size_t i = 0; i < count; ++i) {
        if (targets[i] >= base.count)
            throw Error(name + ": sparse index " + std::to_string(targets[i]) +
                        " is out of range (count " + std::to_string(base.count) + ")");
        std::copy_n(substitutes.data() + i * n, n, out + size_t(targets[i]) * n);
    }
}

// Reads accessor `index` into a vector of E, each element `components` values of T (E is T or
// a glm vector of `components` T), sparse applied: decoded in place, with no copy to convert.
template <class T, class E = T>
std::vector<E> read(const tinygltf::Model& model, int index, int components,
                    const std::string& what, MemoryBudget& budget) {
    constexpr size_t per_element = sizeof(E) / sizeof(T);
    static_assert(sizeof(E) == per_element * sizeof(T));
    const Layout base = layout(model, index, components, what);
    const std::string name = what + " (accessor " + std::to_string(index) + ")";
    // A zero-filled accessor (no bufferView) costs memory too: the budget decides first.
    budget.take(base.count, sizeof(T) * size_t(components), name);
    std::vector<E> out(base.count * size_t(components) / per_element);
    T* values = reinterpret_cast<T*>(out.data());
    decode(base, values);
    if (model.accessors[size_t(index)].sparse.isSparse)
        apply_sparse(model, index, base, values, name, budget);
    return out;
}

}  // namespace

// Accounts for an allocation before it happens.
void MemoryBudget::take(uint64_t count, uint64_t size, const std::string& what) {
    uint64_t bytes = 0, total = 0;
    if (!multiply(count, size, bytes) || !add(m_used, bytes, total) || total > m_limit)
        throw Error(
            what + " needs " +
            (bytes == 0 && count != 0 ? std::string("more than 2^64") : std::to_string(bytes)) +
            " bytes, more than the loader's memory limit of " + std::to_string(m_limit) + " bytes");
    m_used = total;
}

// Checks the accessor index itself; the element count is then what the file says.
size_t accessor_count(const tinygltf::Model& model, int index, const std::string& what) {
    if (index < 0 || size_t(index) >= model.accessors.size())
        throw Error(what + " refers to accessor " + std::to_string(index) +
                    ", which does not exist (the file has " +
                    std::to_string(model.accessors.size()) + ")");
    return model.accessors[size_t(index)].count;
}

// A bufferView's bytes (images in a GLB's BIN chunk).
std::span<const unsigned char> buffer_view(const tinygltf::Model& model, int index,
                                           const std::string& what) {
    const ViewBytes view = view_bytes(model, index, what);
    return {view.data, view.length};
}

// Floats for vertex attributes.
template <class V>
std::vector<V> read_vectors(const tinygltf::Model& model, int index, const std::string& what,
                            MemoryBudget& budget) {
    return read<float, V>(model, index, V::length(), what, budget);
}
template std::vector<glm::vec2> read_vectors(const tinygltf::Model&, int, const std::string&,
                                             MemoryBudget&);
template std::vector<glm::vec3> read_vectors(const tinygltf::Model&, int, const std::string&,
                                             MemoryBudget&);
template std::vector<glm::vec4> read_vectors(const tinygltf::Model&, int, const std::string&,
                                             MemoryBudget&);

// Unsigned integers for primitive indices.
std::vector<uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& what,
                                   MemoryBudget& budget) {
    accessor_count(model, index, what);
    const tinygltf::Accessor& accessor = model.accessors[size_t(index)];
    const int type = accessor.componentType;
    if ((type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
         type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
        accessor.normalized)
        throw Error(what + " (accessor " + std::to_string(index) +
                    ") must hold unsigned 8-, 16- or 32-bit integers");
    return read<uint32_t>(model, index, 1, what, budget);
}

}  // namespace vkskel::gltf
