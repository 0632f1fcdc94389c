#include "support/run_vkskel.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <sys/wait.h>

namespace vkskel::test {
namespace {

std::string read_all(const std::filesystem::path& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

RunResult run_vkskel(const std::string& args, bool validate) {
    TempDir dir;
    std::string command = std::string(VKSKEL_BINARY) + " " + args + (validate ? " --validate" : "") +
                          " >" + dir.file("stdout") + " 2>" + dir.file("stderr") + " </dev/null";
    int status = std::system(command.c_str());
    RunResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.stderr_text = read_all(dir.file("stderr"));
    result.stdout_text = read_all(dir.file("stdout"));
    return result;
}

TempDir::TempDir() {
    std::random_device random;
    m_path = std::filesystem::temp_directory_path() / ("vkskel-test-" + std::to_string(random()));
    std::filesystem::create_directories(m_path);
}

TempDir::~TempDir() {
    std::error_code error;
    std::filesystem::remove_all(m_path, error);
}

int line_count(const std::string& text) {
    int lines = 0;
    for (char c : text) lines += c == '\n';
    return lines + (!text.empty() && text.back() != '\n');
}

}  // namespace vkskel::test
