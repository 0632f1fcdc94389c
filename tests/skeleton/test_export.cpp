// Exports: PLY text, raw grids, the stats object, atomic writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "skeleton/export.h"
#include "skeleton/skeleton.h"
#include "volumes.h"

namespace vkskel::skeleton {
namespace {

std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(Export, PlyHasVerticesAndEdges) {
    SkeletonGraph g;
    g.nodes.resize(2);
    g.nodes[0].position = {1.0f, 2.0f, 3.0f};
    g.nodes[1].position = {1.5f, 2.0f, 3.0f};
    g.edges.push_back({0, 1});
    const std::string text = ply_text(g);
    EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u);
    EXPECT_NE(text.find("element vertex 2\nproperty float x\nproperty float y\nproperty float z\n"),
              std::string::npos);
    EXPECT_NE(text.find("element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n1 "
                        "2 3\n1.5 2 3\n0 1\n"),
              std::string::npos);
}

TEST(Export, FilesAreWrittenWholeAndAtomically) {
    const testing::Volume v = testing::two_rooms(16);
    const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vkskel_test_export";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    write_void_raw((dir / "void.raw").string(), r);
    write_complex_raw((dir / "complex.raw").string(), r);
    write_ply((dir / "s.ply").string(), r.graph);
    EXPECT_EQ(std::filesystem::file_size(dir / "void.raw"), r.grid.voxel_count());
    const glm::ivec3 k = 2 * r.grid.dims + 1;
    EXPECT_EQ(std::filesystem::file_size(dir / "complex.raw"),
              static_cast<uintmax_t>(k.x) * k.y * k.z);
    // The raw complex: 1 where a face is present, with voxel (i,j,k) at (2i+1, 2j+1, 2k+1).
    const std::string raw = read(dir / "complex.raw");
    size_t present = 0;
    for (char c : raw) present += c == 1;
    const std::array<uint64_t, 4> counts =
        r.complex.count_by_dimension(*std::make_unique<WorkerPool>(1));
    EXPECT_EQ(present, counts[0] + counts[1] + counts[2] + counts[3]);
    const std::string voids = read(dir / "void.raw");
    EXPECT_EQ(voids[v.grid.index(3, 3, 3)], 1);
    EXPECT_EQ(voids[0], 0);
    EXPECT_EQ(read(dir / "s.ply"), ply_text(r.graph));
    // Only the targets are left: no temporary file.
    size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        files += entry.is_regular_file();
    EXPECT_EQ(files, 3u);
    // An unwritable target fails with one line naming it.
    try {
        write_ply((dir / "missing" / "s.ply").string(), r.graph);
        FAIL();
    } catch (const SkeletonError& e) {
        EXPECT_NE(std::string(e.what()).find("missing/s.ply"), std::string::npos);
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
    std::filesystem::remove_all(dir);
}

TEST(Export, StatsObjectHasTheDesignKeys) {
    const testing::Volume v = testing::two_rooms(16);
    const Result r = build_skeleton_from_void(v.grid, v.void_mask, Options{});
    const std::string json = stats_json_object(r);
    for (const char* key : {"\"grid\": [16, 8, 8]", "\"origin\": [",
                            "\"voxel_size\": ", "\"void_voxels\": ", "\"nodes\": ", "\"edges\": ",
                            "\"betti_void\": [1, 0, 0]", "\"betti_skeleton\": [1, 0, 0]"}) {
        EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
    }
}

}  // namespace
}  // namespace vkskel::skeleton
