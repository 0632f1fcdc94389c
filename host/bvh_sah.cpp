// The binned-SAH binary tree: see host/bvh_sah.h.
#include "host/bvh_sah.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <future>
#include <thread>

namespace vkskel::sah {
namespace {

// Build parameters. Costs are relative to one ray-triangle test. A range of n triangles is
// binned into n / kTrianglesPerBin bins, at least kMinBins and at most kMaxBins: 32 bins over
// a whole room cannot tell the floor from the bottoms of the spheres resting on it.
constexpr uint32_t kMinBins = 64;
constexpr uint32_t kMaxBins = 1024;
constexpr uint32_t kTrianglesPerBin = 16;
constexpr float kNodeCost = 1.0f;
constexpr float kTriangleCost = 1.0f;
// Subtrees at least this large are built on a second thread, down to kParallelDepth.
constexpr uint32_t kParallelMinTriangles = 1u << 14;
constexpr uint32_t kParallelDepth = 3;

// A triangle as the builder sorts it.
struct PrimRef {
    Box box;
    glm::vec3 centroid;
    uint32_t index;
};

// The cheapest binned split of a range: left is bins [0, bin) along axis.
struct SahSplit {
    int axis = -1;
    int bin = 0;
    uint32_t left_count = 0;
    float cost = FLT_MAX;
};

// The bin of a centroid along one axis, for a range with the given centroid bounds.
struct Binning {
    glm::vec3 origin;
    glm::vec3 scale;  // bins per unit; 0 on axes that cannot be binned
    int count;        // bins per axis

    int bin(glm::vec3 c, int axis) const {
        int b = int((c[axis] - origin[axis]) * scale[axis]);
        return std::clamp(b, 0, count - 1);
    }
};

uint32_t ceil_log2(uint32_t n) {
    return n <= 1 ? 0 : std::bit_width(n - 1);
}

// Whether a subtree of n triangles rooted at this depth can always keep its interior nodes
// within max_depth // (median splits from here on add at most ceil(log2 n) - 1 levels of interior
// nodes).
bool fits_depth(uint32_t depth, uint32_t n, uint32_t max_depth) {
    return depth + ceil_log2(n) <= max_depth + 1;
}

bool is_finite(glm::vec3 p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The triangles' bounds and centroids, in input order.
std::vector<PrimRef> make_prims(std::span<const glm::vec3> positions, uint32_t count) {
    std::vector<PrimRef> prims(count);
    for (uint32_t i = 0; i < count; ++i) {
        PrimRef& prim = prims[i];
        for (glm::vec3 p : corners(positions, i)) prim.box.grow(p);
        prim.centroid = 0.5f * (prim.box.lo + prim.box.hi);
        prim.index = i;
    }
    return prims;
}

// Builds binary subtrees over a shared array of PrimRefs; each builder owns the ranges it is
// given and appends the nodes it makes to its own array.
class Builder {
public:
    Builder(std::vector<PrimRef>& prims, uint32_t max_leaf, uint32_t max_depth)
        : m_prims(prims), m_max_leaf(max_leaf), m_max_depth(max_depth) {}

    // Builds [begin, end) rooted at this depth; returns the index of its root in nodes().
    uint32_t build(uint32_t begin, uint32_t end, uint32_t depth);
    std::vector<Node>& nodes() { return m_nodes; }

private:
    void measure(uint32_t begin, uint32_t end, Box& box, Box& centroids) const;
    SahSplit find_sah_split(uint32_t begin, uint32_t end, const Box& box, const Binning& binning);
    uint32_t split(uint32_t begin, uint32_t end, uint32_t depth, const Box& box,
                   const Box& centroids);
    uint32_t split_median(uint32_t begin, uint32_t end, const Box& centroids);
    void build_children(uint32_t node, uint32_t mid, uint32_t end, uint32_t depth);
    uint32_t append(const std::vector<Node>& nodes, uint32_t root);

    std::vector<PrimRef>& m_prims;
    uint32_t m_max_leaf;
    uint32_t m_max_depth;
    std::vector<Node> m_nodes;
    // find_sah_split's bins, kept between calls: bounds and triangle counts, axis by axis,
    // and one axis's right-hand areas.
    std::vector<Box> m_bin_box;
    std::vector<uint32_t> m_bin_count;
    std::vector<float> m_right_area;
};

// The bounds of the triangles and of their centroids.
void Builder::measure(uint32_t begin, uint32_t end, Box& box, Box& centroids) const {
    for (uint32_t i = begin; i < end; ++i) {
        box.grow(m_prims[i].box);
        centroids.grow(m_prims[i].centroid);
    }
}

// The bins of n triangles whose centroids have these bounds.
Binning make_binning(const Box& centroids, uint32_t n) {
    int count = int(std::clamp(n / kTrianglesPerBin, kMinBins, kMaxBins));
    Binning binning{centroids.lo, glm::vec3(0.0f), count};
    for (int axis = 0; axis < 3; ++axis) {
        float extent = centroids.hi[axis] - centroids.lo[axis];
        float scale = float(count) / extent;
        if (extent > 0.0f && std::isfinite(scale)) binning.scale[axis] = scale;
    }
    return binning;
}

SahSplit Builder::find_sah_split(uint32_t begin, uint32_t end, const Box& box,
                                 const Binning& binning) {
    // Count and bound the triangles per bin, on all three axes in one pass.
    size_t bins = size_t(binning.count);
    m_bin_box.assign(3 * bins, Box{});
    m_bin_count.assign(3 * bins, 0);
    for (uint32_t i = begin; i < end; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            size_t b = axis * bins + size_t(binning.bin(m_prims[i].centroid, axis));
            m_bin_box[b].grow(m_prims[i].box);
            ++m_bin_count[b];
        }
    }
    // Sweep each axis: right-hand areas from the top, then the cost of every plane.
    SahSplit best;
    float parent_area = box.half_area();
    uint32_t n = end - begin;
    m_right_area.resize(bins);
    float* right_area = m_right_area.data();
    for (int axis = 0; axis < 3; ++axis) {
        if (binning.scale[axis] == 0.0f) continue;
        const Box* bin_box = m_bin_box.data() + axis * bins;
        const uint32_t* bin_count = m_bin_count.data() + axis * bins;
        Box right;
        for (int b = binning.count - 1; b > 0; --b) {
            right.grow(bin_box[b]);
            right_area[b] = right.half_area();
        }
        Box left;
        uint32_t left_count = 0;
        for (int b = 1; b < binning.count; ++b) {
            left.grow(bin_box[b - 1]);
            left_count += bin_count[b - 1];
            if (left_count == 0 || left_count == n) continue;
            float area_cost =
                left.half_area() * float(left_count) + right_area[b] * float(n - left_count);
            float cost = kNodeCost +
                         kTriangleCost * (parent_area > 0.0f ? area_cost / parent_area : float(n));
            if (cost < best.cost) best = {axis, b, left_count, cost};
        }
    }
    return best;
}

// Splits at the middle of the centroids' order along their widest axis (any order if none).
uint32_t Builder::split_median(uint32_t begin, uint32_t end, const Box& centroids) {
    glm::vec3 extent = centroids.hi - centroids.lo;
    int axis =
        extent.x >= extent.y ? (extent.x >= extent.z ? 0 : 2) : (extent.y >= extent.z ? 1 : 2);
    uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        m_prims.begin() + begin, m_prims.begin() + mid, m_prims.begin() + end,
        [axis](const PrimRef& a, const PrimRef& b) { return a.centroid[axis] < b.centroid[axis]; });
    return mid;
}

// Partitions [begin, end) for two children and returns where the second starts, or end for
// a leaf. SAH decides, unless the tree would grow deeper than the traversal stack.
uint32_t Builder::split(uint32_t begin, uint32_t end, uint32_t depth, const Box& box,
                        const Box& centroids) {
    uint32_t n = end - begin;
    if (n <= 1) return end;
    Binning binning = make_binning(centroids, n);
    SahSplit sah = find_sah_split(begin, end, box, binning);
    bool leaf_is_cheaper = kTriangleCost * float(n) <= sah.cost;
    if (n <= m_max_leaf && leaf_is_cheaper) return end;
    bool sah_fits = fits_depth(depth + 1, sah.left_count, m_max_depth) &&
                    fits_depth(depth + 1, n - sah.left_count, m_max_depth);
    if (sah.axis < 0 || !sah_fits) return split_median(begin, end, centroids);
    auto first = m_prims.begin() + begin;
    auto mid = std::partition(first, m_prims.begin() + end, [&](const PrimRef& prim) {
        return binning.bin(prim.centroid, sah.axis) < sah.bin;
    });
    return uint32_t(mid - m_prims.begin());
}

uint32_t Builder::build(uint32_t begin, uint32_t end, uint32_t depth) {
    uint32_t node = uint32_t(m_nodes.size());
    m_nodes.emplace_back();
    Box centroids;
    measure(begin, end, m_nodes[node].box, centroids);
    uint32_t mid = split(begin, end, depth, m_nodes[node].box, centroids);
    m_nodes[node].first_or_left = begin;
    if (mid == end)
        m_nodes[node].count = end - begin;
    else
        build_children(node, mid, end, depth);
    return node;
}

// Builds both halves of a node whose range starts at first_or_left (the second half on
// another thread when both are large) and links them to it.
void Builder::build_children(uint32_t node, uint32_t mid, uint32_t end, uint32_t depth) {
    uint32_t begin = m_nodes[node].first_or_left;
    bool parallel = depth < kParallelDepth && mid - begin >= kParallelMinTriangles &&
                    end - mid >= kParallelMinTriangles && std::thread::hardware_concurrency() > 1;
    uint32_t left = 0;
    uint32_t right = 0;
    if (parallel) {
        Builder other(m_prims, m_max_leaf, m_max_depth);
        auto task =
            std::async(std::launch::async, [&] { return other.build(mid, end, depth + 1); });
        left = build(begin, mid, depth + 1);
        uint32_t other_root = task.get();
        right = append(other.m_nodes, other_root);
    } else {
        left = build(begin, mid, depth + 1);
        right = build(mid, end, depth + 1);
    }
    m_nodes[node].first_or_left = left;
    m_nodes[node].right = right;
}

// Appends nodes built by another builder, renumbering their links; returns the root's index.
uint32_t Builder::append(const std::vector<Node>& nodes, uint32_t root) {
    uint32_t offset = uint32_t(m_nodes.size());
    for (Node node : nodes) {
        if (!node.leaf()) node.first_or_left += offset, node.right += offset;
        m_nodes.push_back(node);
    }
    return root + offset;
}

}  // namespace

// The triangle's corners, collapsed to the origin when any is not finite.
std::array<glm::vec3, 3> corners(std::span<const glm::vec3> positions, size_t triangle) {
    std::array<glm::vec3, 3> v = {positions[3 * triangle], positions[3 * triangle + 1],
                                  positions[3 * triangle + 2]};
    if (!is_finite(v[0]) || !is_finite(v[1]) || !is_finite(v[2])) v = {};
    return v;
}

Tree build_tree(std::span<const glm::vec3> positions, uint32_t max_leaf, uint32_t max_depth) {
    uint32_t count = uint32_t(positions.size() / 3);
    std::vector<PrimRef> prims = make_prims(positions, count);
    Builder builder(prims, max_leaf, max_depth);
    Tree tree;
    tree.root = builder.build(0, count, 0);
    tree.nodes = std::move(builder.nodes());
    tree.order.reserve(count);
    for (const PrimRef& prim : prims) tree.order.push_back(prim.index);
    return tree;
}

}  // namespace vkskel::sah
