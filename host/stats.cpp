#include "host/stats.h"

#include <nlohmann/json.hpp>

#include "host/atomic_file.h"

namespace vkskel {
namespace {

using Json = nlohmann::ordered_json;

// Sets json[key] = value when the optional holds one.
template <typename T>
void put(Json& json, const char* key, const std::optional<T>& value) {
    if (value) json[key] = *value;
}

// The "seconds" object: only the stages that ran.
Json seconds_json(const StageSeconds& s) {
    Json json = Json::object();
    put(json, "load", s.load);
    put(json, "bvh", s.bvh);
    put(json, "voxelize", s.voxelize);
    put(json, "skeleton", s.skeleton);
    put(json, "importance", s.importance);
    put(json, "pipelines", s.pipelines);
    put(json, "render", s.render);
    put(json, "first_sample", s.first_sample);
    put(json, "total", s.total);
    return json;
}

// The "skeleton" object.
Json skeleton_json(const SkeletonStats& s) {
    return Json{{"grid", s.grid},
                {"origin", s.origin},
                {"voxel_size", s.voxel_size},
                {"void_voxels", s.void_voxels},
                {"nodes", s.nodes},
                {"edges", s.edges},
                {"betti_void", s.betti_void},
                {"betti_skeleton", s.betti_skeleton}};
}

}  // namespace

std::string to_json(const RunStats& stats) {
    Json json = Json::object();
    if (!stats.version.empty()) json["version"] = stats.version;
    if (stats.device) json["device"] = {{"name", stats.device->name}, {"type", stats.device->type}};
    if (!stats.scene.empty()) json["scene"] = stats.scene;
    put(json, "width", stats.width);
    put(json, "height", stats.height);
    put(json, "spp", stats.spp);
    put(json, "seed", stats.seed);
    put(json, "sampling", stats.sampling);
    Json seconds = seconds_json(stats.seconds);
    if (!seconds.empty()) json["seconds"] = std::move(seconds);
    if (stats.rays)
        json["rays"] = {{"extension", stats.rays->extension}, {"shadow", stats.rays->shadow}};
    put(json, "mrays_per_second", stats.mrays_per_second);
    if (stats.skeleton) json["skeleton"] = skeleton_json(*stats.skeleton);
    if (!stats.kernel_seconds.empty()) {
        Json kernels = Json::object();
        for (const auto& [name, seconds] : stats.kernel_seconds) kernels[name] = seconds;
        json["kernels"] = std::move(kernels);
    }
    // Invalid UTF-8 (a scene path, a device name) is replaced rather than thrown on.
    return json.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

void write_stats(const std::string& path, const RunStats& stats) {
    write_text_atomically(path, to_json(stats));
}

}  // namespace vkskel
