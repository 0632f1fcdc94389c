// The guide's checks that need no device: the node grid against the texel-buffer limit.
#include <string>

#include <gtest/gtest.h>

#include "host/error.h"
#include "host/guide.h"

namespace vkskel {
namespace {

// A node grid of as many voxels as the limit fits; one voxel more is refused in one line that
// gives the count, the limit and what to do.
TEST(Guide, NodeGridCapacity) {
    Guide guide;
    guide.node_grid.assign(3, 0);
    EXPECT_NO_THROW(check_node_grid_capacity(guide, 3, "dev"));
    try {
        check_node_grid_capacity(guide, 2, "dev");
        FAIL() << "no error";
    } catch (const Error& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("3 voxels"), std::string::npos) << what;
        EXPECT_NE(what.find("maxTexelBufferElements 2"), std::string::npos) << what;
        EXPECT_NE(what.find("fewer --voxels"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos);
    }
}

}  // namespace
}  // namespace vkskel
