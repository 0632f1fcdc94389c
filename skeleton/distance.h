#pragma once
// The distance map D (6-distance from a void voxel to the nearest non-void voxel, the outside
// of the grid counting as non-void), the opening function Ω (radius of the largest maximal
// ball that contains a voxel) and their extension to lower faces, D̃, Ω̃ and the
// decenterness Ω̃ - D̃ (sect. 4.2).
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/parallel.h"

namespace vkskel::skeleton {

// D per voxel (0 off the void), exact, by separable 1D passes (L1 is a sum over axes).
std::vector<uint16_t> distance_map(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool);

// Ω per voxel: max{ D(y) : d1(x, y) < D(y) } on the void, 0 elsewhere. Ball centres by
// decreasing radius, one multi-source BFS per radius that carries the remaining reach and
// skips voxels already reached with at least that reach; only centres with no 6-neighbour of
// D + 1 (whose ball is not inside a neighbour's) are seeded. The reach is kept in bytes when
// every radius fits in one (half the memory traffic), else, or with wide_reach, in 16 bits.
std::vector<uint16_t> opening_map(glm::ivec3 dims, const std::vector<uint16_t>& distance,
                                  bool wide_reach = false);

// Maps per voxel and their face extensions. omega may be left empty (OpeningProbe answers for
// single faces from d alone).
struct DistanceMaps {
    glm::ivec3 dims{0};
    std::vector<uint16_t> d;
    std::vector<uint16_t> omega;

    // The max of a voxel map over the cubes that contain the face at Khalimsky coords k (8 for
    // a vertex, 4 for an edge, 2 for a square, 1 for a cube; cubes off the grid count 0).
    static uint16_t face_max(const std::vector<uint16_t>& map, glm::ivec3 dims, glm::ivec3 k);
    uint16_t d_face(glm::ivec3 k) const { return face_max(d, dims, k); }
    uint16_t omega_face(glm::ivec3 k) const { return face_max(omega, dims, k); }
    // Ω̃(f) - D̃(f) >= 0.
    int decenter(glm::ivec3 k) const { return omega_face(k) - d_face(k); }
};

// D, and Ω unless with_opening is false.
DistanceMaps compute_distance_maps(glm::ivec3 dims, const std::vector<uint8_t>& void_mask,
                                   WorkerPool& pool, bool with_opening = true);

// Ω̃ at single faces from D alone, for when few faces need it (the two-run LOC₁ asks only about
// the edges that pass their lifespan test), at a cost bounded by a budget of voxel visits over
// all queries. The balls that hold a voxel v are those of the voxels y with D(y) > d1(v, y);
// every voxel p of a monotone path from v to such a y has D(p) > d1(v, p) (D is 1-Lipschitz),
// so a BFS from the face's voxels that goes on only through voxels whose D exceeds their BFS
// distance meets every such y at its distance. Not for concurrent use.
class OpeningProbe {
public:
    OpeningProbe(const DistanceMaps& maps, size_t budget);
    // Whether Ω̃ at Khalimsky coords k is at least bound; nothing once the budget is spent.
    std::optional<bool> reaches(glm::ivec3 k, uint16_t bound);

private:
    // Marks v visited (charging the budget); false when it already was.
    bool visit(uint32_t v);
    void clear_visits();

    const DistanceMaps& m_maps;
    uint16_t m_max_d = 0;
    size_t m_budget;
    std::vector<uint64_t> m_visited;  // a bit per voxel
    std::vector<uint32_t> m_visits, m_frontier, m_next;
};

}  // namespace vkskel::skeleton
