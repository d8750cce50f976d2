#pragma once
// Removal of the fluid particles that left the case domain (CaseMeta domainMin/domainMax, the rule of
// particles/DomainCheck.hpp). The solver calls it at each write time and, between writes, whenever the
// engine counts such particles at a chunk boundary.
#include "particles/CarriedState.hpp"
#include "particles/ParticleSet.hpp"
#include <cstddef>
#include <ostream>

namespace sph {

// Removes them from ps, and the matching entries from carried (when it is not empty), keeping the order and
// the ids of the others; logs each removal (the first 1000, then a count) and a summary line. removedTotal,
// the running count over the whole run (earlier runs included), is increased. Returns how many were removed.
template <int D>
std::size_t removeFluidOutsideDomain(ParticleSet<D>& ps, CarriedState<D>& carried, const CaseMeta& meta,
                                     double time, std::size_t& removedTotal, std::ostream& log);

} // namespace sph
