// The options beside Monaghan 1994 (issue 4), term by term: density diffusion (Molteni & Colagrossi 2009,
// Fourtakas et al. 2019) and laminar viscosity (Lo & Shao 2002 / Morris et al. 1997), each on a hand-placed
// pair (symmetry), on a uniform or hydrostatic field (zero) and on a random cloud (conservation). The
// symplectic integrator, dynamic boundary particles and the dictionary keys: test_modern_options_runs.cpp.
#include "case/CaseReaders.hpp"
#include "case/PhysicsOptions.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "physics/Integrators.hpp"
#include "physics/NeighbourContribution.hpp"
#include "test_dictionaries_support.hpp"
#include "test_modern_options_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace sph;
using namespace sph::modern_options_test;

namespace {

// The density-diffusion part of i's rate from j alone: the rate with the option minus the rate without.
template <int D>
double diffusionOnly(SphParams<D, double> p, DensityDiffusionType t, const FluidState<D, double>& a,
                     const FluidState<D, double>& b) {
    p.densityDiffusion = DensityDiffusionType::none;
    const double base = pairRates(p, a, b).drhodt;
    p.densityDiffusion = t;
    return pairRates(p, a, b).drhodt - base;
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
// Density diffusion

// (m_i/rho_i) D_i(j) = -(m_j/rho_j) D_j(i): the volume-weighted density moved from j to i is what j loses.
// With g = 0 Fourtakas reduces to Molteni and has the same symmetry.
TEST(ModernOptions, DensityDiffusionPairAntisymmetric) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto t : {DensityDiffusionType::molteni2009, DensityDiffusionType::fourtakas2019}) {
        auto p = params<3>();
        int interacting = 0;
        double worst = 0;
        for (int n = 0; n < 300; ++n) {
            const double m = 1.0; // equal masses
            // at rest, so that the continuity term of Monaghan 1994 is exactly zero and only the diffusion
            // acts
            const auto a = makeFluidState(p, v3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), v3(0, 0, 0),
                                          kRho0 + 20 * u(rng), m);
            const auto b = makeFluidState(p, v3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), v3(0, 0, 0),
                                          kRho0 + 20 * u(rng), m);
            const double di = diffusionOnly(p, t, a, b), dj = diffusionOnly(p, t, b, a);
            if (di == 0)
                continue;
            ++interacting;
            // the denser particle loses density, the lighter gains
            EXPECT_EQ(di > 0, b.rho > a.rho);
            const double lhs = m / a.rho * di, rhs = -m / b.rho * dj;
            // round-off of rho_j - rho_i (and of rho(P(rho_i)) for Fourtakas) is relative to rho, not to the
            // difference
            const double rel = 1e-13 * std::max(1.0, kRho0 / std::abs(b.rho - a.rho));
            EXPECT_NEAR(lhs, rhs, rel * std::abs(lhs));
            worst = std::max(worst, std::abs(lhs - rhs) / std::abs(lhs));
        }
        EXPECT_GT(interacting, 100);
        RecordProperty("worstRelativeAsymmetry" + std::to_string(int(t)), sci(worst));
    }
}

// The pair term against the formula of Molteni & Colagrossi 2009 written with dW/dr:
// delta h c0 2 (rho_j - rho_i) (r_ji . r_ij/r dW/dr) / r^2 m_j/rho_j.
TEST(ModernOptions, MolteniPairMatchesFormula) {
    auto p = params<2>();
    p.delta = 0.1;
    const double r = 0.07, rhoI = 1001, rhoJ = 1013, mJ = 9.5;
    const auto a = makeFluidState(p, v2(0, 0), v2(0, 0), rhoI, 10.0);
    const auto b = makeFluidState(p, v2(r, 0), v2(0, 0), rhoJ, mJ);
    const double h = p.kernel.h, q2 = r * r / (h * h);
    const double dWdr = -2 * r / (h * h) * p.kernel.sigma * std::exp(-q2); // Gaussian
    const double expected = p.delta * h * p.eos.c0 * 2 * (rhoJ - rhoI) * (-r * dWdr) / (r * r) * mJ / rhoJ;
    const double got = diffusionOnly(p, DensityDiffusionType::molteni2009, a, b);
    EXPECT_NEAR(got, expected, 1e-12 * std::abs(expected));
    EXPECT_GT(got, 0);
}

namespace {
// A 2D lattice of (2k+1)^2 particles around the origin, spacing dx, with a density given per position; the
// rate of the centre particle summed over all the others.
template <class Rho, class Vel>
ParticleRates<2, double> centreRates(const SphParams<2, double>& p, double dx, Rho rhoAt, Vel vAt) {
    const int k = 4;
    const double m = kRho0 * dx * dx;
    const auto si = makeFluidState(p, v2(0, 0), vAt(0.0, 0.0), rhoAt(0.0), m);
    auto r = ParticleRates<2, double>::zero();
    for (int i = -k; i <= k; ++i)
        for (int j = -k; j <= k; ++j) {
            if (i == 0 && j == 0)
                continue;
            const double x = i * dx, y = j * dx;
            accumulateNeighbour(p, si, makeFluidState(p, v2(x, y), vAt(x, y), rhoAt(y), m), false, r);
        }
    return r;
}
} // namespace

// Uniform density: Molteni adds exactly nothing.
TEST(ModernOptions, MolteniZeroOnUniformDensity) {
    auto p = params<2>();
    const double dx = 0.1;
    auto still = [](double, double) { return v2(0, 0); };
    for (double rho : {kRho0, 1003.7}) {
        p.densityDiffusion = DensityDiffusionType::none;
        const double base = centreRates(
                                p, dx, [&](double) { return rho; }, still)
                                .drhodt;
        p.densityDiffusion = DensityDiffusionType::molteni2009;
        const double with = centreRates(
                                p, dx, [&](double) { return rho; }, still)
                                .drhodt;
        EXPECT_EQ(with, base);
    }
}

// A hydrostatic column (rho from the Tait equation of P = rho0 |g| (H - y), as the seeder starts a case):
// Fourtakas adds nothing to round-off at any depth, while Molteni diffuses the hydrostatic gradient.
TEST(ModernOptions, FourtakasZeroOnHydrostaticProfile) {
    auto p = params<2>();
    const double dx = 0.1, H = 2.0;
    p.g = v2(0, -9.81);
    auto still = [](double, double) { return v2(0, 0); };
    for (double y0 : {H - 0.5, 1.0, 0.3}) { // centre particle depth: near the surface, mid, deep
        auto rho = [&](double y) {
            return taitDensity(p.eos, hydrostaticPressure(p.eos.rho0, 9.81, H - (y0 + y)));
        };
        auto run = [&](DensityDiffusionType t) {
            p.densityDiffusion = t;
            return centreRates(p, dx, rho, still).drhodt;
        };
        const double base = run(DensityDiffusionType::none);
        const double molteni = run(DensityDiffusionType::molteni2009) - base;
        const double fourtakas = run(DensityDiffusionType::fourtakas2019) - base;
        EXPECT_GT(std::abs(molteni), 1e-3); // kg/m^3/s: the hydrostatic gradient is diffused
        EXPECT_LT(std::abs(fourtakas), 1e-10 * std::abs(molteni)) << "y0 = " << y0;
        RecordProperty("fourtakasOverMolteni_y" + sci(y0), sci(std::abs(fourtakas) / std::abs(molteni)));
    }
}

// Volume-weighted conservation over a random cloud: sum_i (m_i/rho_i) D_i = 0 to round-off (Molteni; and
// Fourtakas with g = 0).
TEST(ModernOptions, DensityDiffusionConservesVolumeWeightedSum) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    auto p = params<2>();
    const int n = 60;
    std::vector<FluidState<2, double>> s;
    for (int i = 0; i < n; ++i)
        s.push_back(makeFluidState(p, v2(0.25 * u(rng), 0.25 * u(rng)), v2(0, 0), kRho0 + 15 * u(rng),
                                   1 + 0.2 * u(rng)));
    p.densityDiffusion = DensityDiffusionType::molteni2009;
    double sum = 0, scale = 0;
    for (int i = 0; i < n; ++i) {
        auto r = ParticleRates<2, double>::zero();
        for (int j = 0; j < n; ++j)
            if (j != i)
                accumulateNeighbour(p, s[i], s[j], false, r);
        sum += s[i].m / s[i].rho * r.drhodt; // v = 0: only diffusion
        scale += std::abs(s[i].m / s[i].rho * r.drhodt);
    }
    EXPECT_GT(scale, 0);
    EXPECT_LT(std::abs(sum), 1e-13 * scale);
    RecordProperty("relativeVolumeWeightedSum", sci(std::abs(sum) / scale));
}

// ---------------------------------------------------------------------------------------------------------
// Laminar viscosity

// m_i a_i = -m_j a_j, the force opposes the relative velocity, it matches the closed form, the energy book
// closes (kinetic energy lost = internal energy gained), and the artificial viscosity is off.
TEST(ModernOptions, LaminarPairEqualOppositeAndMatchesFormula) {
    auto p = params<2>();
    p.viscosity = ViscosityModel::laminar;
    p.nu0 = 1e-3;
    const double mi = 10, mj = 7, rhoI = kRho0, rhoJ = kRho0; // P = 0: only viscosity acts
    const auto a = makeFluidState(p, v2(0, 0), v2(0.3, -0.1), rhoI, mi);
    const auto b = makeFluidState(p, v2(0.06, 0.03), v2(-0.2, 0.4), rhoJ, mj); // approaching
    const auto ri = pairRates(p, a, b), rj = pairRates(p, b, a);
    for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(mi * ri.dvdt[k], -mj * rj.dvdt[k], 1e-15);
    const Vec<2, double> vij = a.v - b.v, rij = a.x - b.x;
    EXPECT_LT(dot(ri.dvdt, vij), 0);
    const double r2 = norm2(rij), F = evalKernel(p.kernel, r2).F;
    const double coef = mj * 4 * p.nu0 * F * r2 / ((rhoI + rhoJ) * (r2 + p.eta2));
    for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(ri.dvdt[k], coef * vij[k], 1e-14 * std::abs(coef));
    const double work = mi * dot(a.v, ri.dvdt) + mj * dot(b.v, rj.dvdt);
    EXPECT_LT(work, 0);
    EXPECT_NEAR(work + mi * ri.dedt + mj * rj.dedt, 0, 1e-14 * std::abs(work));
    // the artificial viscosity would have acted on this approaching pair
    auto pa = p;
    pa.viscosity = ViscosityModel::artificial;
    EXPECT_GT(std::abs(pairRates(pa, a, b).dvdt[0] - ri.dvdt[0]), 1e2 * std::abs(ri.dvdt[0]));
}

// Uniform velocity (rigid translation) at uniform density: no laminar force at all.
TEST(ModernOptions, LaminarZeroOnUniformVelocity) {
    auto p = params<2>();
    p.viscosity = ViscosityModel::laminar;
    p.nu0 = 1e-2;
    const auto r = centreRates(
        p, 0.1, [](double) { return kRho0; }, [](double, double) { return v2(0.7, -0.3); });
    EXPECT_EQ(r.dvdt[0], 0);
    EXPECT_EQ(r.dvdt[1], 0);
    EXPECT_EQ(r.dedt, 0);
    // and a shear profile is felt
    const auto s = centreRates(
        p, 0.1, [](double) { return kRho0; }, [](double x, double y) { return v2(y * y, 0 * x); });
    EXPECT_NE(s.dvdt[0], 0);
}

// The laminar time-step limit 0.125 h^2 / nu0 applies when it is the smallest.
TEST(ModernOptions, LaminarStableDt) {
    auto p = params<2>();
    p.viscosity = ViscosityModel::laminar;
    p.nu0 = 1.0; // very viscous
    const double h = p.kernel.h;
    EXPECT_DOUBLE_EQ(particleStableDt(p, 30.0, v2(0, 0), 0.0), 0.125 * h * h / p.nu0);
    p.nu0 = 1e-6;
    EXPECT_DOUBLE_EQ(particleStableDt(p, 30.0, v2(0, 0), 0.0), h / 30.0);
}
