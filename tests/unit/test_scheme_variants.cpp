// The compile-time scheme variants (physics/SchemeOptions.hpp, FixedScheme in SphParams.hpp) must change
// nothing but the code generated: for every combination of options, the pair functions given a FixedScheme
// that matches the parameters return exactly (bit for bit) what they return with RuntimeScheme. The CUDA
// engine's force kernel relies on this for its variants (engines/cuda/ForceVariants.cuh); here it is checked
// on the host, in double and float, on random fluid-fluid and fluid-boundary pairs.
#include "physics/NeighbourContribution.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace sph;

namespace {

template <int D, class T>
SphParams<D, T> params(KernelType k, BoundaryType b, ViscosityModel v, DensityDiffusionType dd) {
    const double dx = 0.01, h = 1.5 * dx;
    SphParams<D, T> p{};
    p.kernel = makeKernelParams<D, T>(k, h);
    p.eos.rho0 = T(1000);
    p.eos.gamma = T(7);
    p.eos.c0 = T(20);
    p.eos.B = p.eos.rho0 * p.eos.c0 * p.eos.c0 / p.eos.gamma;
    p.alpha = T(0.05);
    p.beta = T(0.1);
    p.eta2 = T(0.01 * h * h);
    p.xsphEps = T(0.3);
    p.lj = {T(5 * 9.81 * 0.5), 12, 4, T(dx)};
    p.g = Vec<D, T>::zero();
    p.g[1] = T(-9.81);
    p.densityDiffusion = dd;
    p.delta = T(0.1);
    p.viscosity = v;
    p.nu0 = T(1e-6);
    p.boundary = b;
    return p;
}

template <int D, class T> Vec<D, T> randomVec(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-1, 1);
    Vec<D, T> r;
    for (int k = 0; k < D; ++k)
        r[k] = T(scale * u(rng));
    return r;
}

template <int D, class T> bool sameRates(const ParticleRates<D, T>& a, const ParticleRates<D, T>& b) {
    bool same = a.drhodt == b.drhodt && a.dedt == b.dedt && a.maxMu == b.maxMu;
    for (int k = 0; k < D; ++k)
        same = same && a.dvdt[k] == b.dvdt[k] && a.xsph[k] == b.xsph[k];
    return same;
}

template <int D, class T, KernelType K, BoundaryType B, ViscosityModel V, DensityDiffusionType DD>
void check() {
    using Fixed = FixedScheme<K, B, V, DD>;
    const SphParams<D, T> p = params<D, T>(K, B, V, DD);
    ASSERT_TRUE(Fixed::matches(p));
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> rho(980, 1030);
    int hits = 0;
    for (int n = 0; n < 400; ++n) {
        const bool jBoundary = n % 3 == 0;
        const Vec<D, T> xi = randomVec<D, T>(rng, 0.05);
        const Vec<D, T> xj = xi + randomVec<D, T>(rng, 0.02); // within and beyond the 2h = 0.03 m support
        const FluidState<D, T> si = makeFluidState(p, xi, randomVec<D, T>(rng, 1.0), T(rho(rng)), T(0.1));
        const FluidState<D, T> sj = makeFluidState(p, xj, randomVec<D, T>(rng, 1.0), T(rho(rng)), T(0.1));
        auto run = ParticleRates<D, T>::zero(), fixed = ParticleRates<D, T>::zero();
        accumulateNeighbour<D, T, RuntimeScheme>(p, si, sj, jBoundary, run);
        accumulateNeighbour<D, T, Fixed>(p, si, sj, jBoundary, fixed);
        EXPECT_TRUE(sameRates(run, fixed)) << "pair " << n;
        auto runB = ParticleRates<D, T>::zero(), fixedB = ParticleRates<D, T>::zero();
        accumulateBoundaryDensity<D, T, RuntimeScheme>(p, si, sj, jBoundary, runB);
        accumulateBoundaryDensity<D, T, Fixed>(p, si, sj, jBoundary, fixedB);
        EXPECT_TRUE(sameRates(runB, fixedB)) << "boundary density, pair " << n;
        hits += run.drhodt != T(0);
    }
    EXPECT_GT(hits, 50) << "too few pairs inside the support to test anything";
    // A scheme that differs in one option does not match.
    EXPECT_FALSE((FixedScheme < K, B, V,
                  DD == DensityDiffusionType::none ? DensityDiffusionType::fourtakas2019
                                                   : DensityDiffusionType::none > ::matches(p)));
}

template <int D, class T> void allSchemes() {
    using KT = KernelType;
    using BT = BoundaryType;
    using VM = ViscosityModel;
    using DT = DensityDiffusionType;
    // The four the CUDA engine instantiates (ForceVariants.cuh) ...
    check<D, T, KT::gaussian, BT::lennardJones, VM::artificial, DT::none>();
    check<D, T, KT::wendlandC2, BT::dynamic, VM::artificial, DT::fourtakas2019>();
    check<D, T, KT::wendlandC2, BT::lennardJones, VM::artificial, DT::fourtakas2019>();
    check<D, T, KT::wendlandC2, BT::lennardJones, VM::artificial, DT::none>();
    // ... and the other options, so that a future variant is covered too.
    check<D, T, KT::cubicSpline, BT::dynamic, VM::laminar, DT::molteni2009>();
    check<D, T, KT::wendlandC2, BT::mdbc, VM::laminar, DT::fourtakas2019>();
    check<D, T, KT::gaussian, BT::dynamic, VM::artificial, DT::molteni2009>();
}

} // namespace

TEST(SchemeVariants, FixedSchemesGiveTheRuntimeResultsBitForBit2D) {
    allSchemes<2, double>();
    allSchemes<2, float>();
}

TEST(SchemeVariants, FixedSchemesGiveTheRuntimeResultsBitForBit3D) {
    allSchemes<3, double>();
    allSchemes<3, float>();
}
