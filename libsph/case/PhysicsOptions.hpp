#pragma once
// Copies the options added beside Monaghan 1994 (density diffusion, laminar viscosity, dynamic and modified
// dynamic boundary particles) from the validated
// dictionaries into the engine's SphParams. makeEngineSettings (run/CaseSetup.cpp) calls it after the
// Monaghan coefficients; it is here so the mapping sits beside the readers and the tests can call it.
#include "case/CaseConfig.hpp"
#include "physics/SphParams.hpp"

namespace sph {

template <int D>
void applyPhysicsOptions(SphParams<D, double>& p, const SphSchemes& schemes, const TransportProperties& transport) {
    p.densityDiffusion = schemes.densityDiffusion;
    p.delta = schemes.densityDiffusionDelta;
    p.viscosity = transport.viscosityModel;
    p.nu0 = transport.nu;
    p.boundary = schemes.boundaryType;
    p.mdbc.rho0 = p.eos.rho0; // makeEngineSettings sets eos before calling this
    p.mdbc.determinantLimit = schemes.mdbcDeterminantLimit;
    p.mdbc.kernelSumLimit = schemes.mdbcKernelSumLimit;
}

} // namespace sph
