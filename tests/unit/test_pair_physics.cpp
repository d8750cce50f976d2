// The pair evaluators on a few hand-placed particles: action and reaction, the artificial viscosity switch,
// uniform motion, and the Lennard-Jones boundary force against its closed form.
#include "physics/NeighbourContribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace sph;

namespace {

template <int D> SphParams<D, double> params(KernelType kernel = KernelType::gaussian, double alpha = 0.3,
                                             double beta = 0.5) {
    const double dx = 0.1, h = 1.3 * dx;
    SphParams<D, double> p;
    p.kernel = makeKernelParams<D, double>(kernel, h);
    p.eos.rho0 = 1000;
    p.eos.gamma = 7;
    p.eos.c0 = 30;
    p.eos.B = p.eos.rho0 * p.eos.c0 * p.eos.c0 / p.eos.gamma;
    p.alpha = alpha;
    p.beta = beta;
    p.eta2 = 0.01 * h * h;
    p.xsphEps = 0.5;
    p.lj = {5 * 9.81 * 1.0, 12, 4, dx};
    p.g = Vec<D, double>::zero();
    return p;
}

template <int D> FluidState<D, double> state(const SphParams<D, double>& p, const Vec<D, double>& x,
                                             const Vec<D, double>& v, double rho, double m) {
    return makeFluidState(p, x, v, rho, m);
}

template <int D> ParticleRates<D, double> pairRates(const SphParams<D, double>& p, const FluidState<D, double>& a,
                                                    const FluidState<D, double>& b) {
    auto r = ParticleRates<D, double>::zero();
    accumulateNeighbour(p, a, b, false, r);
    return r;
}

Vec<2, double> v2(double x, double y) { return {{x, y}}; }
Vec<3, double> v3(double x, double y, double z) { return {{x, y, z}}; }

} // namespace

// m_i dv_i = -m_j dv_j for every pair, approaching and separating, with unequal masses and densities.
TEST(PairPhysics, MomentumContributionsEqualAndOpposite) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (KernelType k : {KernelType::gaussian, KernelType::wendlandC2, KernelType::cubicSpline}) {
        const auto p = params<3>(k);
        int approaching = 0, interacting = 0;
        for (int n = 0; n < 500; ++n) {
            const auto a = state(p, v3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), v3(u(rng), u(rng), u(rng)),
                                 1000 + 20 * u(rng), 1.0 + 0.3 * u(rng));
            const auto b = state(p, v3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)), v3(u(rng), u(rng), u(rng)),
                                 1000 + 20 * u(rng), 1.0 + 0.3 * u(rng));
            const auto ra = pairRates(p, a, b), rb = pairRates(p, b, a);
            const double vr = dot(a.v - b.v, a.x - b.x);
            interacting += norm2(ra.dvdt) > 0;
            approaching += vr < 0;
            double scale = 0;
            for (int c = 0; c < 3; ++c) scale = std::max(scale, std::abs(a.m * ra.dvdt[c]));
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.m * ra.dvdt[c], -b.m * rb.dvdt[c], 1e-14 * scale);
            // continuity: m_j v_ij.grad W on both sides, so m_i drho_i/dt has the sign of m_j drho_j/dt
            EXPECT_NEAR(ra.drhodt / b.m, rb.drhodt / a.m, 1e-12 * std::abs(ra.drhodt / b.m) + 1e-300);
            // the viscous mu is the pair's, the same on both sides
            EXPECT_EQ(ra.maxMu, rb.maxMu);
        }
        EXPECT_GT(interacting, 100);
        EXPECT_GT(approaching, 50);
    }
}

// Three to five particles: the net momentum rate sum_i m_i dv_i of a closed group vanishes.
TEST(PairPhysics, SmallGroupNetForceVanishes) {
    const auto p = params<2>();
    std::vector<FluidState<2, double>> s = {
        state(p, v2(0, 0), v2(0.3, 0), 1003.0, 10.0),     state(p, v2(0.09, 0.01), v2(-0.2, 0.1), 998.0, 10.5),
        state(p, v2(0.02, 0.11), v2(0, -0.4), 1010.0, 9.5), state(p, v2(0.12, 0.1), v2(0.1, 0.1), 1001.0, 10.0),
        state(p, v2(-0.08, 0.05), v2(0.5, 0.2), 995.0, 10.0)};
    for (std::size_t n : {3u, 4u, 5u}) {
        double net[2] = {0, 0}, scale = 0;
        for (std::size_t i = 0; i < n; ++i) {
            auto r = ParticleRates<2, double>::zero();
            for (std::size_t j = 0; j < n; ++j)
                if (j != i) accumulateNeighbour(p, s[i], s[j], false, r);
            for (int c = 0; c < 2; ++c) {
                net[c] += s[i].m * r.dvdt[c];
                scale = std::max(scale, std::abs(s[i].m * r.dvdt[c]));
            }
        }
        ASSERT_GT(scale, 0);
        EXPECT_NEAR(net[0], 0, 1e-13 * scale) << n << " particles";
        EXPECT_NEAR(net[1], 0, 1e-13 * scale) << n << " particles";
    }
}

// Pi_ij = 0 when v_ij . r_ij >= 0: the rates of a separating pair equal those with alpha = beta = 0, and an
// approaching pair differs.
TEST(PairPhysics, ViscosityOnlyForApproachingPairs) {
    const auto visc = params<2>(KernelType::gaussian, 0.5, 1.0);
    const auto inviscid = params<2>(KernelType::gaussian, 0.0, 0.0);
    const Vec<2, double> xa = v2(0, 0), xb = v2(0.08, 0.03);
    for (double sgn : {+1.0, -1.0}) {
        // separating when v_ij = sgn (x_i - x_j)
        const Vec<2, double> va = (0.5 * sgn) * (xa - xb), vb = v2(0, 0);
        const auto a1 = state(visc, xa, va, 1002.0, 10.0), b1 = state(visc, xb, vb, 1001.0, 10.0);
        const auto a0 = state(inviscid, xa, va, 1002.0, 10.0), b0 = state(inviscid, xb, vb, 1001.0, 10.0);
        const auto r1 = pairRates(visc, a1, b1), r0 = pairRates(inviscid, a0, b0);
        if (sgn > 0) {
            EXPECT_EQ(r1.dvdt[0], r0.dvdt[0]);
            EXPECT_EQ(r1.dvdt[1], r0.dvdt[1]);
            EXPECT_EQ(r1.dedt, r0.dedt);
            EXPECT_EQ(r1.maxMu, 0.0);
        } else {
            EXPECT_GT(std::abs(r1.dvdt[0] - r0.dvdt[0]), 1e-6 * std::abs(r0.dvdt[0]));
            EXPECT_GT(r1.maxMu, 0.0);
            // the viscous term decelerates the approach: extra acceleration of i along r_ij is positive
            EXPECT_GT(dot(r1.dvdt - r0.dvdt, xa - xb), 0.0);
            // and heats: de/dt grows
            EXPECT_GT(r1.dedt, r0.dedt);
        }
    }
    // relative motion perpendicular to r_ij (v_ij . r_ij = 0): no viscosity either
    const Vec<2, double> vt = v2(-0.03, 0.08); // perpendicular to (0.08, 0.03)
    const auto a1 = state(visc, xa, vt, 1000.0, 10.0), b1 = state(visc, xb, v2(0, 0), 1000.0, 10.0);
    EXPECT_EQ(dot(a1.v - b1.v, xa - xb), 0.0);
    const auto r1 = pairRates(visc, a1, b1);
    EXPECT_EQ(r1.maxMu, 0.0);
    EXPECT_EQ(r1.dvdt[0], 0.0); // rho = rho0: P = 0, and no viscosity: no force
    EXPECT_EQ(r1.dvdt[1], 0.0);
}

// A uniform velocity field: v_ij = 0 for every pair, so drho/dt = 0, de/dt = 0, no viscosity and no XSPH
// correction, whatever the pressures; at rho = rho0 (P = 0) no force at all.
TEST(PairPhysics, UniformVelocityGivesNoRatesBeyondPressure) {
    const auto p = params<2>(KernelType::wendlandC2, 1.0, 2.0);
    const Vec<2, double> u = v2(1.7, -0.6);
    std::vector<Vec<2, double>> xs = {v2(0, 0), v2(0.1, 0), v2(0, 0.1), v2(0.07, 0.08), v2(-0.05, 0.09)};
    for (double rho : {1000.0, 1012.0}) {
        for (std::size_t i = 0; i < xs.size(); ++i) {
            auto r = ParticleRates<2, double>::zero();
            for (std::size_t j = 0; j < xs.size(); ++j)
                if (j != i)
                    accumulateNeighbour(p, state(p, xs[i], u, rho, 10.0), state(p, xs[j], u, rho, 10.0), false, r);
            EXPECT_EQ(r.drhodt, 0.0);
            EXPECT_EQ(r.dedt, 0.0);
            EXPECT_EQ(r.maxMu, 0.0);
            EXPECT_EQ(r.xsph[0], 0.0);
            EXPECT_EQ(r.xsph[1], 0.0);
            if (rho == 1000.0) {
                EXPECT_EQ(r.dvdt[0], 0.0);
                EXPECT_EQ(r.dvdt[1], 0.0);
            } else {
                // with pressure: exactly the inviscid pressure force of the same particles at rest
                auto r0 = ParticleRates<2, double>::zero();
                for (std::size_t j = 0; j < xs.size(); ++j)
                    if (j != i)
                        accumulateNeighbour(p, state(p, xs[i], v2(0, 0), rho, 10.0),
                                            state(p, xs[j], v2(0, 0), rho, 10.0), false, r0);
                EXPECT_EQ(r.dvdt[0], r0.dvdt[0]);
                EXPECT_EQ(r.dvdt[1], r0.dvdt[1]);
                EXPECT_GT(norm2(r.dvdt), 0.0);
            }
        }
    }
}

// Hand-computed pair with pressure and viscosity: the Monaghan 1994 formulas written out.
TEST(PairPhysics, PairRatesByHand) {
    const auto p = params<2>(KernelType::cubicSpline, 0.1, 0.2);
    const Vec<2, double> xa = v2(0.02, 0.01), xb = v2(0.1, 0.05), va = v2(0.4, 0.1), vb = v2(-0.2, 0.3);
    const double rhoa = 1005, rhob = 998, ma = 10, mb = 12;
    const auto a = state(p, xa, va, rhoa, ma), b = state(p, xb, vb, rhob, mb);
    const auto r = pairRates(p, a, b);

    const double rx = -0.08, ry = -0.04, r2 = rx * rx + ry * ry, vx = 0.6, vy = -0.2, vr = vx * rx + vy * ry;
    ASSERT_LT(vr, 0); // approaching
    const double h = p.kernel.h, q = std::sqrt(r2) / h, sigma = 10.0 / (7.0 * kPi * h * h);
    ASSERT_LT(q, 1.0);
    const double F = sigma * (-3.0 * q + 2.25 * q * q) / (q * h * h); // (dW/dr)/r
    const double W = sigma * (1 - 1.5 * q * q + 0.75 * q * q * q);
    auto P = [&](double rho) { return p.eos.B * (std::pow(rho / 1000.0, 7) - 1); };
    auto c = [&](double rho) { return 30.0 * std::pow(rho / 1000.0, 3); };
    const double mu = h * vr / (r2 + 0.01 * h * h), rhoij = 0.5 * (rhoa + rhob), cij = 0.5 * (c(rhoa) + c(rhob));
    const double Pi = (-0.1 * cij * mu + 0.2 * mu * mu) / rhoij;
    const double pterm = P(rhoa) / (rhoa * rhoa) + P(rhob) / (rhob * rhob) + Pi;
    const double tol = 1e-10;
    EXPECT_NEAR(r.dvdt[0], -mb * pterm * F * rx, tol * std::abs(mb * pterm * F * rx));
    EXPECT_NEAR(r.dvdt[1], -mb * pterm * F * ry, tol * std::abs(mb * pterm * F * ry));
    EXPECT_NEAR(r.drhodt, mb * F * vr, tol * std::abs(mb * F * vr));
    EXPECT_NEAR(r.dedt, 0.5 * mb * pterm * F * vr, tol * std::abs(mb * pterm * F * vr));
    EXPECT_NEAR(r.xsph[0], 0.5 * mb / rhoij * W * (-vx), tol * std::abs(mb * W * vx));
    EXPECT_NEAR(r.xsph[1], 0.5 * mb / rhoij * W * (-vy), tol * std::abs(mb * W * vy));
    EXPECT_NEAR(r.maxMu, -mu, 1e-12 * std::abs(mu));
    // and approaching particles compress: drho/dt > 0
    EXPECT_GT(r.drhodt, 0.0);
}

// Outside the kernel support a fluid neighbour adds nothing.
TEST(PairPhysics, NoContributionBeyondSupport) {
    const auto p = params<2>();
    const auto a = state(p, v2(0, 0), v2(1, 0), 1010.0, 10.0);
    const auto b = state(p, v2(p.kernel.radius, 0), v2(-1, 0), 1010.0, 10.0);
    const auto r = pairRates(p, a, b);
    EXPECT_EQ(norm2(r.dvdt), 0.0);
    EXPECT_EQ(r.drhodt, 0.0);
    EXPECT_EQ(r.maxMu, 0.0);
}

// Lennard-Jones boundary force (Monaghan 1994, eq. 4.1): zero at and beyond r0, repulsive below, and equal to
// D [(r0/r)^p1 - (r0/r)^p2] / r along r_hat.
TEST(PairPhysics, LennardJonesForce) {
    LennardJonesParams<double> lj{29.43, 12, 4, 0.05};
    const double r0 = lj.r0;
    auto force = [&](const Vec<2, double>& r) {
        Vec<2, double> a = Vec<2, double>::zero();
        accumulateBoundaryPair(lj, r, norm2(r), a);
        return a;
    };
    // at and beyond r0
    for (double s : {1.0, 1.0000001, 1.5, 3.0, 100.0}) {
        const auto a = force(v2(s * r0, 0));
        EXPECT_EQ(a[0], 0.0) << s;
        EXPECT_EQ(a[1], 0.0) << s;
    }
    const auto a0 = force(v2(0, 0)); // coincident: no direction, no force (and no NaN)
    EXPECT_EQ(a0[0], 0.0);
    EXPECT_EQ(a0[1], 0.0);
    // below r0: repulsive (along r = x_fluid - x_boundary) and matching the closed form
    for (double s : {0.999, 0.95, 0.9, 0.75, 0.5, 0.3}) {
        for (double ang : {0.0, 0.7, 2.1, -1.3}) {
            const double rr = s * r0;
            const Vec<2, double> r = v2(rr * std::cos(ang), rr * std::sin(ang));
            const auto a = force(r);
            const double mag = lj.D * (std::pow(r0 / rr, 12) - std::pow(r0 / rr, 4)) / rr;
            EXPECT_GT(dot(a, r), 0.0) << "s = " << s;
            const double got = std::sqrt(norm2(a));
            EXPECT_NEAR(got, mag, 1e-12 * mag) << "s = " << s;
            // direction: parallel to r
            EXPECT_NEAR(a[0] * r[1] - a[1] * r[0], 0.0, 1e-12 * got * rr);
        }
    }
    // through accumulateNeighbour: a boundary neighbour acts only through LJ, even well inside the kernel
    const auto p = params<3>();
    const auto fi = makeFluidState(p, v3(0, 0, 0), v3(0, -1, 0), 1020.0, 1.0);
    const auto bj = makeFluidState(p, v3(0, -0.08, 0), v3(0, 0, 0), 1000.0, 1.0);
    auto r = ParticleRates<3, double>::zero();
    accumulateNeighbour(p, fi, bj, true, r);
    const double s = p.lj.r0 / 0.08;
    EXPECT_NEAR(r.dvdt[1], p.lj.D * (std::pow(s, 12) - std::pow(s, 4)) / 0.08,
                1e-12 * p.lj.D * std::pow(s, 12) / 0.08);
    EXPECT_EQ(r.dvdt[0], 0.0);
    EXPECT_EQ(r.drhodt, 0.0);
    EXPECT_EQ(r.maxMu, 0.0);
    EXPECT_EQ(r.xsph[1], 0.0);
}

TEST(PairPhysics, InteractionRadiusAndGravity) {
    auto p = params<2>();
    EXPECT_DOUBLE_EQ(interactionRadius(p), p.kernel.radius);
    p.lj.r0 = 10 * p.kernel.radius;
    EXPECT_DOUBLE_EQ(interactionRadius(p), p.lj.r0);
    p.g = v2(0, -9.81);
    auto r = ParticleRates<2, double>::zero();
    finishRates(p, r);
    EXPECT_EQ(r.dvdt[0], 0.0);
    EXPECT_EQ(r.dvdt[1], -9.81);
}
