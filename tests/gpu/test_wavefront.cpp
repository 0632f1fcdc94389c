// The wavefront's schedule never changes the image: a wave's bounces in submissions of 1, 3 or
// all of them (so that it ends early, or runs every bounce), and waves smaller than the image,
// give the same film, bit for bit. A submission that ends the wave must still trace the shadow
// rays of the last shade: with one bounce per submission the last paths of a wave often end
// with queued shadow rays and no extension ray. A film too large for one binding is bound a
// window at a time; forced here on a small one, the windows must give the same film too.
#include <gtest/gtest.h>

#include "host/scene_gltf.h"
#include "in_process.h"

namespace vkskel::test {
namespace {

Image render_cornell(uint32_t pool_paths, uint32_t bounces_per_submit,
                     bool film_in_windows = false) {
    Scene scene = load_scene(std::string(VKSKEL_SCENES_DIR) + "/cornell-box.gltf");
    RenderOptions options;
    options.width = options.height = 32;
    options.spp = 4;
    options.pool_paths = pool_paths;
    options.bounces_per_submit = bounces_per_submit;
    options.film_in_windows = film_in_windows;
    return render_in_process(scene, scene.cameras.at(0), options);
}

TEST(Wavefront, ScheduleDoesNotChangeTheImage) {
    Image base = render_cornell(0, 8);
    ASSERT_GT(mean_of(base), 0.0);
    EXPECT_EQ(render_cornell(0, 1).rgb, base.rgb) << "one bounce per submission";
    EXPECT_EQ(render_cornell(0, 3).rgb, base.rgb) << "three bounces per submission";
    EXPECT_EQ(render_cornell(0, 1000).rgb, base.rgb) << "every bounce in one submission";
    EXPECT_EQ(render_cornell(100, 8).rgb, base.rgb) << "waves of 100 paths";
    Image windowed = render_cornell(100, 8, true);
    EXPECT_EQ(windowed.rgb, base.rgb) << "the film bound a window at a time";
    EXPECT_EQ(windowed.albedo, base.albedo) << "the film bound a window at a time";
}

}  // namespace
}  // namespace vkskel::test
