#pragma once
// The Tait equation-of-state parameters of a case, resolved from constant/transportProperties, constant/g and
// the seeded fluid height carried in the state's CaseMeta. Shared by the solver and the post-processors so
// that both derive the same B and c0.
#include "case/CaseConfig.hpp"
#include "particles/ParticleSet.hpp"
#include "physics/EquationOfState.hpp"

namespace sph {

// Exactly one of three routes (Monaghan 1994, eq. 3.3 and sec. 3):
//   c0 given:      B  = rho0 c0^2 / gamma
//   B given:       c0 = sqrt(gamma B / rho0)
//   neither:       c0 = sqrt(c0Factor |g| H), H = meta.fluidHeight, then B as above
// Throws sph::Error if both are given or the result is not a positive finite speed of sound.
TaitParams<double> resolveTait(const TransportProperties& tp, const Gravity& g, const CaseMeta& meta);

} // namespace sph
