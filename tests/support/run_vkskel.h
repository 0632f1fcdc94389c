#pragma once
// Runs the vkskel program as a user would, with the validation layers on, and collects its
// exit status and stderr; plus temporary directories for the files it writes.
#include <filesystem>
#include <string>

namespace vkskel::test {

struct RunResult {
    int exit_code = -1;
    std::string stderr_text;
    std::string stdout_text;
};

// `vkskel ARGS` (ARGS as a shell would split them). Validation is added unless `validate` is
// false; a validation message makes vkskel exit non-zero.
RunResult run_vkskel(const std::string& args, bool validate = true);

// A fresh empty directory under the system temp dir, removed when the object goes.
class TempDir {
public:
    TempDir();
    ~TempDir();
    const std::filesystem::path& path() const { return m_path; }
    std::string file(const std::string& name) const { return (m_path / name).string(); }

private:
    std::filesystem::path m_path;
};

// The number of lines in `text` (a final line without a newline counts).
int line_count(const std::string& text);

}  // namespace vkskel::test
