#include "skeleton/export.h"

#include "skeleton/importance.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "skeleton/error.h"
#include "skeleton/skeleton.h"

namespace vkskel::skeleton {

namespace {

std::string json_triple(double a, double b, double c) {
    std::ostringstream out;
    out.precision(9);
    out << "[" << a << ", " << b << ", " << c << "]";
    return out.str();
}

std::string json_betti(const Betti& b) {
    return "[" + std::to_string(b.b[0]) + ", " + std::to_string(b.b[1]) + ", " +
           std::to_string(b.b[2]) + "]";
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw SkeletonError(SkeletonError::Kind::bad_input, "cannot write " + path + ": " + what);
}

}  // namespace

std::string ply_text(const SkeletonGraph& graph, const ImportancePoints* importance) {
    std::ostringstream out;
    out.precision(9);
    uint32_t lights = importance ? importance->light_count : 0;
    out << "ply\nformat ascii 1.0\ncomment vkskel curvilinear skeleton\n"
        << "element vertex " << graph.nodes.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n";
    for (uint32_t l = 0; l < lights; ++l) {
        std::string suffix = l ? std::to_string(l) : "";
        for (const char* axis : {"ix", "iy", "iz"}) out << "property float " << axis << suffix << '\n';
    }
    out << "element edge " << graph.edges.size()
        << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    for (size_t n = 0; n < graph.nodes.size(); ++n) {
        glm::vec3 p = graph.nodes[n].position;
        out << p.x << ' ' << p.y << ' ' << p.z;
        for (uint32_t l = 0; l < lights; ++l) {
            size_t i = n * lights + l;
            glm::vec3 q = importance->points[i];
            if (importance->valid[i]) out << ' ' << q.x << ' ' << q.y << ' ' << q.z;
            else out << " nan nan nan";
        }
        out << '\n';
    }
    for (const auto& e : graph.edges) out << e[0] << ' ' << e[1] << '\n';
    return out.str();
}

std::string stats_json_object(const Result& r) {
    const Stats& s = r.stats;
    std::ostringstream out;
    out.precision(9);
    out << "{\"grid\": [" << r.grid.dims.x << ", " << r.grid.dims.y << ", " << r.grid.dims.z
        << "], "
        << "\"origin\": " << json_triple(r.grid.origin.x, r.grid.origin.y, r.grid.origin.z) << ", "
        << "\"voxel_size\": " << r.grid.voxel_size << ", "
        << "\"void_voxels\": " << s.void_voxels << ", "
        << "\"dropped_components\": " << s.dropped_components << ", "
        << "\"dropped_voxels\": " << s.dropped_voxels << ", "
        << "\"nodes\": " << r.graph.nodes.size() << ", "
        << "\"edges\": " << r.graph.edges.size() << ", "
        << "\"loc1_edges\": " << s.loc1_edges << ", "
        << "\"iterations\": [" << s.date_iterations << ", " << s.thin_iterations << "]";
    if (s.betti_computed) {
        out << ", \"betti_void\": " << json_betti(s.betti_void)
            << ", \"betti_skeleton\": " << json_betti(s.betti_skeleton)
            << ", \"euler_void\": " << s.betti_void.euler
            << ", \"euler_skeleton\": " << s.betti_skeleton.euler;
    }
    out << "}";
    return out.str();
}

void write_file_atomically(const std::string& path, std::span<const uint8_t> bytes) {
    namespace fs = std::filesystem;
    // A temporary name beside the target, so the rename never crosses file systems.
    const fs::path target(path);
    std::random_device random;
    const fs::path temp = target.parent_path() /
                          ("." + target.filename().string() + ".tmp" + std::to_string(random()));
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) fail(path, std::strerror(errno));
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            std::error_code ignored;
            fs::remove(temp, ignored);
            fail(path, "write failed");
        }
    }
    std::error_code error;
    fs::rename(temp, target, error);
    if (error) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        fail(path, error.message());
    }
}

void write_file_atomically(const std::string& path, const std::string& text) {
    write_file_atomically(
        path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

void write_ply(const std::string& path, const SkeletonGraph& graph) {
    write_file_atomically(path, ply_text(graph));
}

void write_void_raw(const std::string& path, const Result& result) {
    write_file_atomically(path, std::span<const uint8_t>(result.void_mask));
}

void write_complex_raw(const std::string& path, const Result& result) {
    const std::vector<uint8_t> raw = result.complex.presence_raw();
    write_file_atomically(path, std::span<const uint8_t>(raw));
}

}  // namespace vkskel::skeleton
