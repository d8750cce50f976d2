// mDBC (English et al. 2022) on the CUDA engine against the CPU engine: both call the same Mdbc.hpp
// functions, so after N steps the positions, the energy and the boundary particles' densities must agree as
// closely as for the other schemes (float against double). Skips, with the reason printed, without a usable
// CUDA device.
#include "../common/GpuTestSupport.hpp"
#include "run/CaseSetup.hpp"
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

using namespace sph;

namespace {

template <int D> test::EngineRun<D> run(EngineChoice which, const test::LoadedCase<D>& c, long steps) {
    return test::runSteps<D>(which, c, steps);
}

template <int D> void expectMdbcAgreement(test::LoadedCase<D> c, long steps, const char* name) {
    ASSERT_EQ(c.settings.params.boundary, BoundaryType::mdbc) << name;
    ASSERT_TRUE(c.settings.ghosts) << name;
    test::EngineRun<D> cpu = run<D>(EngineChoice::cpu, c, steps);
    test::EngineRun<D> gpu = run<D>(EngineChoice::cuda, c, steps);
    ASSERT_EQ(cpu.ps.size(), gpu.ps.size());
    const double rms = test::rmsPositionDifference(cpu.ps, gpu.ps) / c.meta.dx;
    const double eRel =
        std::abs(cpu.dg.totalEnergy() - gpu.dg.totalEnergy()) / std::abs(cpu.dg.totalEnergy());
    // The boundary densities: set from the fluid at the ghosts before every evaluation, the quantity mDBC
    // adds.
    const double rho0 = c.settings.params.eos.rho0;
    double maxRhoDiff = 0, maxExcess = 0;
    for (std::size_t i = 0; i < cpu.ps.size(); ++i) {
        if (cpu.ps.kind[i] != ParticleKind::boundary)
            continue;
        EXPECT_EQ(cpu.ps.id[i], gpu.ps.id[i]);
        maxRhoDiff = std::max(maxRhoDiff, std::abs(cpu.ps.rho[i] - gpu.ps.rho[i]) / rho0);
        maxExcess = std::max(maxExcess, cpu.ps.rho[i] / rho0 - 1);
    }
    std::printf(
        "[mdbc agreement, %s] %ld steps: t_cpu = %.9g s, t_gpu = %.9g s, RMS position difference / dx = "
        "%.3e, energy rel diff = %.3e, max boundary |rho_cpu - rho_gpu| / rho0 = %.3e (max rho_b / rho0 "
        "- 1 = %.3e)\n",
        name, steps, cpu.ts.time, gpu.ts.time, rms, eRel, maxRhoDiff, maxExcess);
    EXPECT_LT(rms, 1e-3);
    EXPECT_EQ(cpu.dg.fluidMass, gpu.dg.fluidMass);
    EXPECT_LT(eRel, 1e-4);
    EXPECT_NEAR(cpu.ts.time, gpu.ts.time, 1e-4 * cpu.ts.time);
    EXPECT_LT(maxRhoDiff, 1e-4);
    EXPECT_GT(maxExcess, 1e-4) << "no boundary particle took a density above rho0: the ghosts saw no fluid";
}

template <int D> test::LoadedCase<D> withMdbc(const std::filesystem::path& dir) {
    auto c = test::loadCase<D>(dir);
    c.settings.params.boundary = BoundaryType::mdbc;
    c.settings.params.mdbc.rho0 = c.settings.params.eos.rho0;
    attachBoundaryGhosts<D>(c.settings, dir, c.particles);
    return c;
}

} // namespace

// The hydrostatic tank: every wall particle of the floor and the side walls below the surface is loaded.
TEST(CudaEngine, AgreesWithCpuMdbcHydrostaticTank) {
    SPH_REQUIRE_GPU();
    expectMdbcAgreement(withMdbc<2>(test::sourceDir() / "cases/hydrostaticTank"), 300, "hydrostaticTank 2D");
}

// The case's mDBC limits reach the GPU (until session 14 its parameters kept the defaults whatever
// boundaryForce said): with determinantLimit 10, above any |det| of the corrected system, every wall particle
// takes the Shepard density on both engines; a GPU left on 1e-3 would extrapolate, ~2e-3 rho0 away
// (Mdbc.TheDeterminantLimitChangesTheWallDensities, CPU engine, dx = 0.05 m: 2.0e-3 after 100 steps).
TEST(CudaEngine, AgreesWithCpuMdbcAtTheCasesLimits) {
    SPH_REQUIRE_GPU();
    auto c = withMdbc<2>(test::sourceDir() / "cases/hydrostaticTank");
    c.settings.params.mdbc.determinantLimit = 10;
    expectMdbcAgreement(c, 300, "hydrostaticTank 2D, Shepard walls");
}

// The Martin & Moyce column (box corners, the surge on a dry floor), with the symplectic integrator.
TEST(CudaEngine, AgreesWithCpuMdbcDamBreak2D) {
    SPH_REQUIRE_GPU();
    expectMdbcAgreement(withMdbc<2>(test::sourceDir() / "cases/damBreak2D"), 300, "damBreak2D");
}

// SPHERIC test 2 at dx = 0.04 m: 3D walls, the box obstacle (layerSide inside), mDBC from its sphSchemes.
TEST(CudaEngine, AgreesWithCpuMdbc3D) {
    SPH_REQUIRE_GPU();
    const auto dir = test::sourceDir() / "tests/data/damBreak3DMdbc";
    expectMdbcAgreement(test::loadCase<3>(dir), 100, "damBreak3D dx 0.04");
}
