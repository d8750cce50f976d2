// The CUDA engine against the reference CPU engine. Every test skips, with the reason printed, where no CUDA
// device is usable (a CPU-only build, or no GPU on the machine).
#include "../common/GpuTestSupport.hpp"
#include "core/Error.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include <gtest/gtest.h>
#include <random>
#ifdef SPHFOAM_HAVE_CUDA
#include "engines/cuda/CudaEngineFactory.hpp"
#endif

using namespace sph;

namespace {

template <int D> using RunResult = test::EngineRun<D>;
using test::runSteps;

template <int D> void expectAgreement(const test::LoadedCase<D>& c, long steps) {
    RunResult<D> cpu = runSteps<D>(EngineChoice::cpu, c, steps);
    RunResult<D> gpu = runSteps<D>(EngineChoice::cuda, c, steps);
    double rms = test::rmsPositionDifference(cpu.ps, gpu.ps) / c.meta.dx;
    double eRel = std::abs(cpu.dg.totalEnergy() - gpu.dg.totalEnergy()) / std::abs(cpu.dg.totalEnergy());
    std::printf(
        "[agreement %dD] %ld steps: t_cpu = %.9g s, t_gpu = %.9g s, RMS dx-relative position difference "
        "= %.3e, energy rel diff = %.3e\n",
        D, steps, cpu.ts.time, gpu.ts.time, rms, eRel);
    EXPECT_LT(rms, 1e-3);
    EXPECT_EQ(cpu.dg.fluidMass, gpu.dg.fluidMass); // mass is carried, never integrated: identical
    EXPECT_LT(eRel, 1e-4);
    // The GPU computes dt in float from float rates, so the step sequences differ in the 5th-6th digit.
    EXPECT_NEAR(cpu.ts.time, gpu.ts.time, 1e-4 * cpu.ts.time);
}

} // namespace

TEST(CudaEngine, AgreesWithCpuOnDamBreakObstacle250Steps) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    expectAgreement(c, 250);
}

TEST(CudaEngine, AgreesWithCpuOnDamBreakObstacleLeapfrog) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    c.settings.integrator = IntegratorType::leapfrog;
    expectAgreement(c, 250);
}

// The CUDA engine re-sorts only when the Verlet skin is used up (StepKernels.cuh, storeState); the CPU engine
// here tests every pair of particles at every evaluation. 600 steps take the flow to ~3 m/s, i.e. many
// re-sorts.
TEST(CudaEngine, VerletSkinRuleMatchesAllPairs) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    auto allPairs = c;
    allPairs.settings.neighbourSearch = NeighbourSearch::allPairs;
    RunResult<2> cpu = runSteps<2>(EngineChoice::cpu, allPairs, 600);
    RunResult<2> gpu = runSteps<2>(EngineChoice::cuda, c, 600);
    double rms = test::rmsPositionDifference(cpu.ps, gpu.ps) / c.meta.dx;
    std::printf("[skin vs allPairs] 600 steps to t = %.4f s, max speed %.3f m/s: RMS position difference / "
                "dx = %.3e\n",
                cpu.ts.time, cpu.dg.maxSpeed, rms);
    EXPECT_GT(cpu.dg.maxSpeed, 2.0); // the flow moved far enough to need several re-sorts
    EXPECT_LT(rms, 1e-3);
}

TEST(CudaEngine, AgreesWithCpuIn3D) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DSmall");
    expectAgreement(c, 100);
}

#ifdef SPHFOAM_HAVE_CUDA
// Settings for clouds of points in [0, domain]^D: Wendland C2 with a reach of 0.1 m, cells of 0.125 / R m.
template <int D> EngineSettings<D> cloudSettings(double domain) {
    EngineSettings<D> s;
    s.params.kernel = makeKernelParams<D, double>(KernelType::wendlandC2, 0.05);
    s.params.lj.r0 = 0.01;
    s.params.eos = {1000, 1e5, 7, 10};
    s.verletSkin = 0.25; // reach + skin = 0.125
    s.meta.domainMin = {0, 0, 0};
    s.meta.domainMax = {domain, domain, domain};
    return s;
}

// n fluid points at rest, uniformly in the box [0, extent) (extent per axis).
template <int D> ParticleSet<D> cloud(unsigned seed, std::size_t n, const std::array<double, D>& extent) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    ParticleSet<D> ps;
    ps.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < D; ++k) {
            ps.x[k][i] = extent[k] * u(rng);
            ps.v[k][i] = 0;
        }
        ps.rho[i] = 1000;
        ps.e[i] = 0;
        ps.m[i] = 1;
        ps.kind[i] = ParticleKind::fluid;
        ps.id[i] = std::int64_t(i);
    }
    return ps;
}

// The cloud fills [0, 1)^D of a domain [0, domain]^D (a large domain: many cells, most of them empty).
template <int D> void compareNeighbourSets(unsigned seed, std::size_t n, double domain = 1.0) {
    std::array<double, D> unit;
    unit.fill(1.0);
    ParticleSet<D> ps = cloud<D>(seed, n, unit);
    // Some points on multiples of 0.125 (cell edges at R = 1): the clamped binning must keep them.
    for (std::size_t i = 0; i < n; i += 7)
        ps.x[0][i] = 0.125 * double(i % 8);
    EngineSettings<D> s = cloudSettings<D>(domain);
    const double radius = 0.1;
    auto gpu = cudaNeighbourSets<D>(s, ps, radius);
    std::array<const double*, D> x;
    for (int k = 0; k < D; ++k)
        x[k] = ps.x[k].data();
    NeighbourList<D> ref;
    ref.buildAllPairs(x, n, radius);
    std::size_t mismatched = 0, ambiguous = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::vector<std::uint32_t> want(ref.begin(i), ref.end(i));
        if (want == gpu[i])
            continue;
        // The GPU compares float distances: only pairs within float rounding of the radius may differ.
        std::vector<std::uint32_t> diff;
        std::set_symmetric_difference(want.begin(), want.end(), gpu[i].begin(), gpu[i].end(),
                                      std::back_inserter(diff));
        for (auto j : diff) {
            double r2 = 0;
            for (int k = 0; k < D; ++k)
                r2 += (ps.x[k][i] - ps.x[k][j]) * (ps.x[k][i] - ps.x[k][j]);
            if (std::abs(std::sqrt(r2) - radius) < 1e-6)
                ++ambiguous;
            else
                ++mismatched;
        }
    }
    EXPECT_EQ(mismatched, 0u);
    EXPECT_LT(ambiguous, n / 100 + 1);
}

TEST(CudaNeighbours, MatchBruteForce2D) {
    SPH_REQUIRE_GPU();
    compareNeighbourSets<2>(1, 4000);
    compareNeighbourSets<2>(2, 20000);
}
TEST(CudaNeighbours, MatchBruteForce3D) {
    SPH_REQUIRE_GPU();
    compareNeighbourSets<3>(3, 8000);
}
// The other cell layout of each dimension (v20): cells split in two along x in 2D, not split in 3D (the
// defaults are the reverse).
TEST(CudaNeighbours, MatchBruteForceOtherCellSplit) {
    SPH_REQUIRE_GPU();
    {
        test::ScopedEnv split("SPHFOAM_CELL_SPLIT_X", "2");
        compareNeighbourSets<2>(5, 20000);
    }
    test::ScopedEnv split("SPHFOAM_CELL_SPLIT_X", "1");
    compareNeighbourSets<3>(6, 8000);
}
// 7^3 m^3 in cells of 0.125/3 m (0.125/6 m along x): 9.5M cells in 9,300 tiles of 1024, so the scan of the
// tile totals carries over more than one pass of 8192 (CellSortKernels.cuh).
TEST(CudaNeighbours, MatchBruteForceManyCells3D) {
    SPH_REQUIRE_GPU();
    compareNeighbourSets<3>(4, 8000, 7.0);
}

// More particles in one tile of the cell table than its 16-bit offsets hold (DeviceView.cuh) is a fault with
// a clear message, never a wrong neighbour search: 70,000 points in one cell (the count's own overflow,
// caught in kSortAssign) and spread over a few cells of one tile (the tile total, caught in the scan).
TEST(CudaEngine, ParticlesPiledUpInOneCellTileAreAClearFault) {
    SPH_REQUIRE_GPU();
    const EngineSettings<3> s = cloudSettings<3>(1.0);
    for (const std::array<double, 3>& extent :
         {std::array<double, 3>{0.01, 0.01, 0.01}, std::array<double, 3>{0.1, 0.03, 0.03}}) {
        SCOPED_TRACE("cloud of " + std::to_string(extent[0]) + " m along x");
        std::string log;
        auto engine = makeEngine<3>(EngineChoice::cuda, s, log);
        engine->setState(cloud<3>(7, 70000, extent), TimeState{});
        const AdvanceResult r = engine->advance(1e9, 1);
        EXPECT_TRUE(r.fault);
        EXPECT_NE(r.faultMessage.find("piled up"), std::string::npos) << r.faultMessage;
        EXPECT_EQ(r.steps, 0);
    }
}
#endif

TEST(CudaEngine, EngineCudaWithoutDeviceIsAClearError) {
    std::string why;
    if (cudaEngineAvailable(why))
        GTEST_SKIP() << "a CUDA device is present; this test checks the no-device path";
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    std::string log;
    try {
        makeEngine<2>(EngineChoice::cuda, c.settings, log);
        FAIL() << "engine cuda without a device must throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("engine cuda requested"), std::string::npos) << e.what();
    }
    auto eng = makeEngine<2>(EngineChoice::automatic, c.settings, log);
    EXPECT_EQ(eng->name(), "cpu");
    EXPECT_NE(log.find("falling back to the CPU engine"), std::string::npos);
}
