// vkskel_bench_skeleton: the skeleton pipeline on one synthetic volume at one size, one line
// of tab-separated timings per run (not a test). scripts/bench_skeleton.sh runs the table.
//   vkskel_bench_skeleton VOLUME SIZE [--online] [--squares] [--threads N] [--repeat N]
//                         [--void-out FILE.raw]
// VOLUME: boxes, rooms, torus, pillars, maze, blobs.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "skeleton/skeleton.h"
#include "skeleton/voxelize.h"
#include "tests/skeleton/scenes.h"
#include "tests/skeleton/volumes.h"

namespace {

using namespace vkskel::skeleton;

testing::Volume make(const std::string& name, int n) {
    if (name == "boxes") return testing::room_with_boxes(n);
    if (name == "rooms") return testing::two_rooms(n);
    if (name == "torus") return testing::room_with_torus(n);
    if (name == "pillars") return testing::four_pillars(n);
    if (name == "maze") return testing::corridor_maze(n);
    if (name == "blobs") return testing::random_blobs(n, 1, 24);
    std::fprintf(stderr, "unknown volume %s\n", name.c_str());
    std::exit(2);
}

// Seconds to voxelize a triangle room with boxes on the floor at n voxels (solid test and
// the selection of the camera's component), on the given threads.
double voxelize_seconds(int n, int threads) {
    std::vector<glm::vec3> tris;
    testing::add_box(tris, {0, 0, 0}, {4, 3, 4});
    testing::add_box(tris, {0.3f, 0, 0.3f}, {1.2f, 1, 1.2f});
    testing::add_box(tris, {2.0f, 0, 0.6f}, {3.6f, 1.2f, 2.0f});
    testing::add_box(tris, {1.0f, 0, 2.7f}, {2.0f, 0.7f, 3.6f});
    const auto start = std::chrono::steady_clock::now();
    const VoxelGrid grid = make_grid(tris, n);
    WorkerPool pool(threads);
    const std::vector<uint8_t> solid = voxelize_solid(grid, tris, pool);
    const VoidSelection selection =
        select_void(grid, solid, std::vector<glm::vec3>{{3.0f, 2.0f, 3.0f}});
    if (selection.void_voxels == 0) std::fprintf(stderr, "voxelize: no void\n");
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peak_mib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr,
                     "usage: %s VOLUME SIZE [--online] [--squares] [--threads N] [--repeat N] "
                     "[--void-out FILE]\n",
                     argv[0]);
        return 2;
    }
    const std::string name = argv[1];
    const int size = std::atoi(argv[2]);
    Options options;
    options.compute_betti = false;
    int repeat = 1;
    std::string void_out;
    bool cpu = false;
    for (int a = 3; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "--online")
            options.online = true;
        else if (arg == "--squares")
            options.max_over_squares = true;
        else if (arg == "--betti")
            options.compute_betti = true;
        else if (arg == "--cpu")
            cpu = true;
        else if (arg == "--threads" && a + 1 < argc)
            options.threads = std::atoi(argv[++a]);
        else if (arg == "--repeat" && a + 1 < argc)
            repeat = std::atoi(argv[++a]);
        else if (arg == "--void-out" && a + 1 < argc)
            void_out = argv[++a];
    }
    // The volume's void, built the way voxelization would leave it (timed as "voxelize").
    const auto start = std::chrono::steady_clock::now();
    const testing::Volume volume = make(name, size);
    const double make_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!void_out.empty()) {
        std::ofstream(void_out, std::ios::binary)
            .write(reinterpret_cast<const char*>(volume.void_mask.data()),
                   static_cast<std::streamsize>(volume.void_mask.size()));
    }
    const double voxelize = voxelize_seconds(size, options.threads);
    std::printf(
        "volume\tgrid\tvoid_"
        "voxels\tvoxelize\tcomplex\tdates\tdistance\tloc1\tcollapse\tgraph\tnode_"
        "grid\tskeleton\tnodes\tedges\titerations\tpeak_mib\tbetti\n");
    for (int r = 0; r < repeat; ++r) {
        const Result result = build_skeleton_from_void(volume.grid, volume.void_mask, options);
        const StageSeconds& t = cpu ? result.stats.cpu_seconds : result.stats.seconds;
        const glm::ivec3 d = result.grid.dims;
        std::printf(
            "%s\t%dx%dx%d\t%llu\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%.3f\t%zu\t%zu\t%"
            "u+%u\t%.0f\t%s\n",
            name.c_str(), d.x, d.y, d.z, static_cast<unsigned long long>(result.stats.void_voxels),
            voxelize, t.complex, t.dates, t.distance, t.loc1, t.collapse, t.graph, t.node_grid,
            t.skeleton, result.graph.nodes.size(), result.graph.edges.size(),
            result.stats.date_iterations, result.stats.thin_iterations, peak_mib(),
            options.compute_betti ? (std::to_string(result.stats.betti_skeleton.b[0]) + "," +
                                     std::to_string(result.stats.betti_skeleton.b[1]) + "," +
                                     std::to_string(result.stats.betti_skeleton.b[2]))
                                        .c_str()
                                  : "-");
    }
    std::fprintf(stderr, "(volume built in %.3f s)\n", make_seconds);
    return 0;
}
