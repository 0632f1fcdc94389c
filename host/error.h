#pragma once
// The one exception type for anything a user can cause (bad input, bad options, no device).
// main() catches it and prints its message as one line on stderr.
#include <stdexcept>
#include <string>

namespace vkskel {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace vkskel
