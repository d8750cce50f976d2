#pragma once
// The fluid-fluid pair evaluator (HOOMD-style): given one pair's data it adds j's contribution to i's rates.
// Both engines call accumulateFluidPair in their neighbour loops; only the loops differ.
//
// Monaghan 1994 (J. Comput. Phys. 110:399):
//   continuity   d rho_i/dt = sum_j m_j v_ij . grad_i W_ij                                    (eq. 2.2)
//   momentum     d v_i/dt   = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W_ij + g    (eq. 2.3)
//   energy       d e_i/dt   = 1/2 sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) v_ij . grad_i W_ij
//   viscosity    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij  if v_ij . r_ij < 0, else 0
//                mu_ij = h v_ij . r_ij / (r_ij^2 + eta^2)                                      (eq. 2.4)
//   XSPH         d x_i/dt = v_i + eps sum_j (m_j / rho_ij) v_ji W_ij                           (eq. 2.6)
// with rho_ij and c_ij the pair averages.
#include "physics/SphParams.hpp"

namespace sph {

template <int D, class T> struct ParticleRates {
    Vec<D, T> dvdt;
    T drhodt;
    T dedt;
    Vec<D, T> xsph; // the XSPH correction to the velocity, eps sum_j (m_j/rho_ij) v_ji W_ij
    T maxMu;        // max_j |mu_ij| for the viscous time-step limit (Monaghan & Kos 1999)

    SPH_HD static ParticleRates zero() {
        ParticleRates r;
        r.dvdt = Vec<D, T>::zero();
        r.drhodt = T(0);
        r.dedt = T(0);
        r.xsph = Vec<D, T>::zero();
        r.maxMu = T(0);
        return r;
    }
};

// The per-particle quantities the pair loop reads for i and for j. The pressure enters only as P/rho^2, so
// that is what is carried (the GPU stores it beside the velocity); sound speeds are needed only by the
// viscosity of approaching pairs and are computed there.
template <int D, class T> struct FluidState {
    Vec<D, T> x;
    Vec<D, T> v;
    T rho;
    T pOverRho2; // P / rho^2
    T m;
};

template <class T> SPH_HD T pressureOverRho2(const TaitParams<T>& eos, T rho) {
    return taitPressure(eos, rho) / (rho * rho);
}

// Derived quantities that depend on one particle only, computed once per particle before the pair loop.
template <int D, class T>
SPH_HD FluidState<D, T> makeFluidState(const SphParams<D, T>& prm, const Vec<D, T>& x, const Vec<D, T>& v,
                                       T rho, T m) {
    return {x, v, rho, pressureOverRho2(prm.eos, rho), m};
}

template <int D, class T>
SPH_HD void accumulateFluidPair(const SphParams<D, T>& prm, const FluidState<D, T>& a,
                                const FluidState<D, T>& b, const Vec<D, T>& rij, T r2,
                                ParticleRates<D, T>& out) {
    KernelValue<T> kv = evalKernel(prm.kernel, r2);
    if (kv.F == T(0) && kv.W == T(0)) return;
    Vec<D, T> vij = a.v - b.v;
    T vr = dot(vij, rij);
    T invRhoij = T(2) / (a.rho + b.rho);
    T pi = T(0);
    if (vr < T(0)) {
        T mu = prm.kernel.h * vr / (r2 + prm.eta2);
        T cij = T(0.5) * (taitSoundSpeed(prm.eos, a.rho) + taitSoundSpeed(prm.eos, b.rho));
        pi = (-prm.alpha * cij * mu + prm.beta * mu * mu) * invRhoij;
        T amu = -mu;
        out.maxMu = amu > out.maxMu ? amu : out.maxMu;
    }
    T pterm = a.pOverRho2 + b.pOverRho2 + pi;
    // grad_i W_ij = F r_ij, so v_ij . grad W = F (v_ij . r_ij)
    T mF = b.m * kv.F;
    out.dvdt -= (mF * pterm) * rij;
    out.drhodt += mF * vr;
    out.dedt += T(0.5) * mF * pterm * vr;
    out.xsph -= (prm.xsphEps * b.m * kv.W * invRhoij) * vij; // v_ji = -v_ij
}

} // namespace sph
