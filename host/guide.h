#pragma once
// Skeleton guidance for the renderer: the skeleton of the scene's void, the lights it guides
// toward (each emissive primitive, each positioned punctual light; the most powerful
// GUIDE_MAX_LOBES of them), their importance points with visibility from the host BVH, and the
// arrays the kernels read (node grid, importance points, parameters).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/bvh.h"
#include "host/scene.h"
#include "host/stats.h"
#include "shared/wavefront.h"
#include "skeleton/importance.h"
#include "skeleton/skeleton.h"

namespace vkskel {

struct GuideLight {
    glm::vec3 position;  // where the skeleton sees it
    double power;
};

struct GuideOptions {
    int voxels = 128;
    float c = 0.5f;           // probability of the skeleton lobe
    float exponent = 2.0f;    // s of the power-cosine lobe
    bool visibility = false;  // fall back to the BRDF where imp_n is not visible
    Camera camera;            // its empty component is kept
};

struct Guide {
    std::vector<int32_t> node_grid;     // per voxel, x fastest
    std::vector<glm::vec4> importance;  // per (node, guided light)
    std::vector<glm::vec3> node_positions;
    std::vector<std::array<int32_t, 2>> edges;  // the skeleton graph's (for the preview's overlay)
    std::vector<GuideLight> lights;             // the guided lights, most powerful first
    glm::vec3 origin{0.0f};
    float voxel_size = 1.0f;
    glm::ivec3 dims{0};
    SkeletonStats stats;
    double seconds_voxelize = 0, seconds_skeleton = 0, seconds_importance = 0;
    bool sees_every_light = false;  // every node reaches every guided light and sees it
    bool probe_only = false;        // the coarse probe's skeleton: nothing to guide toward
};

// The resolution of the probe skeleton that build_guide makes first.
inline constexpr int kGuideProbeVoxels = 32;

// The stats object's "skeleton" block (DESIGN.md §3) of a skeleton.
SkeletonStats skeleton_stats(const skeleton::Result& result);

// The lights the skeleton guides toward, most powerful first (all of them).
std::vector<GuideLight> guide_lights(const Scene& scene, float voxel_size);

// The importance points of every (node, light), visibility answered by the BVH.
skeleton::ImportancePoints guide_importance(const skeleton::SkeletonGraph& graph,
                                            const std::vector<GuideLight>& lights, const Bvh& bvh);

// Builds the skeleton and the importance points. A probe at kGuideProbeVoxels comes first: when
// every one of its nodes reaches and sees every guided light, no lobe would ever be sampled, and
// the probe is the guide (probe_only; its seconds are the build's). Throws Error on bad input.
Guide build_guide(const Scene& scene, const Bvh& bvh, const GuideOptions& options);

// Whether some node has a lobe toward some light.
bool guides_anything(const Guide& guide);

// Throws Error when the node grid has more voxels than the device's maxTexelBufferElements (it
// is read through one texel buffer, a texel per voxel).
void check_node_grid_capacity(const Guide& guide, uint64_t max_texels, const std::string& device);

// Fills the guidance fields of the kernels' parameters.
void set_guide_params(shared::RenderParams& params, const Guide& guide,
                      const GuideOptions& options);

}  // namespace vkskel
