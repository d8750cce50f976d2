#pragma once
// What the tests of the options beside Monaghan 1994 share (test_modern_options*.cpp): the pair parameters of
// a small case and a few shorthands.
#include "physics/NeighbourContribution.hpp"

#include <cstdio>
#include <string>

namespace sph::modern_options_test {

constexpr double kRho0 = 1000;

inline std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

template <int D> SphParams<D, double> params(double dx = 0.1) {
    const double h = 1.3 * dx;
    SphParams<D, double> p;
    p.kernel = makeKernelParams<D, double>(KernelType::gaussian, h);
    p.eos.rho0 = kRho0;
    p.eos.gamma = 7;
    p.eos.c0 = 30;
    p.eos.B = p.eos.rho0 * p.eos.c0 * p.eos.c0 / p.eos.gamma;
    p.alpha = 0.3;
    p.beta = 0.5;
    p.eta2 = 0.01 * h * h;
    p.xsphEps = 0.5;
    p.lj = {5 * 9.81 * 1.0, 12, 4, dx};
    p.g = Vec<D, double>::zero();
    return p;
}

template <int D>
ParticleRates<D, double> pairRates(const SphParams<D, double>& p, const FluidState<D, double>& a,
                                   const FluidState<D, double>& b) {
    auto r = ParticleRates<D, double>::zero();
    accumulateNeighbour(p, a, b, false, r);
    return r;
}

inline Vec<2, double> v2(double x, double y) {
    return {{x, y}};
}
inline Vec<3, double> v3(double x, double y, double z) {
    return {{x, y, z}};
}

} // namespace sph::modern_options_test
