#include "host/guide.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>

#include "host/error.h"
#include "host/light_power.h"
#include "shared/direction.h"
#include "skeleton/importance.h"
#include "skeleton/skeleton.h"
#include "skeleton/voxelize.h"

namespace vkskel {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Area-weighted sums over one emissive primitive's triangles.
struct EmitterSum {
    glm::dvec3 centroid{0.0}, normal{0.0};
    double area = 0, power = 0;
};

std::map<uint32_t, EmitterSum> emitter_sums(const Scene& scene) {
    std::map<uint32_t, EmitterSum> sums;
    for (size_t t = 0; t < scene.triangle_count(); ++t) {
        const Material& m = scene.materials[scene.material_ids[t]];
        if (!m.is_emissive()) continue;
        const glm::vec3* p = &scene.positions[3 * t];
        glm::dvec3 cross = glm::cross(glm::dvec3(p[1] - p[0]), glm::dvec3(p[2] - p[0]));
        double area = 0.5 * glm::length(cross);
        uint32_t key = scene.primitive_ids.empty() ? scene.material_ids[t] : scene.primitive_ids[t];
        EmitterSum& s = sums[key];
        s.centroid += area * glm::dvec3(p[0] + p[1] + p[2]) / 3.0;
        s.normal += 0.5 * cross;
        s.area += area;
        s.power += area * luminance_of(m.emission) * M_PI * (m.double_sided ? 2.0 : 1.0);
    }
    return sums;
}

// The visibility callback of the importance points: the host BVH's any-hit traversal.
skeleton::Visibility bvh_visibility(const Bvh& bvh) {
    return [&bvh](glm::vec3 from, glm::vec3 to) {
        Ray ray{from, to - from, 1e-4f, 1.0f - 1e-4f};
        return !occluded(bvh, ray);
    };
}

// The kernels' arrays: node grid and (point, guided) per (node, guided light). A node that sees
// the light is not guided toward it: next-event estimation covers that light there, and a lobe
// would only spend samples that miss it (measured on the open box of tests/gpu/test_guidance).
void fill_gpu_arrays(const skeleton::Result& r, const skeleton::ImportancePoints& points,
                     Guide& g) {
    g.node_grid = r.node_grid;
    g.importance.resize(points.points.size());
    for (size_t i = 0; i < points.points.size(); ++i) {
        bool guided = points.valid[i] && !points.sees_light[i];
        g.importance[i] = glm::vec4(points.points[i], guided ? 1.0f : 0.0f);
    }
    for (const auto& node : r.graph.nodes) g.node_positions.push_back(node.position);
    g.edges = r.graph.edges;
    g.origin = r.grid.origin;
    g.voxel_size = r.grid.voxel_size;
    g.dims = r.grid.dims;
}

}  // namespace

SkeletonStats skeleton_stats(const skeleton::Result& r) {
    SkeletonStats s;
    for (int k = 0; k < 3; ++k) {
        s.grid[k] = uint32_t(r.grid.dims[k]);
        s.origin[k] = r.grid.origin[k];
        s.betti_void[k] = uint64_t(r.stats.betti_void.b[k]);
        s.betti_skeleton[k] = uint64_t(r.stats.betti_skeleton.b[k]);
    }
    s.voxel_size = r.grid.voxel_size;
    s.void_voxels = r.stats.void_voxels;
    s.nodes = r.graph.nodes.size();
    s.edges = r.graph.edges.size();
    return s;
}

std::vector<GuideLight> guide_lights(const Scene& scene, float voxel_size) {
    std::vector<GuideLight> lights;
    for (const auto& [key, s] : emitter_sums(scene)) {
        if (!(s.area > 0)) continue;
        glm::dvec3 normal = glm::length(s.normal) > 0 ? glm::normalize(s.normal) : glm::dvec3(0.0);
        glm::dvec3 at = s.centroid / s.area + 0.5 * double(voxel_size) * normal;
        lights.push_back({glm::vec3(at), s.power});
    }
    // Punctual lights with a position, with the power that light sampling gives them (a spot
    // from its cone); directional lights get no guidance (DESIGN.md section 3).
    for (const PunctualLight& l : scene.lights)
        if (l.type != PunctualType::Directional)
            lights.push_back({l.position, punctual_power(l, 1.0)});
    std::stable_sort(lights.begin(), lights.end(),
                     [](const GuideLight& a, const GuideLight& b) { return a.power > b.power; });
    return lights;
}

skeleton::ImportancePoints guide_importance(const skeleton::SkeletonGraph& graph,
                                            const std::vector<GuideLight>& lights, const Bvh& bvh) {
    std::vector<glm::vec3> positions;
    for (const auto& l : lights) positions.push_back(l.position);
    return skeleton::compute_importance(graph, positions, bvh_visibility(bvh));
}

namespace {

// Whether every node reaches every light through the skeleton and sees it.
bool every_node_sees_every_light(const skeleton::ImportancePoints& points) {
    for (size_t i = 0; i < points.points.size(); ++i)
        if (!points.valid[i] || !points.sees_light[i]) return false;
    return true;
}

// The skeleton at `voxels` and its importance points.
Guide build_guide_at(const Scene& scene, const Bvh& bvh, const GuideOptions& options, int voxels) {
    Guide guide;
    skeleton::Options so;
    so.voxels = voxels;
    so.required_seeds = 1;
    skeleton::Result r;
    try {
        float voxel_size = skeleton::make_grid(scene.positions, so.voxels).voxel_size;
        guide.lights = guide_lights(scene, voxel_size);
        if (guide.lights.size() > shared::GUIDE_MAX_LOBES)
            guide.lights.resize(shared::GUIDE_MAX_LOBES);
        std::vector<glm::vec3> seeds = {options.camera.position};
        for (const auto& l : guide.lights) seeds.push_back(l.position);
        r = skeleton::build_skeleton(scene.positions, seeds, so);
    } catch (const skeleton::SkeletonError& e) {
        throw Error(scene.path + ": skeleton: " + e.what());
    }
    guide.seconds_voxelize = r.stats.seconds.voxelize;
    guide.seconds_skeleton = r.stats.seconds.skeleton;
    auto start = std::chrono::steady_clock::now();
    skeleton::ImportancePoints points = guide_importance(r.graph, guide.lights, bvh);
    guide.seconds_importance = seconds_since(start);
    guide.sees_every_light = every_node_sees_every_light(points);
    fill_gpu_arrays(r, points, guide);
    guide.stats = skeleton_stats(r);
    return guide;
}

}  // namespace

Guide build_guide(const Scene& scene, const Bvh& bvh, const GuideOptions& options) {
    if (options.voxels <= kGuideProbeVoxels)
        return build_guide_at(scene, bvh, options, options.voxels);
    // A coarse probe first. Where each of its nodes reaches and sees each light, next-event
    // estimation covers them all and no lobe would be sampled: the full skeleton would buy
    // nothing. A probe that fails, or whose void falls apart (a light out of some node's
    // reach: a door gap that the coarse grid closes), decides nothing.
    std::optional<Guide> probe;
    try {
        probe = build_guide_at(scene, bvh, options, kGuideProbeVoxels);
    } catch (const Error&) {
    }
    if (probe && probe->sees_every_light) {
        probe->probe_only = true;
        return std::move(*probe);
    }
    Guide guide = build_guide_at(scene, bvh, options, options.voxels);
    if (probe) {
        guide.seconds_voxelize += probe->seconds_voxelize;
        guide.seconds_skeleton += probe->seconds_skeleton;
        guide.seconds_importance += probe->seconds_importance;
    }
    return guide;
}

bool guides_anything(const Guide& guide) {
    return std::any_of(guide.importance.begin(), guide.importance.end(),
                       [](const glm::vec4& point) { return point.w > 0.0f; });
}

void set_guide_params(shared::RenderParams& params, const Guide& guide,
                      const GuideOptions& options) {
    uint32_t count = uint32_t(guide.lights.size());
    params.guide_origin = glm::vec4(guide.origin, guide.voxel_size);
    params.guide_dims = glm::uvec4(glm::uvec3(guide.dims), count);
    params.guide_settings = glm::vec4(options.c, options.exponent, 0.0f, 0.0f);
    double total = 0;
    for (const auto& l : guide.lights) total += l.power;
    params.guide_weights = glm::vec4(0.0f);
    for (uint32_t i = 0; i < count; ++i)
        params.guide_weights[i] = float(total > 0 ? guide.lights[i].power / total : 1.0 / count);
    // The lobes stay off where no node has one: the kernels then shade as BRDF sampling does,
    // at its cost (the node grid still serves the skeleton layer).
    if (guides_anything(guide))
        params.image.w |=
            shared::RENDER_GUIDE | (options.visibility ? shared::RENDER_GUIDE_VISIBILITY : 0u);
}

void check_node_grid_capacity(const Guide& guide, uint64_t max_texels, const std::string& device) {
    if (guide.node_grid.size() <= max_texels) return;
    throw Error("the skeleton's node grid has " + std::to_string(guide.node_grid.size()) +
                " voxels, more than " + device +
                " can read from one texel buffer (maxTexelBufferElements " +
                std::to_string(max_texels) + "): use fewer --voxels");
}

}  // namespace vkskel
