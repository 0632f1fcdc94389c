#include <gtest/gtest.h>
#include "host/scene_gltf.h"
TEST(SceneGltf, Placeholder) {}
