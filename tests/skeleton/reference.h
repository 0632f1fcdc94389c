#pragma once
// A literal, slow ParDirCollapse for tiny complexes: every set of Alg. 1 (free pairs, Border,
// L, each step's G) recomputed by full scans, straight from the definitions, on unpadded
// Khalimsky coordinates. The tests hold the fast engine to it.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "skeleton/complex.h"
#include "skeleton/dates.h"

namespace vkskel::skeleton::testing {

struct RefComplex {
    glm::ivec3 k{0};
    std::vector<uint8_t> present, protect;
    std::vector<uint16_t> death;  // 0: not in X, k_never: still there

    size_t index(glm::ivec3 c) const {
        return static_cast<size_t>(c.x) +
               static_cast<size_t>(k.x) *
                   (static_cast<size_t>(c.y) + static_cast<size_t>(k.y) * static_cast<size_t>(c.z));
    }
    glm::ivec3 coords(size_t i) const {
        return {static_cast<int>(i % k.x), static_cast<int>(i / k.x % k.y),
                static_cast<int>(i / k.x / k.y)};
    }
    bool inside(glm::ivec3 c) const {
        return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < k.x && c.y < k.y && c.z < k.z;
    }
    static int dim(glm::ivec3 c) { return (c.x & 1) + (c.y & 1) + (c.z & 1); }

    // Present cofaces of c (even coordinate moved by ±1).
    std::vector<glm::ivec3> cofaces(glm::ivec3 c) const {
        std::vector<glm::ivec3> out;
        for (int axis = 0; axis < 3; ++axis) {
            if (c[axis] & 1) continue;
            for (int s : {-1, 1}) {
                glm::ivec3 d = c;
                d[axis] += s;
                if (inside(d) && present[index(d)]) out.push_back(d);
            }
        }
        return out;
    }
    // Every face of c, c included (odd coordinates moved by -1, 0 or +1).
    std::vector<glm::ivec3> closure(glm::ivec3 c) const {
        std::vector<glm::ivec3> out;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const glm::ivec3 d(dx, dy, dz);
                    bool ok = true;
                    for (int a = 0; a < 3; ++a) ok = ok && (d[a] == 0 || (c[a] & 1));
                    if (ok) out.push_back(c + d);
                }
        return out;
    }
};

// From the engine's grid (presence and protect bits).
inline RefComplex to_reference(const CellGrid& grid) {
    RefComplex r;
    r.k = grid.khalimsky_dims();
    const size_t n = static_cast<size_t>(r.k.x) * r.k.y * r.k.z;
    r.present.resize(n), r.protect.resize(n), r.death.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const uint8_t s = grid.state(grid.index(r.coords(i)));
        r.present[i] = s & cell::present;
        r.protect[i] = (s & cell::protect) ? 1 : 0;
        r.death[i] = r.present[i] ? k_never : k_not_in_x;
    }
    return r;
}

// ParDirCollapse(X, W, ℓ) by the book; returns the number of iterations that removed pairs.
inline uint32_t reference_collapse(RefComplex& x, uint32_t layers) {
    const size_t n = x.present.size();
    uint32_t done = 0;
    for (uint32_t k = 1; k <= layers; ++k) {
        // Border(X) at the start: the f of every free pair, W or not (the paper's border faces
        // contain a free face); L = its closure. The loop goes on while some g is not in W.
        std::vector<uint8_t> in_l(n, 0);
        bool any = false;
        for (size_t i = 0; i < n; ++i) {
            if (!x.present[i]) continue;
            const auto co = x.cofaces(x.coords(i));
            if (co.size() != 1) continue;
            any = any || !x.protect[i];
            for (const glm::ivec3& c : x.closure(co[0])) in_l[x.index(c)] = 1;
        }
        if (!any) break;
        for (int t = 0; t < 3; ++t) {
            for (int s = 0; s < 2; ++s) {
                for (int d = 3; d >= 1; --d) {
                    // G from the current X, then removed all at once.
                    std::vector<std::array<size_t, 2>> g_set;
                    for (size_t i = 0; i < n; ++i) {
                        if (!x.present[i] || x.protect[i]) continue;
                        const glm::ivec3 g = x.coords(i);
                        const auto co = x.cofaces(g);
                        if (co.size() != 1 || RefComplex::dim(co[0]) != d) continue;
                        const glm::ivec3 v = co[0] - g;
                        if (v[t] == 0 || (v[t] > 0) != (s == 1) || !in_l[x.index(co[0])]) continue;
                        g_set.push_back({x.index(co[0]), i});
                    }
                    for (const auto& p : g_set) {
                        x.present[p[0]] = x.present[p[1]] = 0;
                        x.death[p[0]] = x.death[p[1]] = static_cast<uint16_t>(k);
                    }
                }
            }
        }
        done = k;
    }
    return done;
}

}  // namespace vkskel::skeleton::testing
