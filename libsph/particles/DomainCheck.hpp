#pragma once
// The out-of-domain rule, defined once for the solver (which removes such fluid particles) and both engines
// (which count them between writes): a position is outside when any coordinate is below domainMin, above
// domainMax or not a number. A case without a domain (max <= min on every axis) has no outside.
#include "core/HostDevice.hpp"
#include "particles/ParticleSet.hpp"

namespace sph {

template <int D> inline bool hasDomain(const CaseMeta& m) {
    bool any = false;
    for (int k = 0; k < D; ++k)
        any = any || m.domainMax[k] > m.domainMin[k];
    return any;
}

// lo, hi: D (or more) bounds in m; x: D coordinates in m.
template <int D> SPH_HD bool outsideDomain(const double* lo, const double* hi, const double* x) {
    bool out = false;
    for (int k = 0; k < D; ++k)
        out = out || !(x[k] >= lo[k] && x[k] <= hi[k]);
    return out;
}

} // namespace sph
