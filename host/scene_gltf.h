#pragma once
// glTF 2.0 (.gltf with external or data: buffers, .glb) -> vkskel::Scene.
// Everything in the file is validated before it is read; bad input throws vkskel::Error with a
// one-line message that names the file and the problem. Recoverable oddities (degenerate
// triangles, no emitter, unknown optional extensions, point/line primitives) are reported through
// LoadOptions::warn, one line each.
#include <cstdint>
#include <functional>
#include <string>

#include "host/error.h"
#include "host/scene.h"

namespace vkskel {

struct LoadOptions {
    // Receives one line per warning, without a trailing newline. Default: "warning: ..." on
    // stderr.
    std::function<void(const std::string&)> warn;
    // Upper bound on the bytes the loader may hold at once (file, decoded accessors, the
    // triangle soup). Sizes are checked against it before anything is allocated.
    uint64_t max_bytes = uint64_t(4) << 30;
    // Light comes from outside the file (a --background): no warning for a scene without any.
    bool external_light = false;
};

// Loads the default scene of a glTF file (scene, else scenes[0], else every root node).
Scene load_scene(const std::string& path, const LoadOptions& options = {});

// A camera that frames the scene's bounds from +Z, looking down -Z with +Y up.
Camera default_camera(const Scene& scene);

// The camera that --camera names: a decimal index into scene.cameras, or a camera's name (the
// node's name or the glTF camera's own name). Throws Error when there is no such camera.
const Camera& choose_camera(const Scene& scene, const std::string& index_or_name);

}  // namespace vkskel
