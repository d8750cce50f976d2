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
// (DBC, Crespo et al. 2007, Comput. Mater. Contin. 5:173) that carry a density and act through the SPH terms,
// or the modified dynamic boundary particles (mDBC, English et al. 2022, Comp. Part. Mech. 9:1; Mdbc.hpp) that
// act as DBC particles but take their density from a ghost node in the fluid instead of integrating it.
enum class BoundaryType { lennardJones, dynamic, mdbc };

// mDBC (Mdbc.hpp): the reference density and the two fallbacks of the ghost-node extrapolation.
template <class T> struct MdbcParams {
    T rho0;                       // kg/m^3, floor of the boundary density; its value with no fluid at the ghost
    T determinantLimit = T(1e-3); // -, |det| of the corrected system below which the Shepard value is used
    T kernelSumLimit = T(0);      // -, sum_j V_j W_gj at or below which rho_b = rho0
};

// A scheme with its options fixed at compile time (see SchemeOptions.hpp): the physics functions given it
// compile only the branches of these options. matches() says whether run-time parameters are this scheme.
template <KernelType K, BoundaryType B, ViscosityModel V, DensityDiffusionType DD> struct FixedScheme {
    static constexpr bool fixed = true;
    template <class X> SPH_HD static constexpr KernelType kernelType(const X&) { return K; }
    template <class X> SPH_HD static constexpr BoundaryType boundary(const X&) { return B; }
    template <class X> SPH_HD static constexpr ViscosityModel viscosity(const X&) { return V; }
    template <class X> SPH_HD static constexpr DensityDiffusionType densityDiffusion(const X&) { return DD; }
    template <class P> static bool matches(const P& p) {
        return p.kernel.type == K && p.boundary == B && p.viscosity == V && p.densityDiffusion == DD;
    }
};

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
    MdbcParams<T> mdbc{T(1000)}; // used by BoundaryType::mdbc only; rho0 is set to eos.rho0
};

} // namespace sph
