#pragma once
// The ghost nodes of the boundary particles for mDBC (physics/Mdbc.hpp): for each boundary particle id its
// ghost position, the mirror image of the particle across the boundary interface. Built once at the start of
// a run from system/seedDict (seed/GhostNodes.hpp) and handed to the engines in EngineSettings, which turn it
// into a per-particle array at setState. Walls do not move, so the table holds for the whole run.
#include "core/Vec.hpp"
#include "particles/ParticleSet.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sph {

template <int D> struct BoundaryGhosts {
    std::vector<std::int64_t> ids;        // increasing
    std::vector<Vec<D, double>> position; // m, ghost of ids[k]

    // The ghost of particle id, or null when the table has none.
    const Vec<D, double>* find(std::int64_t id) const {
        auto it = std::lower_bound(ids.begin(), ids.end(), id);
        if (it == ids.end() || *it != id)
            return nullptr;
        return &position[std::size_t(it - ids.begin())];
    }
};

// The largest distance between a boundary particle of ps and its ghost (m): how much farther than the
// particle itself the fluid its density is taken from may lie (-parallel widens the halo by it).
template <int D> double maxGhostOffset(const BoundaryGhosts<D>& g, const ParticleSet<D>& ps) {
    double reach = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Vec<D, double>* p = ps.kind[i] == ParticleKind::boundary ? g.find(ps.id[i]) : nullptr;
        if (!p)
            continue;
        double d2 = 0;
        for (int k = 0; k < D; ++k)
            d2 += ((*p)[k] - ps.x[k][i]) * ((*p)[k] - ps.x[k][i]);
        reach = std::max(reach, std::sqrt(d2));
    }
    return reach;
}

} // namespace sph
