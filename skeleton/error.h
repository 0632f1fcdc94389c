#pragma once
// The skeleton library's one exception type: bad input a user can cause (an empty scene, a
// resolution too large for the machine, a seed outside every empty component). The message
// is one line; the host turns it into vkskel::Error.
#include <stdexcept>
#include <string>

namespace vkskel::skeleton {

class SkeletonError : public std::runtime_error {
public:
    enum class Kind { bad_input, too_large, seed_outside };

    SkeletonError(Kind kind, const std::string& message, int seed = -1)
        : std::runtime_error(message), m_kind(kind), m_seed(seed) {}

    Kind kind() const { return m_kind; }
    // The index of the seed that lies in no empty component (Kind::seed_outside), else -1.
    int seed() const { return m_seed; }

private:
    Kind m_kind;
    int m_seed;
};

}  // namespace vkskel::skeleton
