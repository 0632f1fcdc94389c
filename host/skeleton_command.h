#pragma once
// `vkskel skeleton`: loads a scene, computes the skeleton of its void and writes the exports
// the options ask for (PLY graph, VOID.raw, COMPLEX.raw, stats JSON), each atomically.
#include <vector>

#include <glm/glm.hpp>

#include "host/cli.h"
#include "host/scene.h"

namespace vkskel {

// The seeds whose empty components are kept: the first camera (or the centre of the bounds
// when there is none) and the lights as guidance places them (guide_lights: each emissive
// primitive's centroid half a voxel off its mean normal, each point and spot light).
std::vector<glm::vec3> skeleton_seeds(const Scene& scene, float voxel_size);

// Runs the subcommand; returns the exit status. Throws vkskel::Error (one line) on bad input.
int run_skeleton_command(const SkeletonCommandOptions& options);

}  // namespace vkskel
