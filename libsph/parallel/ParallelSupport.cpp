#include "parallel/ParallelSupport.hpp"
#include "run/CaseSetup.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

namespace sph {

template <int D>
Diagnostics globalDiagnostics(const Communicator& comm, const ParticleSet<D>& owned,
                              const Vec<D, double>& g) {
    Diagnostics d = computeDiagnostics(owned, g);
    double sums[7] = {d.fluidMass,     d.momentum[0],    d.momentum[1],    d.momentum[2],
                      d.kineticEnergy, d.internalEnergy, d.potentialEnergy};
    comm.sumInPlace(sums, 7);
    double maxima[3] = {-d.minRho, d.maxRho, d.maxSpeed}; // min rho as the max of its negative: one reduction
    comm.maxInPlace(maxima, 3);
    d.fluidMass = sums[0];
    for (int k = 0; k < 3; ++k)
        d.momentum[k] = sums[1 + k];
    d.kineticEnergy = sums[4];
    d.internalEnergy = sums[5];
    d.potentialEnergy = sums[6];
    d.minRho = -maxima[0];
    d.maxRho = maxima[1];
    d.maxSpeed = maxima[2];
    return d;
}

template <int D> SlabBounds balancedBounds(const Communicator& comm, int axis, const ParticleSet<D>& ps) {
    std::vector<double> coords;
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == ParticleKind::fluid) {
            coords.push_back(ps.x[axis][i]);
            ids.push_back(ps.id[i]);
        }
    return equalCountSlabs(comm, axis, coords, ids);
}

template <int D>
SlabBounds initialBounds(const Communicator& comm, const DecomposeParDict& dict, const CaseMeta& meta,
                         const ParticleSet<D>& ps) {
    const int axis = dict.axis;
    if (dict.method == DecompositionMethod::balanced)
        return balancedBounds(comm, axis, ps);
    double lo = meta.domainMin[axis], hi = meta.domainMax[axis];
    if (!(hi > lo)) {
        lo = std::numeric_limits<double>::infinity();
        hi = -lo;
        for (double c : ps.x[axis]) {
            lo = std::min(lo, c);
            hi = std::max(hi, c);
        }
        lo = comm.min(lo);
        hi = comm.max(hi);
    }
    return equalWidthSlabs(comm.size(), axis, lo, hi);
}

template <int D>
double shareBoundaryGhosts(const Communicator& comm, EngineSettings<D>& settings,
                           const std::filesystem::path& caseDir, const ParticleSet<D>& ps) {
    static_assert(std::is_trivially_copyable_v<Vec<D, double>>, "the ghost table travels as bytes");
    if (settings.params.boundary != BoundaryType::mdbc)
        return 0.0;
    std::string blob;
    collectively(comm, [&] {
        if (comm.rank() != 0)
            return;
        attachBoundaryGhosts<D>(settings, caseDir, ps);
        const BoundaryGhosts<D>& g = *settings.ghosts;
        const double reach = maxGhostOffset(g, ps);
        const std::uint64_t n = g.ids.size();
        blob.resize(sizeof n + sizeof reach + n * (sizeof(std::int64_t) + sizeof(Vec<D, double>)));
        char* at = blob.data();
        auto put = [&](const void* src, std::size_t bytes) {
            if (bytes)
                std::memcpy(at, src, bytes);
            at += bytes;
        };
        put(&n, sizeof n);
        put(&reach, sizeof reach);
        put(g.ids.data(), n * sizeof(std::int64_t));
        put(g.position.data(), n * sizeof(Vec<D, double>));
    });
    comm.broadcast(blob, 0);
    std::uint64_t n = 0;
    double reach = 0;
    const char* at = blob.data();
    auto get = [&](void* dst, std::size_t bytes) {
        if (bytes)
            std::memcpy(dst, at, bytes);
        at += bytes;
    };
    get(&n, sizeof n);
    get(&reach, sizeof reach);
    if (comm.rank() != 0) {
        auto g = std::make_shared<BoundaryGhosts<D>>();
        g->ids.resize(n);
        g->position.resize(n);
        get(g->ids.data(), n * sizeof(std::int64_t));
        get(g->position.data(), n * sizeof(Vec<D, double>));
        settings.ghosts = std::move(g);
    }
    return reach;
}

template Diagnostics globalDiagnostics<2>(const Communicator&, const ParticleSet<2>&, const Vec<2, double>&);
template Diagnostics globalDiagnostics<3>(const Communicator&, const ParticleSet<3>&, const Vec<3, double>&);
template SlabBounds balancedBounds<2>(const Communicator&, int, const ParticleSet<2>&);
template SlabBounds balancedBounds<3>(const Communicator&, int, const ParticleSet<3>&);
template SlabBounds initialBounds<2>(const Communicator&, const DecomposeParDict&, const CaseMeta&,
                                     const ParticleSet<2>&);
template SlabBounds initialBounds<3>(const Communicator&, const DecomposeParDict&, const CaseMeta&,
                                     const ParticleSet<3>&);
template double shareBoundaryGhosts<2>(const Communicator&, EngineSettings<2>&, const std::filesystem::path&,
                                       const ParticleSet<2>&);
template double shareBoundaryGhosts<3>(const Communicator&, EngineSettings<3>&, const std::filesystem::path&,
                                       const ParticleSet<3>&);

} // namespace sph
