// Tait equation of state: the inverse round trip, the sound speed, and the hydrostatic initial state of the
// seeded damBreakObstacle case.
#include "../common/CaseFixture.hpp"
#include "physics/EquationOfState.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace sph;

namespace {
TaitParams<double> tait(double rho0, double c0, double gamma) {
    TaitParams<double> e;
    e.rho0 = rho0;
    e.gamma = gamma;
    e.c0 = c0;
    e.B = rho0 * c0 * c0 / gamma;
    return e;
}
} // namespace

TEST(EquationOfState, TaitRoundTrip) {
    for (double gamma : {7.0, 1.0, 3.0})
        for (double c0 : {34.3, 125.3, 10.0}) {
            const auto e = tait(1000, c0, gamma);
            for (int i = 0; i <= 400; ++i) {
                const double rho = 1000 * (0.8 + 0.4 * i / 400.0); // 0.8 .. 1.2 rho0
                const double back = taitDensity(e, taitPressure(e, rho));
                EXPECT_NEAR(back, rho, 1e-12 * rho) << "gamma " << gamma << " c0 " << c0;
            }
            // and the other way round, from pressure
            for (double p : {0.0, 1.0, 613.125, 1e4, 78480.0, -1e4}) {
                const double back = taitPressure(e, taitDensity(e, p));
                EXPECT_NEAR(back, p, 1e-12 * e.B) << "gamma " << gamma;
            }
        }
}

TEST(EquationOfState, ReferenceStateAndSoundSpeed) {
    const auto e = tait(1000, 34.3, 7);
    EXPECT_EQ(taitPressure(e, 1000.0), 0.0);
    EXPECT_DOUBLE_EQ(taitSoundSpeed(e, 1000.0), 34.3);
    // c^2 = dP/drho, by central difference
    for (double rho : {980.0, 1000.0, 1013.0}) {
        const double d = 1e-3;
        const double dpdrho = (taitPressure(e, rho + d) - taitPressure(e, rho - d)) / (2 * d);
        const double c = taitSoundSpeed(e, rho);
        EXPECT_NEAR(c * c, dpdrho, 1e-6 * dpdrho);
    }
    // B (rho/rho0)^gamma - B by hand
    EXPECT_NEAR(taitPressure(e, 1010.0), e.B * (std::pow(1.01, 7) - 1), 1e-9 * e.B);
}

// The pressure from the density deviation (the form the engines store): equal to B [(rho/rho0)^gamma - 1] in
// double, and in float accurate to float's relative precision of P itself, where r^7 - 1 from a float rho
// loses digits to the cancellation (the reason for the deviation form; EquationOfState.hpp).
TEST(EquationOfState, PressureOfTheDensityDeviation) {
    for (double gamma : {7.0, 3.0}) {
        const auto e = tait(1000, 22.1, gamma);
        TaitParams<float> ef{1000.f, float(e.B), float(gamma), 22.1f};
        double worstDev = 0, worstAbs = 0;
        for (int i = 1; i <= 200; ++i) {
            const double drho = 5.0 * i / 200.0 * (i % 2 ? 1 : -1); // +-0.025 .. 5 kg/m^3
            // long double: pow(1 + s, gamma) - 1 cancels ~|log10 s| digits, which double cannot spare here
            const double exact =
                double((long double)e.B * (std::pow(1.0L + drho / 1000.0L, (long double)gamma) - 1));
            EXPECT_NEAR(taitPressureOfDeviation(e, drho), exact, 1e-12 * std::abs(exact)) << gamma;
            const float fd = float(drho);
            const double ref = double((long double)ef.B *
                                      (std::pow(1.0L + (long double)fd / 1000.0L, (long double)gamma) - 1));
            worstDev = std::max(worstDev, std::abs(taitPressureOfDeviation(ef, fd) - ref) / std::abs(ref));
            const float r = (1000.f + fd) / 1000.f;
            const float pAbs = gamma == 7 ? ef.B * (r * r * r * r * r * r * r - 1.f)
                                          : ef.B * (std::pow(r, float(gamma)) - 1.f);
            worstAbs = std::max(worstAbs, std::abs(pAbs - ref) / std::abs(ref));
        }
        EXPECT_LT(worstDev, 1e-6) << "gamma " << gamma; // a few float ulps of P
        EXPECT_GT(worstAbs, 1e-4) << "gamma " << gamma; // what the absolute form loses near rho0
    }
}

// The seeded dam break starts hydrostatic: P(rho_i) = rho0 |g| (H - y_i) for every fluid particle below the
// free surface (Monaghan 1994, sec. 3).
TEST(EquationOfState, DamBreakObstacleStartsHydrostatic) {
    const auto c = seedCaseInMemory<2>(test::sourceDir() / "cases" / "damBreakObstacle");
    const auto& ps = c.particles;
    const auto& eos = c.settings.params.eos;
    const auto& gv = c.dicts.gravity.value;
    const double g = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
    ASSERT_NEAR(g, 9.81, 1e-12);
    const double freeSurface = c.meta.floorLevel + c.meta.fluidHeight;
    EXPECT_NEAR(freeSurface, 8.0625, 1e-12);
    // c0^2 = 200 g H with H = 8 m
    EXPECT_NEAR(eos.c0 * eos.c0, 200 * 9.81 * 8.0, 1e-9);
    std::size_t checked = 0;
    double maxRel = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::fluid) {
            EXPECT_EQ(ps.rho[i], eos.rho0);
            continue;
        }
        const double depth = freeSurface - ps.x[1][i];
        ASSERT_GT(depth, 0.0);
        const double expected = eos.rho0 * g * depth;
        const double p = taitPressure(eos, ps.rho[i]);
        const double rel = std::abs(p - expected) / expected;
        maxRel = std::max(maxRel, rel);
        EXPECT_LT(rel, 1e-10) << "particle " << i << " y = " << ps.x[1][i];
        EXPECT_EQ(ps.m[i], eos.rho0 * 0.125 * 0.125);
        ++checked;
    }
    EXPECT_EQ(checked, 4096u);
    RecordProperty("maxRelativePressureError", std::to_string(maxRel));
}

// The density ratio of a pressure step that the Fourtakas diffusion uses per pair: the series branch agrees
// with the closed form rho(P + u (B + P)) / rho(P) - 1 to double round-off for gamma = 7 and another gamma,
// both branches join at |u| = 1e-2, u <= -1 gives -1 (zero density), and in float the series is as accurate
// as float allows (where float pow of (1 + u) loses the small u's digits).
TEST(EquationOfState, DensityRatioOfAPressureStep) {
    for (double gamma : {7.0, 1.4}) {
        TaitParams<double> e{1000.0, 1000.0 * 40 * 40 / gamma, gamma, 40.0};
        double worst = 0;
        for (double u = -9.99e-3; u < 1e-2; u += 1.37e-5) {
            const double exact = std::pow(1.0 + u, 1.0 / gamma) - 1.0;
            const double got = taitDensityRatioMinusOne(e, u);
            worst = std::max(worst, std::abs(got - exact));
            // against rho(P_i + dp) / rho_i - 1 of the inverse Tait equation at P_i = 0.3 B
            const double pI = 0.3 * e.B;
            const double viaTait = taitDensity(e, pI + u * (e.B + pI)) / taitDensity(e, pI) - 1.0;
            ASSERT_NEAR(got, viaTait, 1e-14) << "gamma " << gamma << " u " << u;
        }
        EXPECT_LT(worst, 5e-16) << "gamma " << gamma;
        for (double u : {-0.5, -0.0100001, 0.0100001, 0.3})
            EXPECT_NEAR(taitDensityRatioMinusOne(e, u), std::pow(1.0 + u, 1.0 / gamma) - 1.0, 1e-15) << u;
        EXPECT_NEAR(taitDensityRatioMinusOne(e, 0.00999999), taitDensityRatioMinusOne(e, 0.0100001),
                    1.2e-7 / gamma); // the slope (1/gamma) across du = 1.1e-7, no jump
        EXPECT_EQ(taitDensityRatioMinusOne(e, -1.5), -1.0);
    }
    TaitParams<float> ef{1000.f, 1000.f * 40 * 40 / 7, 7.f, 40.f};
    for (float u : {1e-7f, -3e-6f, 4e-4f, -8e-4f}) {
        const double exact = std::pow(1.0 + double(u), 1.0 / 7.0) - 1.0;
        EXPECT_NEAR(taitDensityRatioMinusOne(ef, u), exact, 1e-7 * std::abs(exact)) << u;
    }
    // the float sum stops at u^3: at the series' edge the term left out, C(1/7, 4) u^4 ~ 2.6e-10, is what
    // (1 + u)^(1/gamma) loses, far below float's 6e-8 on that ratio (a wrong order or sign would show here)
    for (float u : {9.9e-3f, -9.9e-3f, 5e-3f}) {
        const double exact = std::pow(1.0 + double(u), 1.0 / 7.0) - 1.0;
        EXPECT_NEAR(taitDensityRatioMinusOne(ef, u), exact, 5e-10) << u;
    }
}
