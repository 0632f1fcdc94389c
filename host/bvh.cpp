// Binned-SAH BVH build (Wald 2007: centroids binned per axis, the cheapest plane by the surface
// area heuristic) into the child-pair layout of shaders/shared/bvh.h, and the CPU traversal.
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

using shared::BVH_INTERIOR;
using shared::BvhNode;
using shared::BvhTriangle;

// Build parameters. Costs are relative to one ray-triangle test.
constexpr int kBinCount = 32;
constexpr float kNodeCost = 1.0f;
constexpr float kTriangleCost = 1.0f;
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

// A built subtree as its parent stores it.
struct Child {
    Box box;
    uint32_t ref = 0;
    uint32_t count = 0;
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

// Whether a subtree of n triangles at this child-pair depth can always stay within the stack
// (median splits from here on add at most ceil(log2 n) - 1 levels).
bool fits_stack(uint32_t depth, uint32_t n) {
    return depth + ceil_log2(n) <= shared::BVH_STACK_SIZE + 1;
}

bool is_finite(glm::vec3 p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

float pad_down(float x) { return x - (std::abs(x) * kPadRelative + kPadAbsolute); }
float pad_up(float x) { return x + (std::abs(x) * kPadRelative + kPadAbsolute); }

glm::vec3 pad_down(glm::vec3 p) { return {pad_down(p.x), pad_down(p.y), pad_down(p.z)}; }
glm::vec3 pad_up(glm::vec3 p) { return {pad_up(p.x), pad_up(p.y), pad_up(p.z)}; }

// A child slot that no ray enters in practice and that holds no triangle.
Child empty_child() {
    Child child;
    child.box.lo = child.box.hi = glm::vec3(FLT_MAX);
    return child;
}

// The node holding two children, their bounds padded outwards.
BvhNode make_node(const Child& a, const Child& b) {
    BvhNode node;
    node.lo0 = a.box.empty() ? a.box.lo : pad_down(a.box.lo);
    node.hi0 = a.box.empty() ? a.box.hi : pad_up(a.box.hi);
    node.ref0 = a.ref;
    node.count0 = a.count;
    node.lo1 = b.box.empty() ? b.box.lo : pad_down(b.box.lo);
    node.hi1 = b.box.empty() ? b.box.hi : pad_up(b.box.hi);
    node.ref1 = b.ref;
    node.count1 = b.count;
    return node;
}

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

// Builds subtrees over a shared array of PrimRefs; each builder owns the ranges it is given.
class Builder {
public:
    explicit Builder(std::vector<PrimRef>& prims) : m_prims(prims) {}

    // Builds [begin, end) at this child-pair depth; its nodes are appended to nodes().
    Child build(uint32_t begin, uint32_t end, uint32_t depth);
    std::vector<BvhNode>& nodes() { return m_nodes; }

private:
    void measure(uint32_t begin, uint32_t end, Box& box, Box& centroids) const;
    SahSplit find_sah_split(uint32_t begin, uint32_t end, const Box& box,
                            const Binning& binning) const;
    uint32_t split(uint32_t begin, uint32_t end, uint32_t depth, const Box& box,
                   const Box& centroids);
    uint32_t split_median(uint32_t begin, uint32_t end, const Box& centroids);
    Child build_children(uint32_t begin, uint32_t mid, uint32_t end, uint32_t depth, Box box);
    void append(std::vector<BvhNode>& nodes, Child& child);

    std::vector<PrimRef>& m_prims;
    std::vector<BvhNode> m_nodes;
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
    bool sah_fits = fits_stack(depth + 1, sah.left_count) &&
                    fits_stack(depth + 1, n - sah.left_count);
    if (sah.axis < 0 || !sah_fits) return split_median(begin, end, centroids);
    auto first = m_prims.begin() + begin;
    auto mid = std::partition(first, m_prims.begin() + end, [&](const PrimRef& prim) {
        return binning.bin(prim.centroid, sah.axis) < sah.bin;
    });
    return uint32_t(mid - m_prims.begin());
}

Child Builder::build(uint32_t begin, uint32_t end, uint32_t depth) {
    Box box;
    Box centroids;
    measure(begin, end, box, centroids);
    uint32_t mid = split(begin, end, depth, box, centroids);
    if (mid == end) return {box, begin, end - begin};
    return build_children(begin, mid, end, depth, box);
}

// Builds both halves (the second on another thread when it is large) under one new node.
Child Builder::build_children(uint32_t begin, uint32_t mid, uint32_t end, uint32_t depth,
                              Box box) {
    uint32_t node = uint32_t(m_nodes.size());
    m_nodes.emplace_back();
    bool parallel = depth < kParallelDepth && mid - begin >= kParallelMinTriangles &&
                    end - mid >= kParallelMinTriangles && std::thread::hardware_concurrency() > 1;
    Child left;
    Child right;
    if (parallel) {
        Builder other(m_prims);
        auto task = std::async(std::launch::async, [&] { return other.build(mid, end, depth + 1); });
        left = build(begin, mid, depth + 1);
        right = task.get();
        append(other.m_nodes, right);
    } else {
        left = build(begin, mid, depth + 1);
        right = build(mid, end, depth + 1);
    }
    m_nodes[node] = make_node(left, right);
    return {box, node, BVH_INTERIOR};
}

// Appends nodes built by another builder, renumbering their references and the child's.
void Builder::append(std::vector<BvhNode>& nodes, Child& child) {
    uint32_t offset = uint32_t(m_nodes.size());
    for (BvhNode node : nodes) {
        if (node.count0 == BVH_INTERIOR) node.ref0 += offset;
        if (node.count1 == BVH_INTERIOR) node.ref1 += offset;
        m_nodes.push_back(node);
    }
    if (child.count == BVH_INTERIOR) child.ref += offset;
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
    if (positions.size() / 3 >= size_t(1) << 31)
        throw std::length_error("BVH: more than 2^31 triangles");
    uint32_t count = uint32_t(positions.size() / 3);
    std::vector<PrimRef> prims = make_prims(positions, count);

    // Build; a root that is a leaf gets an empty sibling in node 0.
    Builder builder(prims);
    Child root = builder.build(0, count, 0);
    Bvh bvh;
    bvh.nodes = std::move(builder.nodes());
    if (root.count != BVH_INTERIOR) bvh.nodes.push_back(make_node(root, empty_child()));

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
