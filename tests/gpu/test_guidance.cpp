// Skeleton guidance where it cannot help: an open box lit from the camera's side has a void
// whose skeleton points nowhere useful, and mis must then be no noisier than BRDF sampling
// (the summed per-pixel variance of the mean, at equal spp, within a noise margin).
#include <numeric>

#include <gtest/gtest.h>

#include "host/output_exr.h"
#include "support/gltf_writer.h"
#include "support/run_vkskel.h"

namespace vkskel::test {
namespace {

// A grey box open toward +z; a light panel beside the camera, facing into the box.
TestScene open_box() {
    TestScene scene;
    int grey = scene.material({});
    TestMaterial light;
    light.base_color = glm::vec3(0.0f);
    light.emission = glm::vec3(8.0f);
    int lamp = scene.material(light);
    float s = 1.0f;
    scene.quad(grey, {-s, -s, -s}, {s, -s, -s}, {s, s, -s}, {-s, s, -s});   // back
    scene.quad(grey, {-s, -s, -s}, {-s, -s, s}, {s, -s, s}, {s, -s, -s});   // floor
    scene.quad(grey, {-s, s, -s}, {s, s, -s}, {s, s, s}, {-s, s, s});       // ceiling
    scene.quad(grey, {-s, -s, -s}, {-s, s, -s}, {-s, s, s}, {-s, -s, s});   // left
    scene.quad(grey, {s, -s, -s}, {s, -s, s}, {s, s, s}, {s, s, -s});       // right
    float z = 3.2f;
    scene.quad(lamp, {0.6f, -0.4f, z}, {0.6f, 0.4f, z}, {1.4f, 0.4f, z}, {1.4f, -0.4f, z});
    TestCamera camera;
    camera.position = glm::vec3(0.0f, 0.0f, 3.0f);
    camera.target = glm::vec3(0.0f);
    camera.yfov = 0.8f;
    scene.camera(camera);
    return scene;
}

double summed_variance(const TempDir& dir, const std::string& sampling) {
    RunResult run = run_vkskel("--scene " + dir.file("box.gltf") + " --out " + dir.file(sampling + ".exr") +
                               " --width 48 --spp 64 --seed 5 --quiet --sampling " + sampling);
    EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
    Image image = read_exr(dir.file(sampling + ".exr"));
    return std::accumulate(image.variance.begin(), image.variance.end(), 0.0);
}

// Without the rule that nodes seeing a light are not guided toward it, this fails (mis 1.34x the
// variance of brdf): the lobe duplicates next-event estimation and its misses leave the box.
TEST(Guidance, NoWorseThanBrdfWhereTheSkeletonCannotHelp) {
    TempDir dir;
    open_box().write(dir.file("box.gltf"));
    double brdf = summed_variance(dir, "brdf");
    double mis = summed_variance(dir, "mis");
    ASSERT_GT(brdf, 0.0);
    // The summed variance over 48 x 48 pixels is itself estimated within a few percent.
    EXPECT_LT(mis, 1.15 * brdf) << "mis " << mis << " brdf " << brdf;
}

}  // namespace
}  // namespace vkskel::test
