#pragma once
// The scaling benchmark cases of issue 3, with DualSPHysics's default settings (Wendland C2,
// h = sqrt(2) dx in 2D and sqrt(3) dx in 3D, support 2h, artificial viscosity, one force evaluation per step),
// built in memory at any spacing. y is vertical (DualSPHysics's z).
#include "engines/Engine.hpp"
#include "particles/ParticleSet.hpp"

namespace sph {

template <int D> struct BenchmarkCase {
    ParticleSet<D> particles;
    EngineSettings<D> settings;
    CaseMeta meta;
};

// 2D: a 1 m wide x 2 m high column in a 4 m x 3 m tank. 3D: a 0.4 x 0.3 (high) x 0.67 m column in a
// 1.6 x 0.4 (high) x 0.67 m tank with a 0.12 x 0.45 (high) x 0.12 m obstacle at x = 0.9 m, z = 0.24 m.
template <int D> BenchmarkCase<D> makeDamBreakBenchmark(double dx);

// Mean number of neighbours within radius per particle, over every stride-th particle.
template <int D> double meanNeighbours(const ParticleSet<D>& ps, double radius, std::size_t stride);

} // namespace sph
