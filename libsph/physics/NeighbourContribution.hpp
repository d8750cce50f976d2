#pragma once
// What one neighbour j adds to fluid particle i, whatever its kind, and the per-particle closing terms.
// The engines' neighbour loops call exactly these two functions.
#include "physics/BoundaryForce.hpp"
#include "physics/FluidPair.hpp"

namespace sph {

// Boundary particles of Monaghan 1994 act on the fluid only through the Lennard-Jones repulsion; they carry
// no SPH density or pressure. Dynamic boundary particles (DBC, Crespo et al. 2007) act on fluid particle i as
// fluid particles at rest do, through the pressure of their own density (Tait), the viscosity and the
// continuity term; the fluid-only terms (XSPH, density diffusion) leave them out.
template <int D, class T, class Scheme = RuntimeScheme>
SPH_HD void accumulateNeighbour(const SphParams<D, T>& prm, const FluidState<D, T>& si, const FluidState<D, T>& sj,
                                bool jIsBoundary, ParticleRates<D, T>& out) {
    Vec<D, T> rij = si.x - sj.x;
    T r2 = norm2(rij);
    if (jIsBoundary && Scheme::boundary(prm) == BoundaryType::lennardJones) {
        accumulateBoundaryPair(prm.lj, rij, r2, out.dvdt);
    } else if (r2 < prm.kernel.radius * prm.kernel.radius) {
        accumulateFluidPair<D, T, Scheme>(prm, si, sj, rij, r2, out, !jIsBoundary);
    }
}

// DBC: the density rate of a dynamic boundary particle i, by the continuity equation over its fluid neighbours
// only (Crespo et al. 2007; boundary-boundary pairs do not interact, as in DualSPHysics):
//   d rho_i/dt = sum_{j fluid} m_j v_ij . grad_i W_ij.
template <int D, class T, class Scheme = RuntimeScheme>
SPH_HD void accumulateBoundaryDensity(const SphParams<D, T>& prm, const FluidState<D, T>& si,
                                      const FluidState<D, T>& sj, bool jIsBoundary, ParticleRates<D, T>& out) {
    if (jIsBoundary) return;
    Vec<D, T> rij = si.x - sj.x;
    T r2 = norm2(rij);
    if (!(r2 < prm.kernel.radius * prm.kernel.radius)) return;
    KernelValue<T> kv = evalKernel<Scheme>(prm.kernel, r2);
    out.drhodt += sj.m * kv.F * dot(si.v - sj.v, rij);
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
