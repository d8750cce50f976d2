#include "run/OutOfDomain.hpp"
#include "core/Error.hpp"
#include "io/TimeDirectories.hpp"
#include "parallel/ParticleRecords.hpp"
#include "particles/DomainCheck.hpp"
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

namespace sph {

template <int D>
std::size_t removeFluidOutsideDomain(ParticleSet<D>& ps, CarriedState<D>& carried, const CaseMeta& meta,
                                     double time, std::size_t& removedTotal, std::ostream& log) {
    if (!hasDomain<D>(meta))
        return 0;
    const bool withCarried = !carried.empty();
    if (withCarried && carried.size() != ps.size())
        throw Error(
            fmt::format("carried state for {} particles, particle set of {}", carried.size(), ps.size()));
    constexpr std::size_t kMaxLogged = 1000;
    std::size_t j = 0, removed = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        double x[D];
        for (int k = 0; k < D; ++k)
            x[k] = ps.x[k][i];
        if (ps.kind[i] == ParticleKind::fluid &&
            outsideDomain<D>(meta.domainMin.data(), meta.domainMax.data(), x)) {
            if (removed < kMaxLogged)
                fmt::print(log,
                           "--> out of domain: removed fluid particle id {} at x = ({:.6g}) m, time {} s\n",
                           ps.id[i], fmt::join(x, x + D, ", "), timeName(time));
            ++removed;
            continue;
        }
        if (j != i) {
            // Through the record the decomposition migrates particles with, so that every ParticleSet field
            // is listed in one place (packParticle / storeParticle) and none can be left behind here.
            storeParticle(ps, j, packParticle(ps, i));
            if (withCarried)
                carried.moveEntry(i, j);
        }
        ++j;
    }
    if (removed == 0)
        return 0;
    ps.resize(j);
    if (withCarried)
        carried.resize(j);
    removedTotal += removed;
    if (removed > kMaxLogged)
        fmt::print(log, "--> ... and {} more\n", removed - kMaxLogged);
    fmt::print(log, "--> out of domain: {} fluid particles removed at time {} s ({} in all, {} fluid left)\n",
               removed, timeName(time), removedTotal, ps.countKind(ParticleKind::fluid));
    return removed;
}

template std::size_t removeFluidOutsideDomain<2>(ParticleSet<2>&, CarriedState<2>&, const CaseMeta&, double,
                                                 std::size_t&, std::ostream&);
template std::size_t removeFluidOutsideDomain<3>(ParticleSet<3>&, CarriedState<3>&, const CaseMeta&, double,
                                                 std::size_t&, std::ostream&);

} // namespace sph
