#include "host/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "host/error.h"

namespace vkskel {
namespace {

// "cannot write 'path': reason" as a vkskel::Error.
[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw Error("cannot write '" + path + "': " + reason);
}

std::string errno_text() {
    return std::strerror(errno);
}

// A hidden name beside path that no other writer (thread or process) uses at the same time.
std::string temp_name(const std::string& path, unsigned attempt) {
    static std::atomic<unsigned> counter{0};
    std::filesystem::path p(path);
    std::string name = "." + p.filename().string() + ".tmp-" + std::to_string(getpid()) + "-" +
                       std::to_string(counter++) + "-" + std::to_string(attempt);
    return (p.parent_path() / name).string();
}

// Creates a new, empty temporary file beside path and returns its name.
std::string create_temp(const std::string& path) {
    for (unsigned attempt = 0; attempt < 100; ++attempt) {
        std::string temp = temp_name(path, attempt);
        int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            return temp;
        }
        if (errno != EEXIST) fail(path, errno_text());
    }
    fail(path, "no free temporary file name");
}

// Flushes the file's data to disk.
void sync_file(const std::string& path, const std::string& temp) {
    int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "temporary file vanished: " + errno_text());
    int rc = ::fsync(fd);
    int saved = errno;
    ::close(fd);
    if (rc != 0) fail(path, std::string("fsync failed: ") + std::strerror(saved));
}

// Flushes the directory entry of the rename; best effort (some file systems refuse).
void sync_directory(const std::string& path) {
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (dir.empty()) dir = ".";
    int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

void write_file_atomically(const std::string& path,
                           const std::function<void(const std::string& temp_path)>& write) {
    if (path.empty()) throw Error("cannot write a file with an empty name");
    std::string temp = create_temp(path);
    // Any failure from here on removes the temporary and leaves the target untouched.
    try {
        write(temp);
        sync_file(path, temp);
        if (std::rename(temp.c_str(), path.c_str()) != 0) fail(path, errno_text());
    } catch (...) {
        ::unlink(temp.c_str());
        throw;
    }
    sync_directory(path);
}

void write_text_atomically(const std::string& path, const std::string& text) {
    write_file_atomically(path, [&](const std::string& temp) {
        // Plain POSIX writes, so that a short write is an error and not silently dropped.
        int fd = ::open(temp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
        if (fd < 0) fail(path, errno_text());
        size_t done = 0;
        while (done < text.size()) {
            ssize_t n = ::write(fd, text.data() + done, text.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                std::string reason = n < 0 ? errno_text() : "short write";
                ::close(fd);
                fail(path, reason);
            }
            done += size_t(n);
        }
        if (::close(fd) != 0) fail(path, errno_text());
    });
}

}  // namespace vkskel
