// Binned-SAH BVH build (Wald 2007: centroids binned per axis, the cheapest plane by the surface
// area heuristic) of a binary tree, collapsed two levels at a time into the 4-wide quantised
// layout of shaders/shared/bvh.h; and the CPU traversal.
#include "host/bvh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <future>
#include <stdexcept>
#include <thread>

namespace vkskel {
namespace {

using shared::BvhNode;
using shared::BvhTriangle;

// Build parameters. Costs are relative to one ray-triangle test.
constexpr int kBinCount = 32;
constexpr float kNodeCost = 1.0f;
constexpr float kTriangleCost = 1.0f;
// The binary tree's interior nodes stay at most this deep, so that the 4-wide one (half as
// deep) never holds more than BVH_STACK_SIZE entries on the traversal stack.
constexpr uint32_t kMaxBinaryDepth = 2 * (shared::BVH_STACK_SIZE / 3) + 1;
// Subtrees at least this large are built on a second thread, down to kParallelDepth.
constexpr uint32_t kParallelMinTriangles = 1u << 14;
constexpr uint32_t kParallelDepth = 3;
// Child bounds grow by this much relative to each coordinate, plus an absolute amount.
constexpr float kPadRelative = 1.0f / float(1 << 20);
constexpr float kPadAbsolute = 1e-30f;

struct Box {
    glm::vec3 lo{FLT_MAX};
    glm::vec3 hi{-FLT_MAX};

    void grow(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void grow(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
    bool empty() const { return lo.x > hi.x; }
    float half_area() const {
        if (empty()) return 0.0f;
        glm::vec3 d = hi - lo;
        return d.x * d.y + d.y * d.z + d.z * d.x;
    }
};

// A triangle as the builder sorts it.
struct PrimRef {
    Box box;
    glm::vec3 centroid;
    uint32_t index;
};

// A node of the binary tree: a leaf (count > 0) with triangles [first, first + count), or an
// interior node with children left and right.
struct BinaryNode {
    Box box;
    uint32_t first_or_left = 0;
    uint32_t right = 0;
    uint32_t count = 0;

    bool leaf() const { return count > 0; }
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

    int bin(glm::vec3 c, int axis) const {
        int b = int((c[axis] - origin[axis]) * scale[axis]);
        return std::clamp(b, 0, kBinCount - 1);
    }
};

uint32_t ceil_log2(uint32_t n) { return n <= 1 ? 0 : std::bit_width(n - 1); }

// Whether a subtree of n triangles rooted at this depth can always stay within kMaxBinaryDepth
// (median splits from here on add at most ceil(log2 n) - 1 levels of interior nodes).
bool fits_depth(uint32_t depth, uint32_t n) { return depth + ceil_log2(n) <= kMaxBinaryDepth + 1; }

bool is_finite(glm::vec3 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

float pad_down(float x) { return x - (std::abs(x) * kPadRelative + kPadAbsolute); }
float pad_up(float x) { return x + (std::abs(x) * kPadRelative + kPadAbsolute); }

glm::vec3 pad_down(glm::vec3 p) { return {pad_down(p.x), pad_down(p.y), pad_down(p.z)}; }
glm::vec3 pad_up(glm::vec3 p) { return {pad_up(p.x), pad_up(p.y), pad_up(p.z)}; }

// The triangle's corners, collapsed to the origin when any is not finite.
std::array<glm::vec3, 3> corners(std::span<const glm::vec3> positions, size_t triangle) {
    std::array<glm::vec3, 3> v = {positions[3 * triangle], positions[3 * triangle + 1],
                                  positions[3 * triangle + 2]};
    if (!is_finite(v[0]) || !is_finite(v[1]) || !is_finite(v[2])) v = {};
    return v;
}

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
    explicit Builder(std::vector<PrimRef>& prims) : m_prims(prims) {}

    // Builds [begin, end) rooted at this depth; returns the index of its root in nodes().
    uint32_t build(uint32_t begin, uint32_t end, uint32_t depth);
    std::vector<BinaryNode>& nodes() { return m_nodes; }

private:
    void measure(uint32_t begin, uint32_t end, Box& box, Box& centroids) const;
    SahSplit find_sah_split(uint32_t begin, uint32_t end, const Box& box,
                            const Binning& binning) const;
    uint32_t split(uint32_t begin, uint32_t end, uint32_t depth, const Box& box,
                   const Box& centroids);
    uint32_t split_median(uint32_t begin, uint32_t end, const Box& centroids);
    void build_children(uint32_t node, uint32_t mid, uint32_t end, uint32_t depth);
    uint32_t append(const std::vector<BinaryNode>& nodes, uint32_t root);

    std::vector<PrimRef>& m_prims;
    std::vector<BinaryNode> m_nodes;
};

// The bounds of the triangles and of their centroids.
void Builder::measure(uint32_t begin, uint32_t end, Box& box, Box& centroids) const {
    for (uint32_t i = begin; i < end; ++i) {
        box.grow(m_prims[i].box);
        centroids.grow(m_prims[i].centroid);
    }
}

Binning make_binning(const Box& centroids) {
    Binning binning{centroids.lo, glm::vec3(0.0f)};
    for (int axis = 0; axis < 3; ++axis) {
        float extent = centroids.hi[axis] - centroids.lo[axis];
        float scale = float(kBinCount) / extent;
        if (extent > 0.0f && std::isfinite(scale)) binning.scale[axis] = scale;
    }
    return binning;
}

SahSplit Builder::find_sah_split(uint32_t begin, uint32_t end, const Box& box,
                                 const Binning& binning) const {
    // Count and bound the triangles per bin, on all three axes in one pass.
    std::array<std::array<Box, kBinCount>, 3> bin_box{};
    std::array<std::array<uint32_t, kBinCount>, 3> bin_count{};
    for (uint32_t i = begin; i < end; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
            int b = binning.bin(m_prims[i].centroid, axis);
            bin_box[axis][b].grow(m_prims[i].box);
            ++bin_count[axis][b];
        }
    }
    // Sweep each axis: right-hand areas from the top, then the cost of every plane.
    SahSplit best;
    float parent_area = box.half_area();
    uint32_t n = end - begin;
    for (int axis = 0; axis < 3; ++axis) {
        if (binning.scale[axis] == 0.0f) continue;
        std::array<float, kBinCount> right_area{};
        Box right;
        for (int b = kBinCount - 1; b > 0; --b) {
            right.grow(bin_box[axis][b]);
            right_area[b] = right.half_area();
        }
        Box left;
        uint32_t left_count = 0;
        for (int b = 1; b < kBinCount; ++b) {
            left.grow(bin_box[axis][b - 1]);
            left_count += bin_count[axis][b - 1];
            if (left_count == 0 || left_count == n) continue;
            float area_cost = left.half_area() * float(left_count) +
                              right_area[b] * float(n - left_count);
            float cost = kNodeCost + kTriangleCost * (parent_area > 0.0f ? area_cost / parent_area
                                                                          : float(n));
            if (cost < best.cost) best = {axis, b, left_count, cost};
        }
    }
    return best;
}

// Splits at the middle of the centroids' order along their widest axis (any order if none).
uint32_t Builder::split_median(uint32_t begin, uint32_t end, const Box& centroids) {
    glm::vec3 extent = centroids.hi - centroids.lo;
    int axis = extent.x >= extent.y ? (extent.x >= extent.z ? 0 : 2) : (extent.y >= extent.z ? 1 : 2);
    uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(m_prims.begin() + begin, m_prims.begin() + mid, m_prims.begin() + end,
                     [axis](const PrimRef& a, const PrimRef& b) {
                         return a.centroid[axis] < b.centroid[axis];
                     });
    return mid;
}

// Partitions [begin, end) for two children and returns where the second starts, or end for
// a leaf. SAH decides, unless the tree would grow deeper than the traversal stack.
uint32_t Builder::split(uint32_t begin, uint32_t end, uint32_t depth, const Box& box,
                        const Box& centroids) {
    uint32_t n = end - begin;
    if (n <= 1) return end;
    Binning binning = make_binning(centroids);
    SahSplit sah = find_sah_split(begin, end, box, binning);
    bool leaf_is_cheaper = kTriangleCost * float(n) <= sah.cost;
    if (n <= kBvhMaxLeafSize && leaf_is_cheaper) return end;
    bool sah_fits = fits_depth(depth + 1, sah.left_count) &&
                    fits_depth(depth + 1, n - sah.left_count);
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
    if (mid == end) {
        m_nodes[node].first_or_left = begin;
        m_nodes[node].count = end - begin;
    } else {
        m_nodes[node].first_or_left = begin;
        build_children(node, mid, end, depth);
    }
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
        Builder other(m_prims);
        auto task = std::async(std::launch::async, [&] { return other.build(mid, end, depth + 1); });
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
uint32_t Builder::append(const std::vector<BinaryNode>& nodes, uint32_t root) {
    uint32_t offset = uint32_t(m_nodes.size());
    for (BinaryNode node : nodes) {
        if (!node.leaf()) node.first_or_left += offset, node.right += offset;
        m_nodes.push_back(node);
    }
    return root + offset;
}

// Quantises boxes onto the grid of one 4-wide node, always rounding outwards.
class Quantiser {
public:
    explicit Quantiser(const Box& bounds);

    void encode(BvhNode& node) const;
    // Child c's box as bytes c of node.lo / node.hi.
    void set_child(BvhNode& node, uint32_t c, const Box& box) const;

private:
    float decode(int axis, uint32_t q) const { return m_origin[axis] + float(q) * m_scale[axis]; }
    uint32_t quantise_down(int axis, float x) const;
    uint32_t quantise_up(int axis, float x) const;

    glm::vec3 m_origin;
    glm::vec3 m_scale{0.0f};
    uint32_t m_exponents = 0;
};

Quantiser::Quantiser(const Box& bounds) : m_origin(bounds.lo) {
    for (int axis = 0; axis < 3; ++axis) {
        float extent = bounds.hi[axis] - bounds.lo[axis];
        if (!(extent > 0.0f)) continue;
        // The smallest power of two spacing whose 255 steps reach the max corner.
        int e = std::clamp(std::ilogb(extent / 255.0f), -126, 127);
        m_scale[axis] = std::ldexp(1.0f, e);
        while (decode(axis, 255) < bounds.hi[axis] && e < 127) m_scale[axis] = std::ldexp(1.0f, ++e);
        m_exponents |= uint32_t(e + 127) << (8 * axis);
    }
}

void Quantiser::encode(BvhNode& node) const {
    node.origin = m_origin;
    node.exponents = m_exponents;
    node.lo = node.hi = glm::uvec4(0);
}

uint32_t Quantiser::quantise_down(int axis, float x) const {
    if (m_scale[axis] == 0.0f) return 0;
    uint32_t q = uint32_t(std::clamp(std::floor((x - m_origin[axis]) / m_scale[axis]), 0.0f, 255.0f));
    while (q > 0 && decode(axis, q) > x) --q;
    return q;
}

uint32_t Quantiser::quantise_up(int axis, float x) const {
    if (m_scale[axis] == 0.0f) return 0;
    uint32_t q = uint32_t(std::clamp(std::ceil((x - m_origin[axis]) / m_scale[axis]), 0.0f, 255.0f));
    while (q < 255 && decode(axis, q) < x) ++q;
    return q;
}

void Quantiser::set_child(BvhNode& node, uint32_t c, const Box& box) const {
    for (int axis = 0; axis < 3; ++axis) {
        node.lo[axis] |= quantise_down(axis, box.lo[axis]) << (8 * c);
        node.hi[axis] |= quantise_up(axis, box.hi[axis]) << (8 * c);
    }
}

Box padded(const Box& box) { return {pad_down(box.lo), pad_up(box.hi)}; }

uint32_t leaf_ref(uint32_t first, uint32_t count) {
    return shared::BVH_LEAF_BIT | count << shared::BVH_LEAF_COUNT_SHIFT | first;
}

// Collapses the binary tree into 4-wide nodes: each takes its binary node's grandchildren
// (or a child itself where that is a leaf), so the wide tree is half as deep.
class Collapser {
public:
    explicit Collapser(const std::vector<BinaryNode>& binary) : m_binary(binary) {}

    // Emits the 4-wide node for binary interior node `node`; returns its index.
    uint32_t collapse(uint32_t node);
    // A single 4-wide node holding one leaf (or nothing, for an empty scene).
    void single_leaf(const BinaryNode& leaf);
    std::vector<BvhNode>& nodes() { return m_nodes; }

private:
    const std::vector<BinaryNode>& m_binary;
    std::vector<BvhNode> m_nodes;
};

uint32_t Collapser::collapse(uint32_t node) {
    // Up to four children: the grandchildren, or a child that is a leaf.
    std::array<uint32_t, 4> children{};
    uint32_t count = 0;
    for (uint32_t child : {m_binary[node].first_or_left, m_binary[node].right}) {
        const BinaryNode& c = m_binary[child];
        if (c.leaf()) {
            children[count++] = child;
        } else {
            children[count++] = c.first_or_left;
            children[count++] = c.right;
        }
    }
    // Quantise their padded bounds, then recurse into the interior ones.
    uint32_t index = uint32_t(m_nodes.size());
    m_nodes.push_back(BvhNode{});
    Quantiser grid(padded(m_binary[node].box));
    BvhNode wide{};
    grid.encode(wide);
    for (uint32_t c = 0; c < count; ++c) {
        const BinaryNode& child = m_binary[children[c]];
        grid.set_child(wide, c, padded(child.box));
        wide.children[c] = child.leaf() ? leaf_ref(child.first_or_left, child.count)
                                        : collapse(children[c]);
    }
    // Unused slots: empty leaves with a point box at the origin of the grid.
    for (uint32_t c = count; c < 4; ++c) wide.children[c] = leaf_ref(0, 0);
    m_nodes[index] = wide;
    return index;
}

void Collapser::single_leaf(const BinaryNode& leaf) {
    BvhNode wide{};
    Box box = leaf.count > 0 ? padded(leaf.box) : Box{glm::vec3(0.0f), glm::vec3(0.0f)};
    Quantiser grid(box);
    grid.encode(wide);
    grid.set_child(wide, 0, box);
    wide.children = glm::uvec4(leaf_ref(0, 0));
    wide.children[0] = leaf_ref(leaf.first_or_left, leaf.count);
    m_nodes.push_back(wide);
}

BvhTriangle make_triangle(const std::array<glm::vec3, 3>& v) {
    BvhTriangle triangle;
    triangle.v0 = glm::vec4(v[0], 0.0f);
    triangle.v1 = glm::vec4(v[1], 0.0f);
    triangle.v2 = glm::vec4(v[2], 0.0f);
    return triangle;
}

}  // namespace

Bvh build_bvh(std::span<const glm::vec3> positions) {
    if (positions.size() % 3 != 0)
        throw std::invalid_argument("BVH: the position count is not a multiple of 3");
    if (positions.size() / 3 > shared::BVH_LEAF_FIRST_MASK)
        throw std::length_error("BVH: more than 2^27 triangles");
    uint32_t count = uint32_t(positions.size() / 3);
    std::vector<PrimRef> prims = make_prims(positions, count);

    // The binary SAH tree, then the 4-wide one; a root that is a leaf gets a node of its own.
    Builder builder(prims);
    uint32_t root = builder.build(0, count, 0);
    const BinaryNode& binary_root = builder.nodes()[root];
    Collapser collapser(builder.nodes());
    if (binary_root.leaf() || count == 0)
        collapser.single_leaf(binary_root);
    else
        collapser.collapse(root);
    Bvh bvh;
    bvh.nodes = std::move(collapser.nodes());

    // The triangles in leaf order.
    bvh.triangles.reserve(count);
    bvh.triangle_order.reserve(count);
    for (const PrimRef& prim : prims) {
        bvh.triangles.push_back(make_triangle(corners(positions, prim.index)));
        bvh.triangle_order.push_back(prim.index);
    }
    return bvh;
}

shared::BvhRay to_shared(const Ray& ray) {
    shared::BvhRay r;
    r.origin = ray.origin;
    r.tmin = ray.tmin;
    r.direction = ray.direction;
    r.tmax = ray.tmax;
    return r;
}

bool intersect_closest(const Bvh& bvh, const Ray& ray, Hit& hit) {
    shared::BvhHit h;
    bool found = shared::bvh_intersect_closest(bvh.view(), to_shared(ray), h);
    hit = {h.t, h.triangle, h.barycentrics};
    return found;
}

bool occluded(const Bvh& bvh, const Ray& ray) {
    return shared::bvh_occluded(bvh.view(), to_shared(ray));
}

}  // namespace vkskel
