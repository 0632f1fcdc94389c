// The BVH: the binned-SAH binary tree (host/bvh_sah.h) collapsed two levels at a time into the
// 4-wide quantised layout of shaders/shared/bvh.h; and the CPU traversal.
#include "host/bvh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "host/bvh_sah.h"

namespace vkskel {
namespace {

using sah::Box;
using shared::BvhNode;
using shared::BvhTriangle;

// The 4-wide tree's nodes stay at most kMaxWideDepth deep, so that the traversal stack never
// overflows (shared/bvh.h); it is half as deep as the binary tree it is collapsed from.
constexpr uint32_t kMaxWideDepth = (shared::BVH_STACK_SIZE - 3) / 3;
constexpr uint32_t kMaxBinaryDepth = 2 * kMaxWideDepth + 1;
// Child bounds grow by this much relative to each coordinate, plus an absolute amount.
constexpr float kPadRelative = 1.0f / float(1 << 20);
constexpr float kPadAbsolute = 1e-30f;

float pad_down(float x) {
    return x - (std::abs(x) * kPadRelative + kPadAbsolute);
}
float pad_up(float x) {
    return x + (std::abs(x) * kPadRelative + kPadAbsolute);
}

glm::vec3 pad_down(glm::vec3 p) {
    return {pad_down(p.x), pad_down(p.y), pad_down(p.z)};
}
glm::vec3 pad_up(glm::vec3 p) {
    return {pad_up(p.x), pad_up(p.y), pad_up(p.z)};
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
        while (decode(axis, 255) < bounds.hi[axis] && e < 127)
            m_scale[axis] = std::ldexp(1.0f, ++e);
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
    uint32_t q =
        uint32_t(std::clamp(std::floor((x - m_origin[axis]) / m_scale[axis]), 0.0f, 255.0f));
    while (q > 0 && decode(axis, q) > x) --q;
    return q;
}

uint32_t Quantiser::quantise_up(int axis, float x) const {
    if (m_scale[axis] == 0.0f) return 0;
    uint32_t q =
        uint32_t(std::clamp(std::ceil((x - m_origin[axis]) / m_scale[axis]), 0.0f, 255.0f));
    while (q < 255 && decode(axis, q) < x) ++q;
    return q;
}

void Quantiser::set_child(BvhNode& node, uint32_t c, const Box& box) const {
    for (int axis = 0; axis < 3; ++axis) {
        node.lo[axis] |= quantise_down(axis, box.lo[axis]) << (8 * c);
        node.hi[axis] |= quantise_up(axis, box.hi[axis]) << (8 * c);
    }
}

Box padded(const Box& box) {
    return {pad_down(box.lo), pad_up(box.hi)};
}

// Collapses the binary tree into 4-wide nodes. Each takes its binary node's two children and
// then, while there is room, replaces the interior child of largest surface area by its two
// children, so a node has room left only when all its children are leaves and the tree is
// shallow; a child is opened first wherever keeping it would let the wide tree grow deeper
// than kMaxWideDepth (collapsing by grandchildren from there on must still fit). A node's
// interior children are emitted as consecutive nodes, its leaves' triangles consecutively.
class Collapser {
public:
    Collapser(const std::vector<sah::Node>& binary, const std::vector<uint32_t>& order);

    // The 4-wide tree of binary interior node `root`, or a single node holding one leaf when
    // the root is a leaf.
    void collapse_root(uint32_t root);
    std::vector<BvhNode>& nodes() { return m_nodes; }
    // BVH triangle i is input triangle order()[i].
    std::vector<uint32_t>& order() { return m_order; }

private:
    // Writes node `index`, for binary interior node `node` at wide depth `depth`, and below.
    void collapse(uint32_t node, uint32_t depth, uint32_t index);
    // Appends the triangles of binary leaf `leaf`; returns their count.
    uint32_t append_triangles(const sah::Node& leaf);
    // The binary node's interior levels below it: 0 when both children are leaves.
    uint32_t measure_height(uint32_t node);
    std::array<uint32_t, 4> choose_children(uint32_t node, uint32_t depth, uint32_t& count) const;
    // Whether an interior binary node may become a wide node at this depth: collapsing it by
    // grandchildren from there on stays within kMaxWideDepth.
    bool fits(uint32_t node, uint32_t depth) const {
        return depth + m_height[node] / 2 <= kMaxWideDepth;
    }

    const std::vector<sah::Node>& m_binary;
    const std::vector<uint32_t>& m_binary_order;
    std::vector<uint32_t> m_height;
    std::vector<BvhNode> m_nodes;
    std::vector<uint32_t> m_order;
};

Collapser::Collapser(const std::vector<sah::Node>& binary, const std::vector<uint32_t>& order)
    : m_binary(binary), m_binary_order(order), m_height(binary.size(), 0) {
    // Children come after their parent in the binary array, so one backward pass suffices.
    for (size_t i = binary.size(); i-- > 0;) measure_height(uint32_t(i));
    m_order.reserve(order.size());
}

uint32_t Collapser::measure_height(uint32_t node) {
    const sah::Node& n = m_binary[node];
    if (n.leaf()) return 0;
    const sah::Node& left = m_binary[n.first_or_left];
    const sah::Node& right = m_binary[n.right];
    uint32_t below = 0;
    if (!left.leaf()) below = std::max(below, m_height[n.first_or_left] + 1);
    if (!right.leaf()) below = std::max(below, m_height[n.right] + 1);
    m_height[node] = below;
    return below;
}

std::array<uint32_t, 4> Collapser::choose_children(uint32_t node, uint32_t depth,
                                                   uint32_t& count) const {
    std::array<uint32_t, 4> children{m_binary[node].first_or_left, m_binary[node].right};
    count = 2;
    // Open the child that must be opened, else the largest; leaves stay.
    while (count < 4) {
        int pick = -1;
        float pick_area = -1.0f;
        for (uint32_t c = 0; c < count; ++c) {
            const sah::Node& child = m_binary[children[c]];
            if (child.leaf()) continue;
            float area = fits(children[c], depth + 1) ? child.box.half_area() : FLT_MAX;
            if (area > pick_area) pick = int(c), pick_area = area;
        }
        if (pick < 0) break;
        const sah::Node& open = m_binary[children[pick]];
        children[pick] = open.first_or_left;
        children[count++] = open.right;
    }
    return children;
}

uint32_t Collapser::append_triangles(const sah::Node& leaf) {
    auto first = m_binary_order.begin() + leaf.first_or_left;
    m_order.insert(m_order.end(), first, first + leaf.count);
    return leaf.count;
}

void Collapser::collapse(uint32_t node, uint32_t depth, uint32_t index) {
    uint32_t count = 0;
    std::array<uint32_t, 4> children = choose_children(node, depth, count);
    // Quantise the children's padded bounds (unused slots keep a point box at the grid's
    // origin); leaves' triangles go out now, interior children get the next consecutive node
    // indices and are written below.
    Quantiser grid(padded(m_binary[node].box));
    BvhNode wide{};
    grid.encode(wide);
    uint32_t first_child = uint32_t(m_nodes.size()), interior = 0, leaf_counts = 0;
    wide.hi.w = uint32_t(m_order.size());
    for (uint32_t c = 0; c < count; ++c) {
        const sah::Node& child = m_binary[children[c]];
        grid.set_child(wide, c, padded(child.box));
        if (child.leaf())
            leaf_counts |= append_triangles(child) << (2 * c);
        else
            interior |= 1u << c;
    }
    wide.exponents |= leaf_counts << shared::BVH_LEAF_COUNTS_SHIFT;
    wide.lo.w = first_child | interior << shared::BVH_INTERIOR_SHIFT;
    m_nodes[index] = wide;
    m_nodes.resize(m_nodes.size() + std::popcount(interior));
    uint32_t next = first_child;
    for (uint32_t c = 0; c < count; ++c)
        if (interior & (1u << c)) collapse(children[c], depth + 1, next++);
}

void Collapser::collapse_root(uint32_t root) {
    m_nodes.resize(1);
    const sah::Node& leaf = m_binary[root];
    // (The root of an empty tree is no interior node, whatever it says.)
    if (!leaf.leaf() && !m_binary_order.empty()) return collapse(root, 0, 0);
    BvhNode wide{};
    Box box = leaf.count > 0 ? padded(leaf.box) : Box{glm::vec3(0.0f), glm::vec3(0.0f)};
    Quantiser grid(box);
    grid.encode(wide);
    grid.set_child(wide, 0, box);
    if (!m_binary_order.empty())
        wide.exponents |= append_triangles(leaf) << shared::BVH_LEAF_COUNTS_SHIFT;
    m_nodes[0] = wide;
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

    // The binary SAH tree, then the 4-wide one; a root that is a leaf gets a node of its own.
    sah::Tree tree = sah::build_tree(positions, kBvhMaxLeafSize, kMaxBinaryDepth);
    Collapser collapser(tree.nodes, tree.order);
    collapser.collapse_root(tree.root);
    Bvh bvh;
    bvh.nodes = std::move(collapser.nodes());
    bvh.triangle_order = std::move(collapser.order());

    // The triangles in the wide tree's leaf order.
    bvh.triangles.reserve(count);
    for (uint32_t input : bvh.triangle_order)
        bvh.triangles.push_back(make_triangle(sah::corners(positions, input)));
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
