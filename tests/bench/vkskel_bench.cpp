// The benchmark's helpers (not a test). `vkskel_bench SCENE`: the traversal yardstick, one set
// of rays per scene (camera rays and one diffuse bounce from their hits) traced by vkskel's
// bvh_trace kernel on the Vulkan device and by Embree 3's rtcIntersect1 on the same cores, the
// same triangles and rays, each the fastest of ROUNDS (default 7) interleaved rounds; prints one
// JSON line: scene, rays, vkskel_mrays, embree_mrays, ratio_vs_embree.
// `vkskel_bench relmse TEST.exr REF.exr`: the relMSE of an image.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include <embree3/rtcore.h>

#include "host/bvh_trace.h"
#include "host/error.h"
#include "host/output_exr.h"
#include "host/scene_gltf.h"
#include "shared/sampling.h"

namespace vkskel {
namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

shared::BvhRay make_ray(glm::vec3 origin, glm::vec3 direction) {
    shared::BvhRay r;
    r.origin = origin;
    r.tmin = 0.0f;
    r.direction = direction;
    r.tmax = 1e30f;
    return r;
}

// Pinhole rays through pixel centres, as wf_camera makes them.
std::vector<shared::BvhRay> camera_rays(const Camera& camera, int width, int height) {
    glm::vec3 right = glm::normalize(glm::cross(camera.forward, camera.up));
    glm::vec3 up = glm::cross(right, camera.forward);
    float tan_half = std::tan(0.5f * camera.yfov), aspect = float(width) / float(height);
    std::vector<shared::BvhRay> rays;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            glm::vec2 ndc = 2.0f * glm::vec2((x + 0.5f) / width, (y + 0.5f) / height) - 1.0f;
            glm::vec3 d =
                camera.forward + ndc.x * tan_half * aspect * right - ndc.y * tan_half * up;
            rays.push_back(make_ray(camera.position, glm::normalize(d)));
        }
    return rays;
}

// One cosine-distributed bounce off each camera ray's hit (CPU traversal finds the hits).
std::vector<shared::BvhRay> bounce_rays(const Bvh& bvh,
                                        const std::vector<shared::BvhRay>& primary) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<shared::BvhRay> rays;
    for (const auto& p : primary) {
        Ray ray{p.origin, p.direction, p.tmin, p.tmax};
        Hit hit;
        if (!intersect_closest(bvh, ray, hit)) continue;
        const auto& t = bvh.triangles[hit.triangle];
        glm::vec3 n = glm::normalize(glm::cross(glm::vec3(t.v1 - t.v0), glm::vec3(t.v2 - t.v0)));
        if (glm::dot(n, p.direction) > 0) n = -n;
        glm::vec3 x = p.origin + hit.t * p.direction;
        shared::Frame frame = shared::frame_from_normal(n);
        glm::vec3 d =
            shared::frame_to_world(frame, shared::sample_cosine_hemisphere({u(rng), u(rng)}));
        rays.push_back(make_ray(x + 1e-4f * std::max(1.0f, shared::max3(glm::abs(x))) * n, d));
    }
    return rays;
}

// Embree's closest hits on the same triangles, traced by `threads` threads.
class EmbreeTracer {
public:
    EmbreeTracer(const Bvh& bvh, int threads);
    ~EmbreeTracer();
    EmbreeTracer(const EmbreeTracer&) = delete;
    EmbreeTracer& operator=(const EmbreeTracer&) = delete;

    // Seconds to trace all rays.
    double trace(const std::vector<shared::BvhRay>& rays) const;

private:
    void trace_range(const std::vector<shared::BvhRay>& rays, size_t begin, size_t end) const;

    int m_threads;
    RTCDevice m_device;
    RTCScene m_scene;
};

EmbreeTracer::EmbreeTracer(const Bvh& bvh, int threads)
    : m_threads(threads),
      m_device(rtcNewDevice(("threads=" + std::to_string(threads)).c_str())),
      m_scene(rtcNewScene(m_device)) {
    RTCGeometry geometry = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
    size_t count = bvh.triangles.size();
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * count));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), count));
    for (size_t i = 0; i < count; ++i) {
        const glm::vec4* v[3] = {&bvh.triangles[i].v0, &bvh.triangles[i].v1, &bvh.triangles[i].v2};
        for (int k = 0; k < 3; ++k) {
            for (int c = 0; c < 3; ++c) vertices[9 * i + 3 * k + c] = (*v[k])[c];
            indices[3 * i + k] = unsigned(3 * i + k);
        }
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(m_scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
    rtcCommitScene(m_scene);
}

EmbreeTracer::~EmbreeTracer() {
    rtcReleaseScene(m_scene);
    rtcReleaseDevice(m_device);
}

void EmbreeTracer::trace_range(const std::vector<shared::BvhRay>& rays, size_t begin,
                               size_t end) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t i = begin; i < end; ++i) {
        RTCRayHit rh{};
        const auto& r = rays[i];
        rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
        rh.ray.dir_x = r.direction.x, rh.ray.dir_y = r.direction.y, rh.ray.dir_z = r.direction.z;
        rh.ray.tnear = r.tmin, rh.ray.tfar = r.tmax, rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_scene, &context, &rh);
    }
}

double EmbreeTracer::trace(const std::vector<shared::BvhRay>& rays) const {
    double start = now();
    std::vector<std::thread> pool;
    for (int t = 0; t < m_threads; ++t)
        pool.emplace_back([&, t] {
            trace_range(rays, rays.size() * t / m_threads, rays.size() * (t + 1) / m_threads);
        });
    for (auto& thread : pool) thread.join();
    return now() - start;
}

// The fastest of several rounds per tracer, the rounds interleaved (vkskel texel, vkskel
// storage, Embree) so that load from other work on the machine falls on all three alike.
struct Timings {
    double texel = 1e30;
    double storage = 1e30;
    double embree = 1e30;
};

Timings time_tracers(const Bvh& bvh, const std::vector<shared::BvhRay>& rays, int threads,
                     int rounds) {
    Device device(DeviceOptions{});
    BvhTracer texel(device, bvh, BvhBinding::texel);
    BvhTracer storage(device, bvh, BvhBinding::storage);
    EmbreeTracer embree(bvh, threads);
    Timings best;
    for (int round = 0; round < rounds; ++round) {
        texel.trace(rays);
        best.texel = std::min(best.texel, texel.last_seconds());
        storage.trace(rays);
        best.storage = std::min(best.storage, storage.last_seconds());
        best.embree = std::min(best.embree, embree.trace(rays));
    }
    return best;
}

// relMSE of an image against a reference: mean over pixels and channels of
// (x - ref)^2 / (ref^2 + 0.01).
int relmse(const std::string& test_path, const std::string& ref_path) {
    Image test = read_exr(test_path), ref = read_exr(ref_path);
    if (test.rgb.size() != ref.rgb.size()) throw Error("relmse: the images differ in size");
    double sum = 0;
    for (size_t i = 0; i < ref.rgb.size(); ++i) {
        double d = double(test.rgb[i]) - ref.rgb[i];
        sum += d * d / (double(ref.rgb[i]) * ref.rgb[i] + 0.01);
    }
    std::printf("%.6g\n", sum / double(ref.rgb.size()));
    return 0;
}

int run(int argc, char** argv) {
    if (argc == 4 && std::string(argv[1]) == "relmse") return relmse(argv[2], argv[3]);
    if (argc < 2)
        throw Error(
            "usage: vkskel_bench SCENE [WIDTH] [THREADS] [ROUNDS] | vkskel_bench relmse "
            "TEST.exr REF.exr");
    std::string path = argv[1];
    int width = argc > 2 ? std::atoi(argv[2]) : 512;
    int threads =
        argc > 3 ? std::atoi(argv[3]) : int(std::max(1u, std::thread::hardware_concurrency()));
    int rounds = argc > 4 ? std::atoi(argv[4]) : 7;
    if (width < 1 || threads < 1 || rounds < 1)
        throw Error("WIDTH, THREADS and ROUNDS must be positive integers");
    Scene scene = load_scene(path, {[](const std::string&) {}});
    Camera camera = scene.cameras.empty() ? default_camera(scene) : scene.cameras.front();
    int height = int(std::round(width / (camera.aspect > 0 ? camera.aspect : 1.0f)));
    Bvh bvh = build_bvh(scene.positions);
    auto rays = camera_rays(camera, width, height);
    auto bounces = bounce_rays(bvh, rays);
    rays.insert(rays.end(), bounces.begin(), bounces.end());
    Timings best = time_tracers(bvh, rays, threads, rounds);
    auto mrays = [&](double seconds) { return double(rays.size()) / seconds * 1e-6; };
    std::printf(
        "{\"scene\": \"%s\", \"rays\": %zu, \"vkskel_mrays\": %.3f, \"embree_mrays\": %.3f, "
        "\"ratio_vs_embree\": %.3f, \"vkskel_storage_buffer_mrays\": %.3f}\n",
        std::filesystem::path(path).stem().c_str(), rays.size(), mrays(best.texel),
        mrays(best.embree), best.embree / best.texel, mrays(best.storage));
    return 0;
}

}  // namespace
}  // namespace vkskel

int main(int argc, char** argv) {
    try {
        return vkskel::run(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "vkskel_bench: " << e.what() << "\n";
        return 1;
    }
}
