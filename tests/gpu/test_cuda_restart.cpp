// Restart on the CUDA engine (issue 5, docs/RELIABILITY.md): N steps straight against N1 steps, a round trip
// of the state and the carried integrator state through a state file, a fresh engine, and N - N1 more steps.
// The restarted engine starts from a fresh cell sort, so its sums run in another order: the result must agree
// within float round-off, not bit for bit. Also the out-of-domain count against the CPU engine's. Every test
// skips, with the reason printed, where no CUDA device is usable.
#include "../common/GpuTestSupport.hpp"
#include "core/Error.hpp"
#include "io/StateFile.hpp"
#include <cstdlib>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace {

struct Snapshot {
    ParticleSet<2> ps;
    TimeState ts;
};

std::unique_ptr<Engine<2>> start(const test::LoadedCase<2>& c, const ParticleSet<2>& ps, const TimeState& ts,
                                 const CarriedState<2>& carried) {
    std::string log;
    auto e = makeEngine<2>(EngineChoice::cuda, c.settings, log);
    EXPECT_EQ(e->name(), "cuda");
    e->setState(ps, ts);
    e->importCarried(carried);
    return e;
}

Snapshot advance(Engine<2>& e, long steps) {
    AdvanceResult r = e.advance(1e9, steps);
    EXPECT_FALSE(r.fault) << r.faultMessage;
    EXPECT_EQ(r.steps, steps);
    Snapshot s;
    e.getState(s.ps, s.ts);
    return s;
}

void restartAgrees(IntegratorType integrator, const char* name) {
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    c.settings.integrator = integrator;
    // SPHFOAM_TEST_RESTART_STEPS shortens the run for compute-sanitizer racecheck, whose host memory grows
    // with the launches it checks (300 steps at 32 lanes took more than 128 GiB: docs/RELIABILITY.md).
    const char* stepsEnv = std::getenv("SPHFOAM_TEST_RESTART_STEPS");
    const long n = stepsEnv && std::atol(stepsEnv) >= 10 ? std::atol(stepsEnv) : 300, first = n * 137 / 300;
    TimeState ts0;
    ts0.deltaT = c.settings.deltaT;
    auto straightEngine = start(c, c.particles, ts0, {});
    const Snapshot straight = advance(*straightEngine, n);

    auto firstEngine = start(c, c.particles, ts0, {});
    const Snapshot mid = advance(*firstEngine, first);
    const CarriedState<2> carried = firstEngine->exportCarried();
    EXPECT_EQ(carried.empty(), integrator != IntegratorType::leapfrog) << name;
    if (!carried.empty()) {
        EXPECT_EQ(carried.size(), mid.ps.size());
        EXPECT_GT(carried.stableDeltaT, 0.0);
    }
    // through the file, as a restart does (float -> double -> float must lose nothing)
    const fs::path f = fs::temp_directory_path() / ("sphfoam_cuda_restart_" + std::to_string(::getpid()));
    writeState<2>(f, mid.ps, mid.ts, c.meta, &carried);
    Snapshot back;
    CarriedState<2> carriedBack;
    CaseMeta meta;
    readState<2>(f, back.ps, back.ts, meta, &carriedBack);
    fs::remove(f);
    firstEngine.reset();

    auto restartedEngine = start(c, back.ps, back.ts, carriedBack);
    const CarriedState<2> again = restartedEngine->exportCarried(); // import then export: the same values
    if (!carried.empty()) {
        EXPECT_EQ(again.drhodt, carried.drhodt);
        EXPECT_EQ(again.dvdt[1], carried.dvdt[1]);
        EXPECT_EQ(again.stableDeltaT, carried.stableDeltaT);
    }
    const Snapshot restarted = advance(*restartedEngine, n - first);
    const double rms = test::rmsPositionDifference(straight.ps, restarted.ps) / c.meta.dx;
    std::printf(
        "[cuda restart, %s] %ld steps straight vs %ld + %ld: t = %.9g / %.9g s, RMS position difference / "
        "dx = %.3e\n",
        name, n, first, n - first, straight.ts.time, restarted.ts.time, rms);
    EXPECT_EQ(straight.ts.step, restarted.ts.step);
    EXPECT_NEAR(straight.ts.time, restarted.ts.time, 1e-5 * straight.ts.time);
    EXPECT_LT(rms, 1e-4) << "more than float round-off";
    EXPECT_EQ(straight.ps.id, restarted.ps.id);
}

} // namespace

TEST(CudaRestart, PredictorCorrectorAgreesWithinFloatRoundOff) {
    SPH_REQUIRE_GPU();
    restartAgrees(IntegratorType::predictorCorrector, "predictorCorrector");
}

TEST(CudaRestart, LeapfrogWithCarriedRatesAgreesWithinFloatRoundOff) {
    SPH_REQUIRE_GPU();
    restartAgrees(IntegratorType::leapfrog, "leapfrog");
}

// With the force kernel's neighbour list (one thread per particle), setState sorts the arrays before the
// first step to size the list: the carried rates must still reach their particles (import then export gives
// the same values, checked in restartAgrees).
TEST(CudaRestart, LeapfrogWithTheNeighbourListAgreesWithinFloatRoundOff) {
    SPH_REQUIRE_GPU();
    ::setenv("SPHFOAM_TPP", "1", 1);
    ::setenv("SPHFOAM_NEIGHBOUR_LIST", "1", 1);
    restartAgrees(IntegratorType::leapfrog, "leapfrog, neighbour list");
    ::unsetenv("SPHFOAM_TPP");
    ::unsetenv("SPHFOAM_NEIGHBOUR_LIST");
}

TEST(CudaRestart, SymplecticAgreesWithinFloatRoundOff) {
    SPH_REQUIRE_GPU();
    restartAgrees(IntegratorType::symplectic, "symplectic");
}

// The device-side count the solver uses between writes agrees with the CPU engine's on the same state.
TEST(CudaRestart, OutOfDomainCountMatchesTheCpuEngine) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    ParticleSet<2> ps = c.particles;
    std::size_t moved = 0;
    for (std::size_t i = 0; i < ps.size() && moved < 7; ++i) {
        if (ps.kind[i] != ParticleKind::fluid)
            continue;
        ps.x[moved % 2][i] =
            moved % 3 ? c.meta.domainMax[moved % 2] + 0.01 : c.meta.domainMin[moved % 2] - 0.01;
        ++moved;
    }
    TimeState ts;
    ts.deltaT = c.settings.deltaT;
    std::string log;
    auto cpu = makeEngine<2>(EngineChoice::cpu, c.settings, log);
    auto gpu = makeEngine<2>(EngineChoice::cuda, c.settings, log);
    cpu->setState(ps, ts);
    gpu->setState(ps, ts);
    EXPECT_EQ(cpu->fluidOutsideDomain(), 7u);
    EXPECT_EQ(gpu->fluidOutsideDomain(), 7u);
    // a carried state of the wrong size is refused (leapfrog: the integrator that carries one)
    auto leapfrog = c.settings;
    leapfrog.integrator = IntegratorType::leapfrog;
    auto gpuLeapfrog = makeEngine<2>(EngineChoice::cuda, leapfrog, log);
    gpuLeapfrog->setState(ps, ts);
    EXPECT_TRUE(gpuLeapfrog->carriesStateBetweenSteps());
    EXPECT_TRUE(gpuLeapfrog->exportCarried().empty()); // no step yet
    CarriedState<2> wrong;
    wrong.resize(3);
    EXPECT_THROW(gpuLeapfrog->importCarried(wrong), Error);
}
