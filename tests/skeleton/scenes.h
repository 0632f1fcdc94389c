#pragma once
// Small triangle scenes for the voxelization and pipeline tests.
#include <vector>

#include <glm/glm.hpp>

namespace vkskel::skeleton::testing {

// The 12 triangles of an axis-aligned box's surface.
inline void add_box(std::vector<glm::vec3>& out, glm::vec3 lo, glm::vec3 hi) {
    const glm::vec3 c[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z},
                            {lo.x, hi.y, lo.z}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z},
                            {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
    const int faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1},
                             {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 5, 6, 2}};
    for (const auto& f : faces) {
        out.insert(out.end(), {c[f[0]], c[f[1]], c[f[2]], c[f[0]], c[f[2]], c[f[3]]});
    }
}

inline void add_quad(std::vector<glm::vec3>& out, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                     glm::vec3 d) {
    out.insert(out.end(), {a, b, c, a, c, d});
}

}  // namespace vkskel::skeleton::testing
