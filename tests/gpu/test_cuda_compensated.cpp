// The CUDA engine's compensated positions (float hi + float lo, core/CompensatedSum.hpp, bench/NOTES.md
// v16): the engine returns the double positions it was given, and motion below half a float spacing per step
// accumulates instead of being rounded away. SPHFOAM_COMPENSATED_POSITIONS=0 (plain float updates) runs
// beside it to show that each check can fail. Skips, with the reason printed, without a usable CUDA device.
#include "../common/GpuTestSupport.hpp"
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>

using namespace sph;

namespace {

// A run with SPHFOAM_COMPENSATED_POSITIONS set to 1 or 0 (read when the engine allocates, at setState), or
// unset (env < 0), so that the case's gpu.positions decides.
template <int D> test::EngineRun<D> runCuda(const test::LoadedCase<D>& c, long steps, int env) {
    unsetenv("SPHFOAM_COMPENSATED_POSITIONS");
    if (env >= 0)
        setenv("SPHFOAM_COMPENSATED_POSITIONS", env == 1 ? "1" : "0", 1);
    std::string log;
    auto engine = makeEngine<D>(EngineChoice::cuda, c.settings, log);
    TimeState ts0;
    ts0.deltaT = c.settings.deltaT;
    engine->setState(c.particles, ts0);
    test::EngineRun<D> out;
    if (steps > 0) {
        const AdvanceResult r = engine->advance(1e9, steps);
        EXPECT_FALSE(r.fault) << r.faultMessage;
        EXPECT_EQ(r.steps, steps);
    }
    engine->getState(out.ps, out.ts);
    unsetenv("SPHFOAM_COMPENSATED_POSITIONS");
    return out;
}

template <int D> double maxPositionError(const ParticleSet<D>& a, const ParticleSet<D>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int k = 0; k < D; ++k)
            m = std::max(m, std::abs(a.x[k][i] - b.x[k][i]));
    return m;
}

// A few fluid particles far apart (no neighbours, no gravity): each moves at its constant velocity, a
// displacement of 1e-8 m a step at about 0.5 m, under half the float spacing there (3e-8 m).
template <int D>
test::LoadedCase<D> driftingParticles(const std::filesystem::path& dir, IntegratorType integ) {
    test::LoadedCase<D> c = test::loadCase<D>(dir);
    ParticleSet<D> ps;
    const int n = 4;
    ps.resize(n);
    const double spacing = 1.25 * std::max(c.settings.params.kernel.radius, c.settings.params.lj.r0);
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < D; ++k) {
            ps.x[k][i] = c.meta.domainMin[k] + 0.5 * (c.meta.domainMax[k] - c.meta.domainMin[k]) +
                         (k == 0 ? (i - 1.5) * spacing : 0.0) + 1e-9 * (i + 1);
            ps.v[k][i] = (k == 0 ? 1e-4 : -5e-5) * (1 + 0.25 * i);
        }
        ps.rho[i] = c.settings.params.eos.rho0;
        ps.e[i] = 0;
        ps.m[i] = c.particles.m[0];
        ps.kind[i] = ParticleKind::fluid;
        ps.id[i] = i;
    }
    c.particles = ps;
    for (int k = 0; k < D; ++k)
        c.settings.params.g[k] = 0;
    c.settings.integrator = integ;
    c.settings.adjustTimeStep = false;
    c.settings.deltaT = 1e-4;
    return c;
}

template <int D> void expectSlowDriftKept(const std::filesystem::path& dir, IntegratorType integ) {
    SPH_REQUIRE_GPU();
    const test::LoadedCase<D> c = driftingParticles<D>(dir, integ);
    const long steps = 2000;
    const test::EngineRun<D> comp = runCuda(c, steps, 1), plain = runCuda(c, steps, 0);
    ParticleSet<D> exact = c.particles;
    for (std::size_t i = 0; i < exact.size(); ++i)
        for (int k = 0; k < D; ++k)
            exact.x[k][i] += double(steps) * c.settings.deltaT * c.particles.v[k][i];
    const double eComp = maxPositionError(comp.ps, exact), ePlain = maxPositionError(plain.ps, exact);
    std::printf("[compensated %dD] %ld steps of 1e-8 m: max position error %.3e m compensated, %.3e m plain "
                "(total drift %.3e m)\n",
                D, steps, eComp, ePlain, steps * c.settings.deltaT * 1e-4);
    // The velocities are exactly those set (no force), up to float: the drift is dt * v per step, with
    // relative error ~1e-7 from the float velocity and dt, so ~2e-12 m over 2e-5 m.
    EXPECT_LT(eComp, 1e-10);
    EXPECT_GT(ePlain, 1e-6)
        << "the plain float update moved the particles: the test no longer shows the loss";
}

} // namespace

TEST(CudaCompensated, GetStateReturnsTheDoublePositionsOfSetState) {
    SPH_REQUIRE_GPU();
    const auto c = test::loadCase<2>(test::sourceDir() / "cases/hydrostaticTank");
    const test::EngineRun<2> comp = runCuda(c, 0, 1), plain = runCuda(c, 0, 0);
    const double eComp = maxPositionError(comp.ps, c.particles),
                 ePlain = maxPositionError(plain.ps, c.particles);
    std::printf("[compensated] set/get round trip: max position error %.3e m compensated, %.3e m plain\n",
                eComp, ePlain);
    // hi + float(x - hi) holds 48 of the 53 bits of x: ~1e-15 m at 1 m
    EXPECT_LT(eComp, 1e-13);
    EXPECT_GT(ePlain, 1e-10) << "the plain float positions were exact: the test no longer shows the loss";
}

// hydrostaticTank asks for `gpu.positions: compensated`; the variable, where set, overrides the case.
TEST(CudaCompensated, TheCaseChoosesAndTheVariableOverrides) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/hydrostaticTank");
    ASSERT_TRUE(c.settings.compensatedPositions) << "cases/hydrostaticTank/system/sphSchemes: gpu.positions";
    const double byCase = maxPositionError(runCuda(c, 0, -1).ps, c.particles);
    const double overridden = maxPositionError(runCuda(c, 0, 0).ps, c.particles);
    c.settings.compensatedPositions = false;
    const double plainCase = maxPositionError(runCuda(c, 0, -1).ps, c.particles);
    const double forced = maxPositionError(runCuda(c, 0, 1).ps, c.particles);
    std::printf(
        "[compensated] round trip: case compensated %.3e m, overridden by =0 %.3e m, case float %.3e m, "
        "forced by =1 %.3e m\n",
        byCase, overridden, plainCase, forced);
    EXPECT_LT(byCase, 1e-13);
    EXPECT_GT(overridden, 1e-10);
    EXPECT_GT(plainCase, 1e-10);
    EXPECT_LT(forced, 1e-13);
}

TEST(CudaCompensated, SlowDriftAccumulatesPredictorCorrector2D) {
    expectSlowDriftKept<2>(test::sourceDir() / "cases/hydrostaticTank", IntegratorType::predictorCorrector);
}
TEST(CudaCompensated, SlowDriftAccumulatesSymplectic2D) {
    expectSlowDriftKept<2>(test::sourceDir() / "cases/hydrostaticTank", IntegratorType::symplectic);
}
TEST(CudaCompensated, SlowDriftAccumulatesLeapfrog3D) {
    expectSlowDriftKept<3>(test::sourceDir() / "tests/data/damBreak3DSmall", IntegratorType::leapfrog);
}
