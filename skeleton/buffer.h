#pragma once
// A fixed-size array that is not zero-filled on allocation: the big per-cell maps are written
// in full by a parallel pass right after, so zeroing them first would only cost time.
#include <cstddef>
#include <memory>

namespace vkskel::skeleton {

template <class T>
class Buffer {
public:
    Buffer() = default;
    explicit Buffer(size_t size) : m_data(new T[size]), m_size(size) {}

    T* data() { return m_data.get(); }
    const T* data() const { return m_data.get(); }
    size_t size() const { return m_size; }
    bool empty() const { return m_size == 0; }
    T& operator[](size_t i) { return m_data[i]; }
    const T& operator[](size_t i) const { return m_data[i]; }
    void reset() { m_data.reset(), m_size = 0; }

private:
    std::unique_ptr<T[]> m_data;
    size_t m_size = 0;
};

}  // namespace vkskel::skeleton
