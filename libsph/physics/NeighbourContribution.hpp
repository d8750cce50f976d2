#pragma once
// What one neighbour j adds to fluid particle i, whatever its kind, and the per-particle closing terms.
// The engines' neighbour loops call exactly these two functions.
#include "physics/BoundaryForce.hpp"
#include "physics/FluidPair.hpp"

namespace sph {

// Boundary particles of Monaghan 1994 act on the fluid only through the Lennard-Jones repulsion; they carry
// no SPH density or pressure.
template <int D, class T>
SPH_HD void accumulateNeighbour(const SphParams<D, T>& prm, const FluidState<D, T>& si, const FluidState<D, T>& sj,
                                bool jIsBoundary, ParticleRates<D, T>& out) {
    Vec<D, T> rij = si.x - sj.x;
    T r2 = norm2(rij);
    if (jIsBoundary) {
        accumulateBoundaryPair(prm.lj, rij, r2, out.dvdt);
    } else if (r2 < prm.kernel.radius * prm.kernel.radius) {
        accumulateFluidPair(prm, si, sj, rij, r2, out);
    }
}

// Body force, added once per particle after the neighbour sum.
template <int D, class T> SPH_HD void finishRates(const SphParams<D, T>& prm, ParticleRates<D, T>& out) {
    out.dvdt += prm.g;
}

// The largest radius at which any neighbour contributes: the kernel support or the Lennard-Jones cut-off.
template <int D, class T> SPH_HD T interactionRadius(const SphParams<D, T>& prm) {
    return prm.kernel.radius > prm.lj.r0 ? prm.kernel.radius : prm.lj.r0;
}

} // namespace sph
