#include "skeleton/graph.h"

#include <algorithm>

#include "skeleton/distance.h"

namespace vkskel::skeleton {

namespace {

// The present vertices, edges and squares of a thin complex, each sorted by index.
struct PresentCells {
    std::vector<uint32_t> by_dimension[3];
};

PresentCells collect_cells(const CellGrid& thin, WorkerPool& pool) {
    PerThread<PresentCells> partial(static_cast<size_t>(pool.size()));
    thin.for_each_present(pool, [&](int thread, uint32_t i) {
        const int d = CellGrid::dimension(i);
        if (d < 3) partial[thread].by_dimension[d].push_back(i);
    });
    // Threads own increasing ranges of blocks, so concatenation keeps the order.
    PresentCells all;
    for (int d = 0; d < 3; ++d) {
        for (size_t t = 0; t < partial.size(); ++t) {
            const std::vector<uint32_t>& part = partial[t].by_dimension[d];
            all.by_dimension[d].insert(all.by_dimension[d].end(), part.begin(), part.end());
        }
    }
    return all;
}

// Vertices that are a corner of some present square.
std::vector<uint32_t> square_corners(const CellGrid& thin, const std::vector<uint32_t>& squares) {
    std::vector<uint32_t> corners;
    corners.reserve(squares.size() * 4);
    for (uint32_t square : squares) {
        const CellNeighbours& table = thin.neighbours_of(square);
        // faces[0..1] and faces[2..3] are the ± moves along the two odd axes.
        for (int a = 0; a < 2; ++a) {
            for (int b = 2; b < 4; ++b)
                corners.push_back(static_cast<uint32_t>(square + table.faces[a] + table.faces[b]));
        }
    }
    std::sort(corners.begin(), corners.end());
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    return corners;
}

int32_t find_node(const std::vector<uint32_t>& node_cells, uint32_t cell) {
    auto it = std::lower_bound(node_cells.begin(), node_cells.end(), cell);
    return it != node_cells.end() && *it == cell ? static_cast<int32_t>(it - node_cells.begin())
                                                 : -1;
}

// Adjacency lists in CSR form from the edge list.
void build_adjacency(SkeletonGraph& graph) {
    graph.adjacency_start.assign(graph.nodes.size() + 1, 0);
    for (const auto& e : graph.edges)
        ++graph.adjacency_start[e[0] + 1], ++graph.adjacency_start[e[1] + 1];
    for (size_t n = 0; n < graph.nodes.size(); ++n)
        graph.adjacency_start[n + 1] += graph.adjacency_start[n];
    graph.adjacency.resize(graph.edges.size() * 2);
    std::vector<uint32_t> fill(graph.adjacency_start.begin(), graph.adjacency_start.end() - 1);
    for (const auto& e : graph.edges) {
        graph.adjacency[fill[e[0]]++] = e[1];
        graph.adjacency[fill[e[1]]++] = e[0];
    }
}

}  // namespace

SkeletonGraph build_graph(const CellGrid& thin, const VoxelGrid& grid,
                          const std::vector<uint16_t>& distance, WorkerPool& pool) {
    const PresentCells cells = collect_cells(thin, pool);
    const std::vector<uint32_t> in_squares = square_corners(thin, cells.by_dimension[2]);
    // Nodes: present vertices in no square.
    SkeletonGraph graph;
    std::vector<uint32_t> node_cells;
    for (uint32_t v : cells.by_dimension[0]) {
        if (std::binary_search(in_squares.begin(), in_squares.end(), v)) continue;
        node_cells.push_back(v);
        SkeletonNode node;
        node.vertex = thin.coords(v);
        node.position = grid.corner(glm::vec3(node.vertex / 2));
        node.distance = DistanceMaps::face_max(distance, grid.dims, node.vertex);
        node.radius = static_cast<float>(node.distance) * grid.voxel_size;
        graph.nodes.push_back(node);
    }
    // Edges: present 1-faces whose two vertices are nodes.
    for (uint32_t e : cells.by_dimension[1]) {
        const CellNeighbours& table = thin.neighbours_of(e);
        const int32_t a = find_node(node_cells, static_cast<uint32_t>(e + table.faces[0]));
        const int32_t b = find_node(node_cells, static_cast<uint32_t>(e + table.faces[1]));
        if (a >= 0 && b >= 0) graph.edges.push_back({a, b});
    }
    build_adjacency(graph);
    return graph;
}

}  // namespace vkskel::skeleton
