// The BVH: the binned-SAH binary tree (host/bvh_sah.h) collapsed two levels at a time into the
// 4-wide quantised layout of shaders/shared/bvh.h; and the CPU traversal.
#include "host/bvh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <span>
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
// The collapse's SAH costs of one wide-node fetch and one triangle test, per unit of area.
constexpr float kCollapseNodeCost = 1.0f;
constexpr float kCollapseTriangleCost = 1.0f;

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

    // Moves each axis's grid down, within the slack that its 255 steps leave past the bounds,
    // to where the children's boxes grow least when rounded out (see below).
    void align(std::span<const Box> children);
    void encode(BvhNode& node) const;
    // Child c's box as bytes c of node.lo / node.hi.
    void set_child(BvhNode& node, uint32_t c, const Box& box) const;

private:
    float decode(int axis, uint32_t q) const { return m_origin[axis] + float(q) * m_scale[axis]; }
    uint32_t quantise_down(int axis, float x) const;
    uint32_t quantise_up(int axis, float x) const;
    // How far each child's nearer face moves when rounded out on this axis, weighted by the
    // face's area; FLT_MAX when the grid does not reach from the lowest face to the highest.
    float excess(int axis, std::span<const Box> children) const;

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

float Quantiser::excess(int axis, std::span<const Box> children) const {
    float sum = 0.0f;
    for (const Box& child : children) {
        float lo = decode(axis, quantise_down(axis, child.lo[axis]));
        float hi = decode(axis, quantise_up(axis, child.hi[axis]));
        if (lo > child.lo[axis] || hi < child.hi[axis]) return FLT_MAX;
        glm::vec3 extent = child.hi - child.lo;
        float face = extent[(axis + 1) % 3] * extent[(axis + 2) % 3];
        sum += std::min(child.lo[axis] - lo, hi - child.hi[axis]) * face;
    }
    return sum;
}

// A grid point just past a face keeps it nearly where it is, so that a flat child (a wall, a
// floor) stays about as thin as its padding on one side at least, and rays leaving its surface
// on that side miss it, where a step of the grid can be wider than the offset of their origins.
// The candidates put a grid point just past one face each: by a 1024th of a step and a few
// float steps of the coordinates, so that rounding in the decode cannot leave it short.
void Quantiser::align(std::span<const Box> children) {
    for (int axis = 0; axis < 3; ++axis) {
        if (m_scale[axis] == 0.0f) continue;
        float lowest = m_origin[axis], step = m_scale[axis];
        auto margin = [&](float face) {
            return step * 0x1p-10f + std::max(std::abs(face), std::abs(lowest)) * 0x1p-21f;
        };
        float best = lowest, best_excess = excess(axis, children);
        for (const Box& child : children)
            for (float face : {child.lo[axis] - margin(child.lo[axis]),
                               child.hi[axis] + margin(child.hi[axis])}) {
                m_origin[axis] = face - std::ceil((face - lowest) / step) * step;
                float e = m_origin[axis] <= lowest ? excess(axis, children) : FLT_MAX;
                if (e < best_excess) best = m_origin[axis], best_excess = e;
            }
        m_origin[axis] = best;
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

// Collapses the binary tree into 4-wide nodes, SAH-optimally (after Ylitie, Karras and Laine
// 2017, for 4 children): a bottom-up pass finds, for every binary node and every number of
// slots j <= 4, the cheapest way to cover its subtree with j slots of a parent, each slot a
// leaf (a binary subtree of at most kBvhMaxLeafSize triangles) or a wide node, costed by
// surface area times kCollapseNodeCost per node fetch and kCollapseTriangleCost per triangle.
// A node whose planned cover would grow deeper than kMaxWideDepth takes its binary node's two
// children instead, and opens first any child that would otherwise not fit (collapsing by
// grandchildren from there on must still fit). Either way, while there is room, the interior
// child of largest surface area is replaced by its two children, so a node has room left only
// when all its children are leaves or the tree is deep. A node's interior children are
// emitted as consecutive nodes, its leaves' triangles consecutively.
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
    // The cheapest cover of a binary subtree by at most j slots, j = 1..4 (index j - 1).
    struct Plan {
        std::array<float, 4> cost{};
        // 0: the subtree takes one slot; else the left child's share of the j slots.
        std::array<uint8_t, 4> left_slots{};
        // The wide levels below the parent that the cover puts in its deepest slot.
        std::array<uint8_t, 4> height{};
        bool leaf = false;        // as one slot: a leaf (else a wide node)
        uint8_t wide_split = 0;   // as a wide node: its left child's share of the 4 slots
        uint8_t wide_height = 0;  // as a wide node: its levels, itself included
        uint32_t first = 0;       // the subtree's triangles are [first, first + count)
        uint32_t count = 0;
    };

    // Writes node `index`, for binary interior node `node` at wide depth `depth`, and below.
    void collapse(uint32_t node, uint32_t depth, uint32_t index);
    // Appends the triangles of the binary subtree that a leaf slot holds; returns their count.
    uint32_t append_triangles(uint32_t node);
    // The binary node's interior levels below it: 0 when both children are leaves.
    uint32_t measure_height(uint32_t node);
    void plan(uint32_t node);
    // The slots of `node`'s cheapest cover by at most j slots, appended to children.
    void planned_slots(uint32_t node, uint32_t j, std::array<uint32_t, 4>& children,
                       uint32_t& count) const;
    std::array<uint32_t, 4> choose_children(uint32_t node, uint32_t depth, uint32_t& count) const;
    // Whether an interior binary node may become a wide node at this depth: collapsing it by
    // grandchildren from there on stays within kMaxWideDepth.
    bool fits(uint32_t node, uint32_t depth) const {
        return depth + m_height[node] / 2 <= kMaxWideDepth;
    }
    // Whether a slot for binary node `node` is a leaf.
    bool leaf_slot(uint32_t node) const { return m_binary[node].leaf() || m_plans[node].leaf; }
    // Whether an interior binary node's planned cover, as a wide node at this depth, keeps its
    // deepest wide node within kMaxWideDepth.
    bool planned_fits(uint32_t node, uint32_t depth) const {
        return depth + m_plans[node].wide_height <= kMaxWideDepth + 1;
    }
    // Whether binary node `node` may be a slot of a node at depth - 1: a leaf, or a wide node
    // that its planned cover or its greedy collapse keeps within kMaxWideDepth.
    bool placeable(uint32_t node, uint32_t depth) const {
        return leaf_slot(node) || planned_fits(node, depth) || fits(node, depth);
    }

    const std::vector<sah::Node>& m_binary;
    const std::vector<uint32_t>& m_binary_order;
    std::vector<uint32_t> m_height;
    std::vector<Plan> m_plans;
    std::vector<BvhNode> m_nodes;
    std::vector<uint32_t> m_order;
};

Collapser::Collapser(const std::vector<sah::Node>& binary, const std::vector<uint32_t>& order)
    : m_binary(binary), m_binary_order(order), m_height(binary.size(), 0), m_plans(binary.size()) {
    // Children come after their parent in the binary array, so one backward pass suffices.
    for (size_t i = binary.size(); i-- > 0;) {
        measure_height(uint32_t(i));
        plan(uint32_t(i));
    }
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

void Collapser::plan(uint32_t node) {
    const sah::Node& n = m_binary[node];
    Plan& p = m_plans[node];
    float area = n.box.half_area();
    if (n.leaf()) {
        p.cost.fill(area * kCollapseTriangleCost * float(n.count));
        p.leaf = true, p.first = n.first_or_left, p.count = n.count;
        return;
    }
    const Plan& left = m_plans[n.first_or_left];
    const Plan& right = m_plans[n.right];
    p.first = left.first, p.count = left.count + right.count;
    // Split j slots between the children, for j = 2..4 (split[j - 1], 0 for j = 1).
    std::array<float, 4> split_cost{FLT_MAX, FLT_MAX, FLT_MAX, FLT_MAX};
    std::array<uint8_t, 4> split{}, split_height{};
    for (uint32_t j = 2; j <= 4; ++j)
        for (uint32_t l = 1; l < j; ++l) {
            float cost = left.cost[l - 1] + right.cost[j - l - 1];
            if (cost >= split_cost[j - 1]) continue;
            split_cost[j - 1] = cost, split[j - 1] = uint8_t(l);
            split_height[j - 1] = std::max(left.height[l - 1], right.height[j - l - 1]);
        }
    // One slot: a wide node over the best split of 4, or a leaf if the triangles fit in one.
    float wide = area * kCollapseNodeCost + split_cost[3];
    float leaf =
        p.count <= kBvhMaxLeafSize ? area * kCollapseTriangleCost * float(p.count) : FLT_MAX;
    p.leaf = leaf <= wide, p.wide_split = split[3];
    p.wide_height = uint8_t(std::min(split_height[3] + 1, 255));
    float one = std::min(leaf, wide);
    uint8_t one_height = p.leaf ? 0 : p.wide_height;
    for (uint32_t j = 1; j <= 4; ++j) {
        bool split_wins = split_cost[j - 1] < one;
        p.cost[j - 1] = split_wins ? split_cost[j - 1] : one;
        p.left_slots[j - 1] = split_wins ? split[j - 1] : 0;
        p.height[j - 1] = split_wins ? split_height[j - 1] : one_height;
    }
}

void Collapser::planned_slots(uint32_t node, uint32_t j, std::array<uint32_t, 4>& children,
                              uint32_t& count) const {
    uint32_t l = m_plans[node].left_slots[j - 1];
    if (l == 0) {
        children[count++] = node;
        return;
    }
    planned_slots(m_binary[node].first_or_left, l, children, count);
    planned_slots(m_binary[node].right, j - l, children, count);
}

std::array<uint32_t, 4> Collapser::choose_children(uint32_t node, uint32_t depth,
                                                   uint32_t& count) const {
    std::array<uint32_t, 4> children{m_binary[node].first_or_left, m_binary[node].right};
    count = 2;
    // The planned cover where it fits, else the two children.
    if (planned_fits(node, depth)) {
        uint32_t l = m_plans[node].wide_split;
        count = 0;
        planned_slots(m_binary[node].first_or_left, l, children, count);
        planned_slots(m_binary[node].right, 4 - l, children, count);
    }
    // Open the child that must be opened, else, while there is room, the largest whose
    // children may sit at the next depth; leaves stay.
    while (count < 4) {
        int pick = -1;
        float pick_area = -1.0f;
        for (uint32_t c = 0; c < count; ++c) {
            const sah::Node& child = m_binary[children[c]];
            if (leaf_slot(children[c])) continue;
            bool must = !placeable(children[c], depth + 1);
            bool may =
                placeable(child.first_or_left, depth + 1) && placeable(child.right, depth + 1);
            float area = must ? FLT_MAX : may ? child.box.half_area() : -1.0f;
            if (area > pick_area) pick = int(c), pick_area = area;
        }
        if (pick < 0) break;
        const sah::Node& open = m_binary[children[pick]];
        children[pick] = open.first_or_left;
        children[count++] = open.right;
    }
    return children;
}

uint32_t Collapser::append_triangles(uint32_t node) {
    const Plan& p = m_plans[node];
    auto first = m_binary_order.begin() + p.first;
    m_order.insert(m_order.end(), first, first + p.count);
    return p.count;
}

void Collapser::collapse(uint32_t node, uint32_t depth, uint32_t index) {
    uint32_t count = 0;
    std::array<uint32_t, 4> children = choose_children(node, depth, count);
    // Quantise the children's padded bounds (unused slots keep a point box at the grid's
    // origin); leaves' triangles go out now, interior children get the next consecutive node
    // indices and are written below.
    std::array<Box, 4> boxes;
    for (uint32_t c = 0; c < count; ++c) boxes[c] = padded(m_binary[children[c]].box);
    Quantiser grid(padded(m_binary[node].box));
    grid.align({boxes.data(), count});
    BvhNode wide{};
    grid.encode(wide);
    uint32_t first_child = uint32_t(m_nodes.size()), interior = 0, leaf_counts = 0;
    wide.hi.w = uint32_t(m_order.size());
    for (uint32_t c = 0; c < count; ++c) {
        grid.set_child(wide, c, boxes[c]);
        if (leaf_slot(children[c]))
            leaf_counts |= append_triangles(children[c]) << (2 * c);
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
        wide.exponents |= append_triangles(root) << shared::BVH_LEAF_COUNTS_SHIFT;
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
