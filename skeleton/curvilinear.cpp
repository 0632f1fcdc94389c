#include "skeleton/curvilinear.h"

#include <algorithm>
#include <climits>
#include <optional>
#include <vector>

namespace vkskel::skeleton {

namespace {

// Protects an edge and its two vertices.
void protect_edge(CellGrid& grid, uint32_t edge) {
    uint8_t* state = grid.data();
    state[edge] |= cell::protect;
    const CellNeighbours& table = grid.neighbours_of(edge);
    for (int n = 0; n < table.face_count; ++n) state[edge + table.faces[n]] |= cell::protect;
}

// The largest lifespan among the squares of X around edge e (at most 4).
int max_square_lifespan(const CellGrid& grid, const DeathMap& dates, uint32_t edge) {
    const CellNeighbours& table = grid.neighbours_of(edge);
    int best = 0;
    for (int n = 0; n < table.coface_count; ++n) {
        const uint32_t square = static_cast<uint32_t>(edge + table.cofaces[n]);
        if (dates.in_x(square)) best = std::max<int>(best, dates.lifespan(grid, square));
    }
    return best;
}

// The online policy: when an edge becomes a facet at iteration k, it is scheduled for
// protection at the first iteration j whose start proves Lifespan > Decenter + threshold.
class OnlinePolicy {
public:
    OnlinePolicy(const CellGrid& grid, const DistanceMaps& maps, Loc1Rule rule, int threads)
        : m_grid(grid), m_maps(maps), m_rule(rule), m_pending(static_cast<size_t>(threads)) {
        // The max-over-squares rule needs the squares' dates so far, recorded as the dates
        // run records them.
        if (rule != Loc1Rule::max_over_squares) return;
        m_dates = DeathMap(grid.cell_count());
        init_dates();
        m_recorder.emplace(m_dates);
    }
    OnlinePolicy(const OnlinePolicy&) = delete;  // m_recorder refers to m_dates
    OnlinePolicy& operator=(const OnlinePolicy&) = delete;

    bool may_not_remove(uint32_t) const { return false; }
    void removed(uint32_t f, uint32_t g, uint32_t k) {
        if (m_recorder) m_recorder->removed(f, g, k);
    }
    void became_facet(uint32_t h, uint32_t k, int thread) {
        if (m_grid.dimension(h) == 1) m_pending[thread].push_back({h, k});
    }
    void begin_iteration(CellGrid& grid, uint32_t k) {
        if (m_recorder) m_recorder->begin_iteration(grid, k);
        schedule_pending();
        if (k >= m_schedule.size()) return;
        // Protect the scheduled edges still in X.
        for (uint32_t edge : m_schedule[k]) {
            if ((grid.state(edge) & cell::present) && !(grid.state(edge) & cell::protect)) {
                protect_edge(grid, edge);
                ++protected_edges;
            }
        }
        m_schedule[k].clear();
    }

    uint64_t protected_edges = 0;

private:
    struct Pending {
        uint32_t edge;
        uint32_t birth;
    };

    void init_dates() {
        for (size_t i = 0; i < m_grid.cell_count(); ++i) {
            m_dates.set(
                static_cast<uint32_t>(i),
                (m_grid.state(static_cast<uint32_t>(i)) & cell::present) ? k_never : k_not_in_x);
        }
    }

    // The first iteration at whose start the edge, still present, passes the threshold.
    void schedule_pending() {
        for (size_t t = 0; t < m_pending.size(); ++t) {
            for (const Pending& p : m_pending[t]) {
                const glm::ivec3 k = m_grid.coords(p.edge);
                const uint32_t threshold =
                    m_rule == Loc1Rule::birth
                        ? p.birth
                        : static_cast<uint32_t>(max_square_lifespan(m_grid, m_dates, p.edge));
                const size_t when =
                    p.birth + static_cast<uint32_t>(m_maps.decenter(k)) + threshold + 1;
                if (when >= m_schedule.size()) m_schedule.resize(when + 1);
                m_schedule[when].push_back(p.edge);
            }
            m_pending[t].clear();
        }
    }

    const CellGrid& m_grid;
    const DistanceMaps& m_maps;
    Loc1Rule m_rule;
    DeathMap m_dates;
    std::optional<DatesPolicy> m_recorder;
    PerThread<std::vector<Pending>> m_pending;
    std::vector<std::vector<uint32_t>> m_schedule;
};

constexpr int k_always = INT32_MAX;

// The lifespan part of the LOC₁ test of an edge of X: k_always for an edge that never dies
// (tunnel loops, cavity surfaces: kept), else Lifespan - threshold; the edge is kept when its
// decenterness is below that, so never when it is not positive (an edge never seen as a facet
// has lifespan 0), and the decenterness is asked only of the others.
int lifespan_margin(const CellGrid& grid, const DeathMap& dates, uint32_t edge, Loc1Rule rule) {
    const uint16_t death = dates.death(edge);
    if (death == k_never) return k_always;
    const int birth = dates.birth<1>(grid, edge);
    const int lifespan = death - birth;
    if (lifespan == 0) return 0;
    return lifespan - (rule == Loc1Rule::birth ? birth : max_square_lifespan(grid, dates, edge));
}

// An edge kept when its decenterness is below margin (> 0).
struct Candidate {
    uint32_t edge;
    glm::ivec3 k;
    int margin;
};

// Appends to edges the candidates whose decenterness Ω̃ - D̃ is below their margin: by maps' Ω
// when it has one, else by probes while their budget lasts, and by Ω computed then for the rest.
void keep_centred(const std::vector<Candidate>& candidates, const DistanceMaps& maps,
                  size_t probe_budget, std::vector<uint32_t>& edges) {
    const std::vector<uint16_t>* omega = maps.omega.empty() ? nullptr : &maps.omega;
    std::vector<uint16_t> computed;
    std::optional<OpeningProbe> probe;
    if (!omega && !candidates.empty()) probe.emplace(maps, probe_budget);
    for (const Candidate& c : candidates) {
        const int bound = maps.d_face(c.k) + c.margin;  // kept when Ω̃ < bound
        std::optional<bool> reaches;
        if (!omega) reaches = probe->reaches(c.k, static_cast<uint16_t>(std::min(bound, 0xFFFF)));
        if (!reaches && !omega) computed = opening_map(maps.dims, maps.d), omega = &computed;
        if (!reaches) reaches = DistanceMaps::face_max(*omega, maps.dims, c.k) >= bound;
        if (!*reaches) edges.push_back(c.edge);
    }
}

}  // namespace

std::vector<uint32_t> loc1_edges(const CellGrid& grid, const DeathMap& dates,
                                 const DistanceMaps& maps, Loc1Rule rule, WorkerPool& pool,
                                 double probe_budget) {
    PerThread<std::vector<uint32_t>> kept(static_cast<size_t>(pool.size()));
    PerThread<std::vector<Candidate>> candidates(static_cast<size_t>(pool.size()));
    grid.for_each_cell_of_dimension(pool, 1, [&](int thread, uint32_t i, glm::ivec3 k) {
        if (!dates.in_x(i)) return;
        const int margin = lifespan_margin(grid, dates, i, rule);
        if (margin == k_always)
            kept[thread].push_back(i);
        else if (margin > 0)
            candidates[thread].push_back({i, k, margin});
    });
    std::vector<uint32_t> edges;
    gather_lists(kept, edges);
    std::vector<Candidate> open;
    gather_lists(candidates, open);
    keep_centred(open, maps, static_cast<size_t>(probe_budget * static_cast<double>(maps.d.size())),
                 edges);
    std::sort(edges.begin(), edges.end());  // visited by plane, not in index order
    return edges;
}

uint32_t first_w_removal(const DeathMap& dates, const std::vector<uint32_t>& edges) {
    uint32_t first = k_unbounded_layers;
    for (uint32_t edge : edges) {
        const uint16_t d = dates.death(edge);
        if (d != k_never) first = std::min<uint32_t>(first, d);
    }
    // An edge not in X (death 0) would mean iteration 0: start from X.
    return std::max<uint32_t>(first, 1);
}

CollapseReport thin_to_curves(CellGrid& grid, const DeathMap& dates,
                              const std::vector<uint32_t>& edges, WorkerPool& pool, bool shortcut) {
    // X as the unconstrained run left it after `skip` iterations (skip = ∞: as it ended, and
    // there is nothing left to do but to protect W).
    const uint32_t first = shortcut ? first_w_removal(dates, edges) : 1;
    const uint32_t skip = first == k_unbounded_layers ? k_unbounded_layers : first - 1;
    if (skip != k_unbounded_layers) restore_from_dates(grid, dates, skip, pool);
    for (uint32_t edge : edges) protect_edge(grid, edge);
    // The run's iterations count those skipped (all of the unconstrained run's when skip = ∞);
    // its pairs are only those removed after the skip.
    if (skip == k_unbounded_layers) return {dates.iterations, 0};
    // A state part-way through the run is not pure: edges and vertices may be free.
    CollapseReport report = par_dir_collapse(grid, k_unbounded_layers, pool, skip == 0);
    report.iterations = report.iterations > 0 ? skip + report.iterations : skip;
    return report;
}

CollapseReport thin_online(CellGrid& grid, const DistanceMaps& maps, Loc1Rule rule,
                           WorkerPool& pool, uint64_t* protected_edges) {
    OnlinePolicy policy(grid, maps, rule, pool.size());
    CollapseReport report = DirCollapse<OnlinePolicy>(grid, policy, pool).run(k_unbounded_layers);
    if (protected_edges) *protected_edges = policy.protected_edges;
    return report;
}

}  // namespace vkskel::skeleton
