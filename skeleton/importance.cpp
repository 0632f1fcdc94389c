#include "skeleton/importance.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <thread>

namespace vkskel::skeleton {
namespace {

const float INFINITE_COST = std::numeric_limits<float>::infinity();

// Runs body(i) for i in [0, count) on `threads` threads (0: all hardware threads).
void parallel_for(size_t count, int threads, const std::function<void(size_t)>& body) {
    size_t n = threads > 0 ? size_t(threads) : std::max(1u, std::thread::hardware_concurrency());
    n = std::min(n, std::max<size_t>(count, 1));
    std::vector<std::thread> pool;
    for (size_t t = 0; t < n; ++t)
        pool.emplace_back([&, t] {
            for (size_t i = t; i < count; i += n) body(i);
        });
    for (auto& thread : pool) thread.join();
}

}  // namespace

int32_t light_node(const SkeletonGraph& graph, glm::vec3 light, const Visibility& visible) {
    std::vector<int32_t> order(graph.nodes.size());
    std::iota(order.begin(), order.end(), 0);
    auto distance = [&](int32_t n) { return glm::distance(graph.nodes[n].position, light); };
    std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return distance(a) < distance(b); });
    for (int32_t n : order)
        if (visible(light, graph.nodes[n].position)) return n;
    return -1;
}

ShortestPaths importance_tree(const SkeletonGraph& graph, int32_t root, const Visibility& visible) {
    size_t count = graph.nodes.size();
    ShortestPaths paths{std::vector<int32_t>(count, -1), std::vector<float>(count, INFINITE_COST)};
    // The cost of stepping onto each node: whether the root sees it.
    std::vector<float> step(count);
    glm::vec3 origin = graph.nodes[root].position;
    for (size_t n = 0; n < count; ++n)
        step[n] = visible(origin, graph.nodes[n].position) ? VISIBLE_STEP_COST : HIDDEN_STEP_COST;
    using Entry = std::pair<float, int32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> frontier;
    paths.cost[root] = 0.0f;
    frontier.push({0.0f, root});
    while (!frontier.empty()) {
        auto [cost, node] = frontier.top();
        frontier.pop();
        if (cost > paths.cost[node]) continue;
        for (int32_t next : graph.neighbours(node)) {
            float through = cost + step[next];
            if (through >= paths.cost[next]) continue;
            paths.cost[next] = through;
            paths.predecessor[next] = node;
            frontier.push({through, next});
        }
    }
    return paths;
}

glm::vec3 importance_point(const SkeletonGraph& graph, const ShortestPaths& paths, int32_t node,
                           const Visibility& visible) {
    glm::vec3 from = graph.nodes[node].position;
    glm::vec3 sum = from;
    int collected = 1;
    for (int32_t next = paths.predecessor[node]; next >= 0; next = paths.predecessor[next]) {
        if (!visible(from, graph.nodes[next].position)) break;
        sum += graph.nodes[next].position;
        ++collected;
    }
    return sum / float(collected);
}

ImportancePoints compute_importance(const SkeletonGraph& graph, const std::vector<glm::vec3>& lights,
                                    const Visibility& visible, int threads) {
    ImportancePoints result;
    size_t nodes = graph.nodes.size();
    result.light_count = uint32_t(lights.size());
    result.points.assign(nodes * lights.size(), glm::vec3(0.0f));
    result.valid.assign(nodes * lights.size(), 0);
    result.sees_light.assign(nodes * lights.size(), 0);
    for (size_t l = 0; l < lights.size(); ++l) {
        int32_t root = nodes ? light_node(graph, lights[l], visible) : -1;
        result.light_nodes.push_back(root);
        if (root < 0) continue;
        ShortestPaths paths = importance_tree(graph, root, visible);
        // Each node's point depends only on the tree: independent work, on every core.
        parallel_for(nodes, threads, [&](size_t n) {
            if (paths.cost[n] == INFINITE_COST) return;
            size_t i = n * lights.size() + l;
            result.points[i] = importance_point(graph, paths, int32_t(n), visible);
            result.valid[i] = 1;
            result.sees_light[i] = visible(graph.nodes[n].position, lights[l]) ? 1 : 0;
        });
    }
    return result;
}

}  // namespace vkskel::skeleton
