#pragma once
// The pre-processor's work: fluid particles on a lattice inside each fluid block, boundary particles along
// each wall or obstacle, and the hydrostatic initial state. Convention: y is the vertical axis in 2D and 3D.
#include "case/CaseConfig.hpp"
#include "particles/ParticleSet.hpp"
#include "physics/EquationOfState.hpp"

namespace sph {

struct SeedCounts {
    std::size_t fluid = 0;
    std::size_t boundary = 0;
};

// Case metadata implied by the seed dictionary alone (spacing, fluid height, floor and domain).
CaseMeta seedMeta(const SeedDict& sd);

// Seeds the particles. eos is used for the hydrostatic density rho = rho0 (1 + P/B)^(1/gamma) with
// P = rho0 |g| (H - y) (Monaghan 1994, sec. 3); gMagnitude in m/s^2.
template <int D>
ParticleSet<D> seedParticles(const SeedDict& sd, const CaseMeta& meta, const TaitParams<double>& eos,
                             double gMagnitude, SeedCounts& counts);

} // namespace sph
