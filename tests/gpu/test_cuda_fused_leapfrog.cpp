// The fused leapfrog step of the CUDA engine (SPHFOAM_FUSED_LEAPFROG=1, FusedLeapfrogKernels.cuh,
// bench/NOTES.md v18) against the separate corrector and drift kernels: the same arithmetic in another kernel
// layout, so the states, the times, the step counts and the carried rates must be the same bit for bit, over
// runs that cross graph launches, re-sorts and a landing on the target time; and a fault must be reported at
// the same step and time. Skips, with the reason printed, without a usable CUDA device.
#include "../common/GpuTestSupport.hpp"
#include <cstdlib>
#include <gtest/gtest.h>

using namespace sph;

namespace {

template <int D> struct FusedRun {
    ParticleSet<D> ps;
    TimeState ts;
    CarriedState<D> carried;
    std::vector<AdvanceResult> results;
    std::vector<TimeState> times; // after each advance
    std::string kernels;          // the engine's kernelChoices() after setState
};

// The case advanced to each target time in turn (steps at most maxSteps per advance), with the fused kernel
// or without (the variable is read at setState).
template <int D>
FusedRun<D> runLeapfrog(const test::LoadedCase<D>& c, bool fused, const std::vector<double>& targets,
                        long maxSteps) {
    setenv("SPHFOAM_FUSED_LEAPFROG", fused ? "1" : "0", 1);
    std::string log;
    auto engine = makeEngine<D>(EngineChoice::cuda, c.settings, log);
    TimeState ts0;
    ts0.deltaT = c.settings.deltaT;
    engine->setState(c.particles, ts0);
    unsetenv("SPHFOAM_FUSED_LEAPFROG");
    FusedRun<D> out;
    out.kernels = engine->kernelChoices();
    // the layout asked for is the one that runs: else both runs take the separate kernels and agree trivially
    EXPECT_EQ(out.kernels.find("corrector fused") != std::string::npos, fused) << out.kernels;
    for (double t : targets) {
        out.results.push_back(engine->advance(t, maxSteps));
        ParticleSet<D> ps;
        TimeState ts;
        engine->getState(ps, ts);
        out.times.push_back(ts);
        if (out.results.back().fault)
            break;
    }
    engine->getState(out.ps, out.ts);
    out.carried = engine->exportCarried();
    return out;
}

// Counts the entries of a and b that differ in any bit (0 when they are equal as doubles or both NaN).
std::size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
    std::size_t n = a.size() == b.size() ? 0 : std::max(a.size(), b.size());
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        n += !(a[i] == b[i] || (a[i] != a[i] && b[i] != b[i]));
    return n;
}

template <int D>
void expectIdentical(const FusedRun<D>& fused, const FusedRun<D>& separate, const char* what) {
    ASSERT_EQ(fused.results.size(), separate.results.size()) << what;
    for (std::size_t k = 0; k < fused.results.size(); ++k) {
        EXPECT_EQ(fused.results[k].steps, separate.results[k].steps) << what << ", advance " << k;
        EXPECT_EQ(fused.results[k].fault, separate.results[k].fault) << what << ", advance " << k;
        EXPECT_EQ(fused.results[k].faultMessage, separate.results[k].faultMessage)
            << what << ", advance " << k;
    }
    for (std::size_t k = 0; k < fused.times.size() && k < separate.times.size(); ++k) {
        EXPECT_EQ(fused.times[k].time, separate.times[k].time) << what << ", advance " << k;
        EXPECT_EQ(fused.times[k].step, separate.times[k].step) << what << ", advance " << k;
    }
    EXPECT_EQ(fused.ts.step, separate.ts.step) << what;
    EXPECT_EQ(fused.ts.time, separate.ts.time) << what;
    EXPECT_EQ(fused.ts.deltaT, separate.ts.deltaT) << what;
    std::size_t bad = differing(fused.ps.rho, separate.ps.rho) + differing(fused.ps.e, separate.ps.e);
    for (int k = 0; k < D; ++k)
        bad += differing(fused.ps.x[k], separate.ps.x[k]) + differing(fused.ps.v[k], separate.ps.v[k]);
    EXPECT_EQ(bad, 0u) << what << ": state entries that differ";
    std::size_t badRates = differing(fused.carried.drhodt, separate.carried.drhodt) +
                           differing(fused.carried.dedt, separate.carried.dedt);
    for (int k = 0; k < D; ++k)
        badRates += differing(fused.carried.dvdt[k], separate.carried.dvdt[k]) +
                    differing(fused.carried.xsph[k], separate.carried.xsph[k]);
    EXPECT_EQ(badRates, 0u) << what << ": carried rates that differ";
    EXPECT_EQ(fused.carried.stableDeltaT, separate.carried.stableDeltaT) << what;
    std::printf(
        "[fused leapfrog] %s: %lld steps to t = %.9g s, %zu particles; %zu state and %zu rate entries "
        "differ\n",
        what, (long long)fused.ts.step, fused.ts.time, fused.ps.size(), bad, badRates);
}

// Steps per advance: 400, or SPHFOAM_TEST_FUSED_STEPS (at least 20) for compute-sanitizer racecheck, whose host
// memory grows with the launches it checks (bench/gpu_run.sh stage fused; the 400-step runs took the lent
// machine's 128 GiB).
long fusedTestSteps() {
    const char* env = std::getenv("SPHFOAM_TEST_FUSED_STEPS");
    const long n = env ? std::atol(env) : 400;
    return n >= 20 ? n : 400;
}

template <int D> void expectFusedEqualsSeparate(const std::filesystem::path& dir, bool compensated) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<D>(dir);
    c.settings.integrator = IntegratorType::leapfrog;
    c.settings.compensatedPositions = compensated;
    unsetenv("SPHFOAM_COMPENSATED_POSITIONS"); // the case setting above decides
    // Three advances: two land on target times inside a graph of 25 steps, the third ends on the step
    // limit; 400 steps of a collapsing column use up the Verlet skin several times.
    const long steps = fusedTestSteps();
    const double t1 = 137.5 * c.settings.deltaT * double(steps) / 400.0, t2 = 2.1 * t1;
    const std::vector<double> targets{t1, t2, 1e9};
    const FusedRun<D> fused = runLeapfrog(c, true, targets, steps),
                      separate = runLeapfrog(c, false, targets, steps);
    ASSERT_FALSE(separate.results.back().fault) << separate.results.back().faultMessage;
    ASSERT_EQ(separate.times.size(), 3u);
    EXPECT_EQ(separate.times[0].time, t1) << "the first advance lands on its target";
    EXPECT_EQ(separate.times[1].time, t2) << "the second advance lands on its target";
    EXPECT_EQ(separate.results.back().steps, steps);
    expectIdentical(fused, separate, compensated ? "compensated positions" : "float positions");
}

// A density band just above the seeded (hydrostatic) densities, which the collapse leaves after some steps
// (the CPU engine, double, leaves it in step 27 of 2000, the second graph of 25 steps on the GPU).
double faultingBand(const test::LoadedCase<2>& c) {
    double m = 0;
    for (std::size_t i = 0; i < c.particles.size(); ++i)
        if (c.particles.kind[i] == ParticleKind::fluid)
            m = std::max(m, c.particles.rho[i] / c.settings.params.eos.rho0);
    return m + 1e-3;
}

} // namespace

TEST(CudaFusedLeapfrog, EqualsTheSeparateKernels2D) {
    expectFusedEqualsSeparate<2>(test::sourceDir() / "cases/damBreakObstacle", false);
}
TEST(CudaFusedLeapfrog, EqualsTheSeparateKernelsWithCompensatedPositions2D) {
    expectFusedEqualsSeparate<2>(test::sourceDir() / "cases/damBreakObstacle", true);
}
TEST(CudaFusedLeapfrog, EqualsTheSeparateKernelsWithDynamicBoundaries2D) {
    expectFusedEqualsSeparate<2>(test::sourceDir() / "cases/damBreak2D", false);
}
TEST(CudaFusedLeapfrog, EqualsTheSeparateKernels3D) {
    expectFusedEqualsSeparate<3>(test::sourceDir() / "tests/data/damBreak3DSmall", false);
}
TEST(CudaFusedLeapfrog, EqualsTheSeparateKernelsWithMdbc3D) {
    expectFusedEqualsSeparate<3>(test::sourceDir() / "tests/data/damBreak3DMdbc", false);
}

// A density band so narrow that the collapse leaves it within a few hundred steps: the fault comes from the
// corrector, which the fused kernel runs after it has begun the next step, so the step and time it reports
// must be taken back to the step of the fault, and the carried stability limit to that step's. (The other
// particles' states are not compared: after a fault, blocks that start later skip their update in either
// layout, and in the fused one the blocks before have drifted on; the faulty particle keeps its corrected
// state in both.)
TEST(CudaFusedLeapfrog, AFaultIsReportedAtTheStepOfTheSeparateKernels) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    c.settings.integrator = IntegratorType::leapfrog;
    c.settings.rhoMaxFactor = faultingBand(c);
    const FusedRun<2> fused = runLeapfrog(c, true, {1e9}, 2000),
                      separate = runLeapfrog(c, false, {1e9}, 2000);
    ASSERT_TRUE(separate.results.back().fault) << "the band no longer provokes a fault: tighten it";
    EXPECT_TRUE(fused.results.back().fault);
    EXPECT_GT(separate.results.back().steps, 1) << "a fault in the first step would not test the graph";
    EXPECT_EQ(fused.results.back().steps, separate.results.back().steps);
    // which particle is named depends on which faulting thread comes first, in either layout
    EXPECT_EQ(fused.results.back().faultMessage.rfind("density out of band", 0), 0u);
    EXPECT_EQ(fused.ts.step, separate.ts.step);
    EXPECT_EQ(fused.ts.time, separate.ts.time);
    EXPECT_EQ(fused.ts.deltaT, separate.ts.deltaT);
    EXPECT_EQ(fused.carried.stableDeltaT, separate.carried.stableDeltaT);
    std::printf("[fused leapfrog] fault at step %lld (t = %.9g s) both ways: %s\n",
                (long long)separate.ts.step, separate.ts.time, separate.results.back().faultMessage.c_str());
}
