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
//
// Options beside Monaghan 1994 (SphParams::densityDiffusion, SphParams::viscosity), all fluid-fluid only:
//   density diffusion, Molteni & Colagrossi 2009 (Comput. Phys. Commun. 180:861, their diffusive continuity
//   equation; equation number not re-checked here):
//     d rho_i/dt += delta h c0 sum_j 2 (rho_j - rho_i) (r_ji . grad_i W_ij) / |r_ij|^2  m_j / rho_j
//   density diffusion, Fourtakas et al. 2019 (Comput. Fluids 190:346, their density diffusion
//   term, DualSPHysics' DDT type 2; equation number not re-checked here):
//     the same with rho_j - rho_i replaced by the total minus the hydrostatic density difference,
//     rho_ji^T - rho_ji^H, rho_ji^H from the Tait equation with the hydrostatic pressure difference
//     P_j^H - P_i^H = rho0 g . r_ji (see densityDiffusionPair for how rho_ji^H is evaluated);
//   laminar viscosity, Lo & Shao 2002 (Appl. Ocean Res. 24:275) after Morris et al. 1997
//     (J. Comput. Phys. 136:214), as in DualSPHysics (Crespo et al. 2015, Comput. Phys. Commun. 187:204):
//     d v_i/dt += sum_j m_j 4 nu0 (r_ij . grad_i W_ij) / ((rho_i + rho_j)(r_ij^2 + eta^2)) v_ij
//     with its dissipation -1/2 of that times v_ij added to de_i/dt, so that E = sum m (v^2/2 + e) is kept;
//     it replaces Pi_ij.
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
// that is what is carried (the GPU stores it beside the velocity). The sound speed c (artificial viscosity)
// and 1 / (B + P) (Fourtakas diffusion) depend on one particle only: they are computed once per particle, not
// once per pair (for j on the GPU they are formed from the loaded row, and only the terms a pair uses
// survive).
// The density is carried twice: rho for the products and quotients, and drho = rho - rho0 for the density
// differences of the diffusion term, which float resolves a hundred times finer in drho (ulp 5e-7 kg/m^3 at
// a few kg/m^3) than as a difference of two rho ~ 1000 kg/m^3 (ulp 6e-5), against the 0.2 kg/m^3 that
// hydrostatics puts between neighbours (bench/NOTES.md, session 14).
template <int D, class T> struct FluidState {
    Vec<D, T> x;
    Vec<D, T> v;
    T rho;
    T pOverRho2; // P / rho^2
    T m;
    T c;         // Tait sound speed at rho
    T invBPlusP; // 1 / (B + P)
    T drho;      // kg/m^3, rho - rho0
};

// P / rho^2 from the density deviation drho = rho - rho0 (what the engines store).
template <class T> SPH_HD T pressureOverRho2OfDeviation(const TaitParams<T>& eos, T drho) {
    const T rho = eos.rho0 + drho;
    return taitPressureOfDeviation(eos, drho) / (rho * rho);
}

template <class T> SPH_HD T pressureOverRho2(const TaitParams<T>& eos, T rho) {
    return pressureOverRho2OfDeviation(eos, rho - eos.rho0);
}

// A particle's pair-loop state from its density deviation and its P/rho^2 as carried (the GPU rows).
template <int D, class T>
SPH_HD FluidState<D, T> fluidStateFromRow(const SphParams<D, T>& prm, const Vec<D, T>& x, const Vec<D, T>& v,
                                          T drho, T pOverRho2, T m) {
    const T rho = prm.eos.rho0 + drho;
    return {
        x,   v, rho, pOverRho2, m, taitSoundSpeed(prm.eos, rho), T(1) / (prm.eos.B + pOverRho2 * rho * rho),
        drho};
}

// Derived quantities that depend on one particle only, computed once per particle before the pair loop.
template <int D, class T>
SPH_HD FluidState<D, T> makeFluidState(const SphParams<D, T>& prm, const Vec<D, T>& x, const Vec<D, T>& v,
                                       T rho, T m) {
    const T drho = rho - prm.eos.rho0; // exact (Sterbenz) inside the density band
    const T p = taitPressureOfDeviation(prm.eos, drho);
    return {x, v, rho, p / (rho * rho), m, taitSoundSpeed(prm.eos, rho), T(1) / (prm.eos.B + p), drho};
}

// The density-diffusion rate that j adds to i. With grad_i W_ij = F r_ij, (r_ji . grad_i W_ij) / |r_ij|^2 =
// -F exactly, so the term needs no eta^2 and is finite at r -> 0. Fourtakas et al. 2019 evaluate rho_ji^H =
// rho0 [(1 + rho0 g . r_ji / B)^(1/gamma) - 1], the Tait density difference about rho0 (P_i = 0). Here it is
// evaluated about i's own pressure P_i = P(rho_i):
//   rho_ji^H = rho(P_i + rho0 g . r_ji) - rho_i,   so   rho_ji^T - rho_ji^H = rho_j - rho(P_i + rho0 g .
//   r_ji),
// which agrees with the paper to first order in the pressure difference and vanishes to round-off for any
// hydrostatic profile P = P_ref + rho0 g . (x - x_ref) (the seeder's hydrostatic start), at all depths.
// With P_i = P(rho_i) exactly, rho(P_i + dp) = rho_i (1 + u)^(1/gamma), u = dp / (B + P_i), and the
// hydrostatic step dp = rho0 g . r_ji is tiny against B + P_i (|u| <= gamma |g| 2h / c0^2 ~ 1e-3), so
// (1 + u)^(1/gamma) - 1 is summed as its binomial series (taitDensityRatioMinusOne): no pow in the pair loop,
// and in float no cancellation between rho_j and a rho(...) of the same size.
template <int D, class T, class Scheme = RuntimeScheme>
SPH_HD T densityDiffusionPair(const SphParams<D, T>& prm, const FluidState<D, T>& a,
                              const FluidState<D, T>& b, const Vec<D, T>& rij, T F) {
    T drho;
    if (Scheme::densityDiffusion(prm) == DensityDiffusionType::fourtakas2019) {
        const T dp = -prm.eos.rho0 * dot(prm.g, rij); // rho0 g . r_ji
        const T u = dp * a.invBPlusP;                 // B + P_i > 0 for rho_i > 0
        drho = (b.drho - a.drho) - a.rho * taitDensityRatioMinusOne(prm.eos, u);
    } else {
        drho = b.drho - a.drho; // rho_j - rho_i, resolved in the deviations (FluidState)
    }
    return -T(2) * prm.delta * prm.kernel.h * prm.eos.c0 * drho * F * (b.m / b.rho);
}

// fluidFluid is false when b is a dynamic boundary particle (DBC): then the XSPH and the density diffusion,
// which are fluid-fluid terms, are left out; pressure, viscosity and continuity act as between fluid
// particles.
template <int D, class T, class Scheme = RuntimeScheme>
SPH_HD void accumulateFluidPair(const SphParams<D, T>& prm, const FluidState<D, T>& a,
                                const FluidState<D, T>& b, const Vec<D, T>& rij, T r2,
                                ParticleRates<D, T>& out, bool fluidFluid = true) {
    KernelValue<T> kv = evalKernel<Scheme>(prm.kernel, r2);
    if (kv.F == T(0) && kv.W == T(0))
        return;
    Vec<D, T> vij = a.v - b.v;
    T vr = dot(vij, rij);
    T invRhoij = T(2) / (a.rho + b.rho);
    T pi = T(0);
    const bool laminar = Scheme::viscosity(prm) == ViscosityModel::laminar;
    if (vr < T(0)) {
        T mu = prm.kernel.h * vr / (r2 + prm.eta2);
        if (!laminar) {
            T cij = T(0.5) * (a.c + b.c);
            pi = (-prm.alpha * cij * mu + prm.beta * mu * mu) * invRhoij;
        }
        T amu = -mu;
        out.maxMu = amu > out.maxMu ? amu : out.maxMu;
    }
    T pterm = a.pOverRho2 + b.pOverRho2 + pi;
    // grad_i W_ij = F r_ij, so v_ij . grad W = F (v_ij . r_ij)
    T mF = b.m * kv.F;
    out.dvdt -= (mF * pterm) * rij;
    out.drhodt += mF * vr;
    out.dedt += T(0.5) * mF * pterm * vr;
    if (fluidFluid && prm.xsphEps != T(0)) // skipped, not multiplied by 0: the GPU then never forms W
        out.xsph -= (prm.xsphEps * b.m * kv.W * invRhoij) * vij; // v_ji = -v_ij
    if (laminar) {
        // r_ij . grad_i W_ij = F r^2; 4 / (rho_i + rho_j) = 2 invRhoij
        T visc = T(2) * mF * prm.nu0 * invRhoij * r2 / (r2 + prm.eta2);
        out.dvdt += visc * vij;
        out.dedt -= T(0.5) * visc * dot(vij, vij);
    }
    if (fluidFluid && Scheme::densityDiffusion(prm) != DensityDiffusionType::none)
        out.drhodt += densityDiffusionPair<D, T, Scheme>(prm, a, b, rij, kv.F);
}

} // namespace sph
