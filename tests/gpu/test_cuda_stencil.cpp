// The clipped cell traversal of the CUDA engine (CellTraversal.cuh, bench/NOTES.md v8): visiting only the
// stencil rows within reach, each clipped to the chord, leaves out candidates whose pair terms are exactly
// zero, so N steps with it equal N steps over the full stencil (SPHFOAM_FULL_STENCIL=1) bit for bit, in 2D
// and 3D, at every cells-per-reach setting, with the cells split in two along x (the default, v20) or not.
// Each test skips, with the reason printed, where no CUDA device is usable.
#include "../common/GpuTestSupport.hpp"
#include <cstdlib>
#include <gtest/gtest.h>
#include <optional>
#include <string>

using namespace sph;

namespace {

using test::ScopedEnv;

// tpp "0": the engine's own choice of lanes per particle (the small cases here get groups of lanes);
// "1": the one-thread force kernel of large cases.
template <int D>
test::EngineRun<D> run(const test::LoadedCase<D>& c, long steps, bool full, const char* R, const char* tpp,
                       const char* minBlocks = "1", const char* list = "0",
                       const char* listCapacity = nullptr) {
    ScopedEnv q("SPHFOAM_FORCE_MINBLOCKS", minBlocks);
    ScopedEnv l("SPHFOAM_NEIGHBOUR_LIST", list);
    std::optional<ScopedEnv> lc;
    if (listCapacity)
        lc.emplace("SPHFOAM_NEIGHBOUR_LIST_CAPACITY", listCapacity);
    ScopedEnv r("SPHFOAM_CELLS_PER_REACH", R);
    ScopedEnv f("SPHFOAM_FULL_STENCIL", full ? "1" : "0");
    ScopedEnv t("SPHFOAM_TPP", tpp);
    return test::runSteps<D>(EngineChoice::cuda, c, steps);
}

template <int D> void expectIdentical(const test::EngineRun<D>& a, const test::EngineRun<D>& b) {
    ASSERT_EQ(a.ps.size(), b.ps.size());
    for (int d = 0; d < D; ++d) {
        EXPECT_EQ(a.ps.x[d], b.ps.x[d]) << "x" << d;
        EXPECT_EQ(a.ps.v[d], b.ps.v[d]) << "v" << d;
    }
    EXPECT_EQ(a.ps.rho, b.ps.rho);
    EXPECT_EQ(a.ps.e, b.ps.e);
    EXPECT_EQ(a.ts.time, b.ts.time);
}

} // namespace

TEST(CudaStencil, ClippedRowsEqualTheFullStencil2D) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    for (const char* split : {"1", "2"})
        for (const char* R : {"1", "2", "3"})
            for (const char* tpp : {"0", "1"}) {
                ScopedEnv x("SPHFOAM_CELL_SPLIT_X", split);
                SCOPED_TRACE(std::string("cells per reach ") + R + ", split " + split + ", lanes " + tpp);
                expectIdentical(run<2>(c, 300, false, R, tpp), run<2>(c, 300, true, R, tpp));
            }
}

TEST(CudaStencil, ClippedRowsEqualTheFullStencil3D) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DSmall");
    for (const char* split : {"1", "2"})
        for (const char* R : {"2", "3"})
            for (const char* tpp : {"0", "1"}) {
                ScopedEnv x("SPHFOAM_CELL_SPLIT_X", split);
                SCOPED_TRACE(std::string("cells per reach ") + R + ", split " + split + ", lanes " + tpp);
                expectIdentical(run<3>(c, 150, false, R, tpp), run<3>(c, 150, true, R, tpp));
            }
}

// mDBC: the ghost nodes' fluid neighbours are found by the same traversal (CudaMdbc.cu).
TEST(CudaStencil, ClippedRowsEqualTheFullStencilMdbc) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DMdbc");
    ASSERT_EQ(c.settings.params.boundary, BoundaryType::mdbc);
    expectIdentical(run<3>(c, 60, false, "3", "1"), run<3>(c, 60, true, "3", "1"));
}

// The register cap of the one-thread kernel (SPHFOAM_FORCE_MINBLOCKS=8: 64 registers for the benchmark's and
// the new cases' schemes, bench/NOTES.md v12) changes only where values live, not the arithmetic:
// bit-identical states for the new cases' scheme (Wendland C2, DBC, delta-SPH) in 2D and the benchmark's in
// 3D.
TEST(CudaStencil, RegisterCapEqualsTheUncappedKernel) {
    SPH_REQUIRE_GPU();
    auto c2 = test::loadCase<2>(test::sourceDir() / "cases/damBreak2D");
    expectIdentical(run<2>(c2, 200, false, "3", "1", "8"), run<2>(c2, 200, false, "3", "1", "1"));
    auto c3 = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DSmall");
    c3.settings.params.densityDiffusion = DensityDiffusionType::fourtakas2019; // the benchmark's scheme
    c3.settings.params.delta = 0.1;
    expectIdentical(run<3>(c3, 100, false, "3", "1", "8"), run<3>(c3, 100, false, "3", "1", "1"));
}

// The neighbour list of the one-thread force kernel (CudaNeighbourList.cu, bench/NOTES.md v14) holds every
// entry within reach plus skin at the last sort, in the cell traversal's order: the same sums as walking the
// cells, bit for bit, for the seed's scheme (Gaussian, Lennard-Jones walls) and the new cases' (Wendland C2,
// DBC, delta-SPH) in 2D, the leapfrog integrator, and DBC and mDBC in 3D. A capacity of 24 entries overflows
// for most particles, which then walk their cells: still the same sums. The list's memory shows that it was
// built.
TEST(CudaStencil, NeighbourListEqualsTheCellWalk) {
    SPH_REQUIRE_GPU();
    auto check = [](const auto& without, const auto& with) {
        expectIdentical(with, without);
        EXPECT_GT(with.bytesPerParticle, without.bytesPerParticle + 4 * 16) << "no list was built";
    };
    auto seed = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    {
        SCOPED_TRACE("damBreakObstacle");
        check(run<2>(seed, 300, false, "3", "1"), run<2>(seed, 300, false, "3", "1", "1", "1"));
    }
    {
        auto leapfrog = seed; // the integrator of the benchmark (and of CudaRestart's leapfrog test)
        leapfrog.settings.integrator = IntegratorType::leapfrog;
        SCOPED_TRACE("damBreakObstacle, leapfrog");
        check(run<2>(leapfrog, 300, false, "3", "1"), run<2>(leapfrog, 300, false, "3", "1", "1", "1"));
    }
    auto dbc2 = test::loadCase<2>(test::sourceDir() / "cases/damBreak2D");
    {
        SCOPED_TRACE("damBreak2D");
        check(run<2>(dbc2, 200, false, "3", "1"), run<2>(dbc2, 200, false, "3", "1", "1", "1"));
    }
    auto small3 = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DSmall");
    const auto base3 = run<3>(small3, 150, false, "3", "1");
    {
        SCOPED_TRACE("damBreak3DSmall");
        check(base3, run<3>(small3, 150, false, "3", "1", "1", "1"));
    }
    {
        SCOPED_TRACE("damBreak3DSmall, capacity 24 (overflows)");
        check(base3, run<3>(small3, 150, false, "3", "1", "1", "1", "24"));
    }
    {
        SCOPED_TRACE("damBreak3DSmall, capacity 90 (some overflow)");
        check(base3, run<3>(small3, 150, false, "3", "1", "1", "1", "90"));
    }
    {
        SCOPED_TRACE("damBreak3DSmall, 64-register cap");
        check(run<3>(small3, 150, false, "3", "1", "8"), run<3>(small3, 150, false, "3", "1", "8", "1"));
    }
    auto mdbc = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DMdbc");
    {
        SCOPED_TRACE("damBreak3DMdbc");
        check(run<3>(mdbc, 60, false, "3", "1"), run<3>(mdbc, 60, false, "3", "1", "1", "1"));
    }
}
