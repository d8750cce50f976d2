#pragma once
// Every coefficient the physics needs, gathered from the dictionaries into one POD that is passed by value to
// host and device code. Nothing in an engine hard-codes a coefficient.
#include "core/Vec.hpp"
#include "physics/EquationOfState.hpp"
#include "physics/Kernels.hpp"

namespace sph {

// Monaghan 1994 Lennard-Jones repulsive boundary (eq. 4.1): f = D [(r0/r)^p1 - (r0/r)^p2] r / r^2 for r < r0.
template <class T> struct LennardJonesParams {
    T D;  // m^2/s^2, of the order of the square of the largest velocity (Monaghan uses 5 g H)
    int p1;
    int p2;
    T r0; // m, usually the initial fluid spacing
};

template <int D, class T> struct SphParams {
    KernelParams<T> kernel;
    TaitParams<T> eos;
    T alpha;    // artificial viscosity, linear term (Monaghan 1992, eq. 4.1)
    T beta;     // artificial viscosity, quadratic term
    T eta2;     // 0.01 h^2, keeps mu finite as r -> 0
    T xsphEps;  // XSPH epsilon (Monaghan 1989; 1994 eq. 2.6)
    LennardJonesParams<T> lj;
    Vec<D, T> g; // m/s^2
};

} // namespace sph
