#pragma once
// Lennard-Jones repulsive boundary particles (Monaghan 1994, eq. 4.1):
//   f(r) = D [ (r0/r)^p1 - (r0/r)^p2 ] r / r^2   for r < r0, zero otherwise,
// an acceleration on the fluid particle along r = x_fluid - x_boundary. With p1 > p2 the force is repulsive and
// vanishes continuously at r = r0.
#include "physics/SphParams.hpp"

namespace sph {

template <class T> SPH_HD T intPow(T x, int n) {
    T r = T(1);
    for (int k = 0; k < n; ++k) r *= x;
    return r;
}

template <int D, class T>
SPH_HD void accumulateBoundaryPair(const LennardJonesParams<T>& lj, const Vec<D, T>& r, T r2, Vec<D, T>& dvdt) {
    if (r2 >= lj.r0 * lj.r0 || r2 <= T(0)) return;
    T s = lj.r0 / sqrt(r2);
    T f = lj.D * (intPow(s, lj.p1) - intPow(s, lj.p2)) / r2;
    dvdt += f * r;
}

} // namespace sph
