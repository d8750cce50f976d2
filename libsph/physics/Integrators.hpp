#pragma once
// Per-particle integrator updates shared by both engines. The engines only loop over particles and keep the
// arrays; the arithmetic of every scheme lives here.
#include "physics/FluidPair.hpp"

namespace sph {

enum class IntegratorType { predictorCorrector, leapfrog, symplectic };

// The integrated per-particle state. The density is carried as its deviation from the reference density,
// drho = rho - rho0: the updates below are affine in it (the symplectic one gets rho0 to form rho), and a
// float deviation of a few kg/m^3 resolves the per-step changes dt * drho/dt that a float rho ~ 1000 kg/m^3
// (ulp 6e-5) rounds away; that lost resolution made the CUDA engine fail hydrostaticTank (bench/NOTES.md,
// sessions 13-14). In double the deviation changes nothing measurable.
template <int D, class T> struct Kinematics {
    Vec<D, T> x;
    Vec<D, T> v;
    T drho; // kg/m^3, rho - rho0
    T e;
};

// Predictor-corrector of Monaghan 1994 (sec. 5, after Monaghan 1989): two rate evaluations per step.
//   predict: q_{n+1/2} = q_n + dt/2 (dq/dt)_n   for q = v, rho, e; x with the XSPH velocity
//   correct: q_{n+1/2} = q_n + dt/2 (dq/dt)_{n+1/2},
//            q_{n+1} = 2 q_{n+1/2} - q_n = q_n + dt (dq/dt)_{n+1/2}
template <int D, class T>
SPH_HD Kinematics<D, T> pcPredict(const Kinematics<D, T>& s0, const ParticleRates<D, T>& r, T dt) {
    T hdt = T(0.5) * dt;
    return {s0.x + hdt * (s0.v + r.xsph), s0.v + hdt * r.dvdt, s0.drho + hdt * r.drhodt, s0.e + hdt * r.dedt};
}

// vHalf is the predicted half-step velocity the rates were evaluated with; the position uses the XSPH
// velocity at the half step.
template <int D, class T>
SPH_HD Kinematics<D, T> pcCorrect(const Kinematics<D, T>& s0, const Vec<D, T>& vHalf,
                                  const ParticleRates<D, T>& rHalf, T dt) {
    return {s0.x + dt * (vHalf + rHalf.xsph), s0.v + dt * rHalf.dvdt, s0.drho + dt * rHalf.drhodt,
            s0.e + dt * rHalf.dedt};
}

// Symplectic position-Verlet scheme of DualSPHysics (Crespo et al. 2015, Comput. Phys. Commun. 187:204,
// eq. 30-33; after Parshikov et al. 2000 and Leimkuhler et al. 1996). Two rate evaluations per step and the
// start-of-step state kept, the data flow of the predictor-corrector:
//   predict: x_{n+1/2} = x_n + dt/2 v_n,  v_{n+1/2} = v_n + dt/2 a_n,  rho_{n+1/2} = rho_n + dt/2 D_n,
//            e_{n+1/2} = e_n + dt/2 (de/dt)_n
template <int D, class T>
SPH_HD Kinematics<D, T> symplecticPredict(const Kinematics<D, T>& s0, const ParticleRates<D, T>& r, T dt) {
    T hdt = T(0.5) * dt;
    return {s0.x + hdt * s0.v, s0.v + hdt * r.dvdt, s0.drho + hdt * r.drhodt, s0.e + hdt * r.dedt};
}
//   correct: v_{n+1} = v_n + dt a_{n+1/2},  x_{n+1} = x_n + dt (v_n + v_{n+1}) / 2  (+ dt xsph_{n+1/2}),
//            rho_{n+1} = rho_n (2 - eps) / (2 + eps),  eps = -(D_{n+1/2} / rho_{n+1/2}) dt,
//            e_{n+1} = e_n + dt (de/dt)_{n+1/2}
// sHalf is the predicted state the rates rHalf were evaluated at (only its density is used). On the
// deviation: rho_n (2 - eps) / (2 + eps) - rho0 = drho_n - rho_n 2 eps / (2 + eps), without forming
// rho_{n+1}.
template <int D, class T>
SPH_HD Kinematics<D, T> symplecticCorrect(const Kinematics<D, T>& s0, const Kinematics<D, T>& sHalf,
                                          const ParticleRates<D, T>& rHalf, T dt, T rho0) {
    Vec<D, T> v1 = s0.v + dt * rHalf.dvdt;
    T eps = -(rHalf.drhodt / (rho0 + sHalf.drho)) * dt;
    T drho1 = s0.drho - (rho0 + s0.drho) * (T(2) * eps / (T(2) + eps));
    return {s0.x + (T(0.5) * dt) * (s0.v + v1) + dt * rHalf.xsph, v1, drho1, s0.e + dt * rHalf.dedt};
}

// Leapfrog in velocity-Verlet (kick-drift-kick) form with one rate evaluation per step (Monaghan 2005,
// Rep. Prog. Phys. 68:1703, sec. 9.1): the rates at n+1 are evaluated with the velocity and density predicted
// to n+1, then the closing half kick replaces the predicted half of the update.
//   x_{n+1} = x_n + dt (v_n + xsph_n) + dt^2/2 a_n ;   q* = q_n + dt (dq/dt)_n
template <int D, class T>
SPH_HD Kinematics<D, T> leapfrogDriftPredict(const Kinematics<D, T>& s, const ParticleRates<D, T>& rn, T dt) {
    return {s.x + dt * (s.v + rn.xsph) + (T(0.5) * dt * dt) * rn.dvdt, s.v + dt * rn.dvdt,
            s.drho + dt * rn.drhodt, s.e + dt * rn.dedt};
}
//   q_{n+1} = q* + dt/2 [ (dq/dt)_{n+1} - (dq/dt)_n ]  =  q_n + dt/2 [ (dq/dt)_n + (dq/dt)_{n+1} ]
template <int D, class T>
SPH_HD Kinematics<D, T> leapfrogCorrect(const Kinematics<D, T>& sPred, const ParticleRates<D, T>& rn,
                                        const ParticleRates<D, T>& rn1, T dt) {
    T hdt = T(0.5) * dt;
    return {sPred.x, sPred.v + hdt * (rn1.dvdt - rn.dvdt), sPred.drho + hdt * (rn1.drhodt - rn.drhodt),
            sPred.e + hdt * (rn1.dedt - rn.dedt)};
}

// DBC (Crespo et al. 2007): a dynamic boundary particle is advanced by the fluid's scheme with rates that
// hold only d rho/dt; this keeps its position, velocity and energy exactly (`fixed`) and takes only the
// density, floored at rho0 (drho = 0) as DualSPHysics does so that a boundary never sucks fluid in.
template <int D, class T>
SPH_HD Kinematics<D, T> boundaryDensityOnly(const Kinematics<D, T>& fixed, const Kinematics<D, T>& advanced) {
    return {fixed.x, fixed.v, advanced.drho < T(0) ? T(0) : advanced.drho, fixed.e};
}

// Largest stable step for one particle (Monaghan & Kos 1999, J. Waterw. Port Coastal Ocean Eng. 125:145, eq.
// 9-10):
//   dt_f = sqrt(h / |a_i|),  dt_cv = h / (c_i + 0.6 (alpha c_i + beta max_j mu_ij)).
// The global step is CFL * min_i min(dt_f, dt_cv).
// With the laminar viscosity the artificial terms are off: dt_cv = h / (c_i + max_j mu_ij) (the DualSPHysics
// form, Crespo et al. 2015) and the viscous
// diffusion limit dt_nu = 0.125 h^2 / nu0 (Morris et al. 1997, J. Comput. Phys. 136:214) is added.
template <int D, class T>
SPH_HD T particleStableDt(const SphParams<D, T>& prm, T c, const Vec<D, T>& a, T maxMu) {
    T h = prm.kernel.h;
    T a2 = norm2(a);
    T dtf = a2 > T(0) ? sqrt(h / sqrt(a2)) : T(1e30);
    const bool laminar = prm.viscosity == ViscosityModel::laminar;
    T dtcv = laminar ? h / (c + maxMu) : h / (c + T(0.6) * (prm.alpha * c + prm.beta * maxMu));
    if (laminar && prm.nu0 > T(0)) {
        T dtnu = T(0.125) * h * h / prm.nu0;
        dtcv = dtnu < dtcv ? dtnu : dtcv;
    }
    return dtf < dtcv ? dtf : dtcv;
}

} // namespace sph
