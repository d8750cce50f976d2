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

// Density diffusion (delta-SPH) in the continuity equation; see FluidPair.hpp for the terms.
enum class DensityDiffusionType { none, molteni2009, fourtakas2019 };
// Viscosity of the momentum equation: Monaghan's artificial viscosity Pi_ij, or the laminar viscous term of
// Lo & Shao 2002 / Morris et al. 1997 with a physical kinematic viscosity nu0 (Pi_ij then off).
enum class ViscosityModel { artificial, laminar };
// How boundary particles act: the Lennard-Jones repulsion of Monaghan 1994, or dynamic boundary particles
// (DBC, Crespo et al. 2007, Comput. Mater. Contin. 5:173) that carry a density and act through the SPH terms.
enum class BoundaryType { lennardJones, dynamic };

// The fields with initialisers are the options added beside Monaghan 1994; their defaults reproduce it.
template <int D, class T> struct SphParams {
    KernelParams<T> kernel;
    TaitParams<T> eos;
    T alpha;    // artificial viscosity, linear term (Monaghan 1992, eq. 4.1)
    T beta;     // artificial viscosity, quadratic term
    T eta2;     // 0.01 h^2, keeps mu finite as r -> 0
    T xsphEps;  // XSPH epsilon (Monaghan 1989; 1994 eq. 2.6)
    LennardJonesParams<T> lj;
    Vec<D, T> g; // m/s^2
    DensityDiffusionType densityDiffusion = DensityDiffusionType::none;
    T delta = T(0.1);  // -, density diffusion coefficient (Molteni & Colagrossi 2009 use 0.1)
    ViscosityModel viscosity = ViscosityModel::artificial;
    T nu0 = T(1e-6);   // m^2/s, kinematic viscosity of the laminar model
    BoundaryType boundary = BoundaryType::lennardJones;
};

} // namespace sph
