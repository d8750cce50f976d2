// The CUDA engine as the engine of every rank (one GPU per rank, or several ranks sharing one) against the
// serial CUDA engine. Run on the GPU machine by bench/gpu_run.sh (stage mpi); where a rank has no usable
// device every test is skipped with the reason.
//
// Bound: the halo copies sit behind a cell's own particles in the cell order, so the neighbour sums near a
// slab bound run in another order than in the serial run: float round-off, which a dam break amplifies.
// The bound is issue 3's for the CUDA engine against the CPU engine: RMS position difference below 1e-3 dx.
#include "ParallelTestSupport.hpp"
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <vector>

namespace sph::test {
namespace {

// Every rank picks its GPU and checks it; a rank without one makes every rank skip (the tests are
// collective).
bool everyRankHasAGpu(std::string& why) {
    const Communicator comm;
    selectCudaDeviceForRank(comm.localRank());
    const bool gpu = cudaEngineAvailable(why);
    const bool all = comm.min(gpu ? 1.0 : 0.0) > 0;
    if (gpu && !all)
        why = "another rank has no usable CUDA device";
    return all;
}

struct Agreement {
    double rmsOverDx = 0, maxOverDx = 0;
    double maxRhoRelative = 0; // max |rho_a - rho_b| / rho_b
    bool sameIds = true;
    std::size_t worst = 0;    // the index of the particle furthest apart
    std::size_t worstRho = 0; // the index of the particle whose densities differ most
};

template <int D> Agreement compare(const ParticleSet<D>& a, const ParticleSet<D>& b, double dx) {
    Agreement g;
    double sum2 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        g.sameIds = g.sameIds && a.id[i] == b.id[i] && a.kind[i] == b.kind[i];
        double d2 = 0;
        for (int k = 0; k < D; ++k)
            d2 += (a.x[k][i] - b.x[k][i]) * (a.x[k][i] - b.x[k][i]);
        sum2 += d2;
        if (std::sqrt(d2) / dx > g.maxOverDx)
            g.worst = i;
        g.maxOverDx = std::max(g.maxOverDx, std::sqrt(d2) / dx);
        if (std::abs(a.rho[i] - b.rho[i]) / b.rho[i] > g.maxRhoRelative)
            g.worstRho = i;
        g.maxRhoRelative = std::max(g.maxRhoRelative, std::abs(a.rho[i] - b.rho[i]) / b.rho[i]);
    }
    g.rmsOverDx = a.size() ? std::sqrt(sum2 / double(a.size())) / dx : 0.0;
    return g;
}

// The `count` particles whose densities differ most between a (decomposed) and b (serial), with their
// kinds, positions and velocity differences: whether a difference sits at a cut, at a wall, or in the fluid's
// velocities too (printed by the short runs of MdbcMatchesSerialCuda, to find its cause).
template <int D>
void printLargestDensityDifferences(const ParticleSet<D>& a, const ParticleSet<D>& b, int count) {
    std::vector<std::size_t> order(a.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    auto drho = [&](std::size_t i) { return std::abs(a.rho[i] - b.rho[i]); };
    const std::size_t k = std::min<std::size_t>(std::size_t(count), order.size());
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(k), order.end(),
                      [&](std::size_t x, std::size_t y) { return drho(x) > drho(y); });
    double maxDvFluid = 0, maxDvBoundary = 0;
    std::size_t worstBoundary = a.size();
    for (std::size_t i = 0; i < a.size(); ++i) {
        double dv2 = 0;
        for (int d = 0; d < D; ++d)
            dv2 += (a.v[d][i] - b.v[d][i]) * (a.v[d][i] - b.v[d][i]);
        const bool fluid = b.kind[i] == ParticleKind::fluid;
        double& m = fluid ? maxDvFluid : maxDvBoundary;
        if (!fluid && std::sqrt(dv2) > m)
            worstBoundary = i;
        m = std::max(m, std::sqrt(dv2));
    }
    auto print = [&](std::size_t i) {
        std::cout << "  id " << b.id[i] << (b.kind[i] == ParticleKind::fluid ? " fluid" : " boundary")
                  << " at";
        for (int d = 0; d < D; ++d)
            std::cout << " " << b.x[d][i];
        std::cout << ": rho " << a.rho[i] << " / " << b.rho[i] << ", v";
        for (int d = 0; d < D; ++d)
            std::cout << " " << a.v[d][i] << "/" << b.v[d][i];
        std::cout << "\n";
    };
    std::cout << "  max |dv|: fluid " << maxDvFluid << " m/s, boundary " << maxDvBoundary << " m/s\n";
    for (std::size_t r = 0; r < k; ++r)
        print(order[r]);
    if (worstBoundary < a.size()) {
        std::cout << "  the boundary particle whose velocity differs most:\n";
        print(worstBoundary);
    }
}

template <int D>
void expectDecomposedCudaMatchesSerialCuda(const std::filesystem::path& caseDir, IntegratorType integrator,
                                           SlabBounds bounds, long steps, const char* name,
                                           double skin = -1) {
    std::string why;
    if (!everyRankHasAGpu(why))
        GTEST_SKIP() << "no usable CUDA device: " << why;
    const Communicator comm;
    SeededCase<D> c = seedCaseInMemory<D>(caseDir);
    c.settings.integrator = integrator;
    if (skin >= 0) // the serial run too: both sort at every evaluation with no skin
        c.settings.verletSkin = skin;
    const DecomposedRun<D> run = runDecomposed(c, c.settings, bounds, steps, 20, 0, EngineChoice::cuda);
    ASSERT_FALSE(run.fault);
    if (comm.rank() != 0)
        return;
    for (const auto& p : run.problems) // a particle lost or duplicated by a migration
        ADD_FAILURE() << p;
    const ParticleSet<D> serial = runSerial(c, c.settings, steps, EngineChoice::cuda);
    ASSERT_EQ(run.all.size(), serial.size());
    const Agreement g = compare(run.all, serial, c.meta.dx);
    std::cout << "[ " << name << " ] " << comm.size() << " CUDA ranks, " << steps << " steps, "
              << serial.size() << " particles: RMS |dx| / dx = " << g.rmsOverDx
              << ", max |dx| / dx = " << g.maxOverDx << ", max |drho| / rho = " << g.maxRhoRelative << ", "
              << run.migrated << " migrated (the initial distribution included), halo " << run.haloWidth
              << " m\n";
    // Where the worst particle is says which cause to look at: next to a cut (the halo) or to a wall (mDBC).
    std::cout << "[ " << name << " ] furthest apart: id " << serial.id[g.worst]
              << (serial.kind[g.worst] == ParticleKind::fluid ? " (fluid)" : " (boundary)") << " at";
    for (int k = 0; k < D; ++k)
        std::cout << " " << serial.x[k][g.worst];
    std::cout << " m; densities furthest apart: id " << serial.id[g.worstRho]
              << (serial.kind[g.worstRho] == ParticleKind::fluid ? " (fluid)" : " (boundary)") << " at";
    for (int k = 0; k < D; ++k)
        std::cout << " " << serial.x[k][g.worstRho];
    std::cout << " m, rho " << run.all.rho[g.worstRho] << " against " << serial.rho[g.worstRho]
              << " kg/m^3; cuts along axis " << bounds.axis << ":";
    for (double cut : bounds.cuts)
        std::cout << " " << cut;
    std::cout << "\n";
    if (steps <= 10)
        printLargestDensityDifferences(run.all, serial, 8);
    EXPECT_TRUE(g.sameIds); // the same particles, kinds (and so masses) included
    EXPECT_LT(g.rmsOverDx, 1e-3);
    // A stale or missing halo shows at the slab bounds first: no single particle may be far off either.
    EXPECT_LT(g.maxOverDx, 2e-2);
    EXPECT_LT(g.maxRhoRelative, 1e-3);
}

TEST(ParallelCuda, PredictorCorrector500StepsMatchSerialCuda) {
    const Communicator comm;
    expectDecomposedCudaMatchesSerialCuda<2>(mpiCaseDir(), IntegratorType::predictorCorrector,
                                             columnCuts(comm.size()), 500, "cuda predictorCorrector");
}

TEST(ParallelCuda, Leapfrog500StepsMatchSerialCuda) {
    const Communicator comm;
    expectDecomposedCudaMatchesSerialCuda<2>(mpiCaseDir(), IntegratorType::leapfrog, columnCuts(comm.size()),
                                             500, "cuda leapfrog");
}

TEST(ParallelCuda, SymplecticWithAnEmptyRankMatchesSerialCuda) {
    // slabs along y, the last one above everything: a rank with no particle makes the same calls
    const Communicator comm;
    SlabBounds b = equalWidthSlabs(comm.size() - 1, 1, -1, 13);
    b.cuts.push_back(20);
    b.cutIds.push_back(SlabBounds::kWholePlane);
    expectDecomposedCudaMatchesSerialCuda<2>(mpiCaseDir(), IntegratorType::symplectic, b, 200,
                                             "cuda symplectic, empty rank");
}

TEST(ParallelCuda, GrowingTheArraysKeepsTheState) {
    // No room for the halo at setState: every first refresh after a migration grows the arrays mid-advance,
    // keeping the owned entries and the start-of-step state (ensureCapacity).
    const Communicator comm;
    setenv("SPHFOAM_HALO_ROOM", "0", 1);
    expectDecomposedCudaMatchesSerialCuda<2>(mpiCaseDir(), IntegratorType::predictorCorrector,
                                             columnCuts(comm.size()), 200, "cuda, arrays grown");
    unsetenv("SPHFOAM_HALO_ROOM");
}

// cases/damBreak2D: DBC walls, whose particles' densities evolve and travel in the halo; symplectic,
// delta-SPH, Wendland C2. Slabs over the particles' x extent cut the column (x in [0, a]).
struct DamBreak2DCut {
    std::filesystem::path dir = sph::test::sourceDir() / "cases" / "damBreak2D";
    SeededCase<2> c = seedCaseInMemory<2>(dir);
    SlabBounds bounds = slabsOverTheXExtent(Communicator().size(), c.particles, true);
};

TEST(ParallelCuda, DynamicBoundariesMatchSerialCuda) {
    const DamBreak2DCut d;
    expectDecomposedCudaMatchesSerialCuda<2>(d.dir, d.c.settings.integrator, d.bounds, 300,
                                             "cuda DBC damBreak2D");
}

TEST(ParallelCuda, ThreeDimensionsMatchSerialCuda) {
    const Communicator comm;
    const auto dir = sph::test::sourceDir() / "tests" / "data" / "damBreak3DSmall";
    const SeededCase<3> c = seedCaseInMemory<3>(dir);
    expectDecomposedCudaMatchesSerialCuda<3>(
        dir, c.settings.integrator, slabsOverTheXExtent(comm.size(), c.particles, false), 100, "cuda 3D");
}

TEST(ParallelCuda, MdbcMatchesSerialCuda) {
    // mDBC walls: the halo widened by the largest ghost offset, each rank's wall densities from its owned and
    // halo fluid, then a second values-only exchange to the halo copies. Cuts near the tank wall (x = 3.22 m)
    // put a wall on one rank and the fluid at its ghosts on another (as ParallelMdbc.* on CPU ranks).
    // The skip is here, not only in the helper (whose GTEST_SKIP leaves the helper alone): the serial runs
    // below need a device too.
    std::string why;
    if (!everyRankHasAGpu(why))
        GTEST_SKIP() << "no usable CUDA device: " << why;
    const Communicator comm;
    const auto dir = sph::test::sourceDir() / "tests" / "data" / "damBreak3DMdbc";
    const SeededCase<3> c = seedCaseInMemory<3>(dir);
    ASSERT_EQ(c.settings.params.boundary, BoundaryType::mdbc);
    const SlabBounds b = mdbcWallCuts(comm.size());
    expectDecomposedCudaMatchesSerialCuda<3>(dir, c.settings.integrator, b, 100, "cuda mDBC 3D");
    // How the difference grows: after 1 and 10 steps (printed, and held to the same bounds)
    for (long steps : {1L, 10L})
        expectDecomposedCudaMatchesSerialCuda<3>(dir, c.settings.integrator, b, steps, "cuda mDBC 3D, early");
    // No room for the halo at setState: every rank's first refresh after a migration grows its arrays, and
    // the force kernel must write its rates into the grown ones. Until session 22 it wrote them through
    // pointers taken before the refresh, into freed memory that the grown arrays (wall velocities among
    // them) reused: the difference this test used to show (bench/NOTES.md).
    setenv("SPHFOAM_HALO_ROOM", "0", 1);
    expectDecomposedCudaMatchesSerialCuda<3>(dir, c.settings.integrator, b, 40, "cuda mDBC 3D, arrays grown");
    unsetenv("SPHFOAM_HALO_ROOM");
    // A halo 0.3 m wider than the exchange needs: if this agrees where the committed width does not, the
    // CUDA ranks' mDBC needs fluid beyond the interaction radius plus the largest ghost offset.
    setenv("SPHFOAM_TEST_HALO_EXTRA", "0.3", 1);
    expectDecomposedCudaMatchesSerialCuda<3>(dir, c.settings.integrator, b, 10, "cuda mDBC 3D, halo + 0.3 m");
    unsetenv("SPHFOAM_TEST_HALO_EXTRA");
    // The noise floor: the serial engine against itself with another summation order (32 lanes per
    // particle instead of the default), printed beside the decomposed run's agreement.
    if (comm.rank() == 0) {
        const ParticleSet<3> serial = runSerial(c, c.settings, 100, EngineChoice::cuda);
        setenv("SPHFOAM_TPP", "32", 1);
        const ParticleSet<3> lanes32 = runSerial(c, c.settings, 100, EngineChoice::cuda);
        unsetenv("SPHFOAM_TPP");
        const Agreement g = compare(lanes32, serial, c.meta.dx);
        std::cout << "[ cuda mDBC 3D ] serial, 32 lanes against the default: RMS |dx| / dx = " << g.rmsOverDx
                  << ", max |dx| / dx = " << g.maxOverDx << " (id " << serial.id[g.worst] << ")\n";
    }
}

// The same without a Verlet skin: every evaluation then makes a new halo (no values-only refreshes between
// full ones), which tells whether a difference of MdbcMatchesSerialCuda comes from those refreshes.
TEST(ParallelCuda, MdbcWithoutSkinMatchesSerialCuda) {
    const Communicator comm;
    const auto dir = sph::test::sourceDir() / "tests" / "data" / "damBreak3DMdbc";
    const SeededCase<3> c = seedCaseInMemory<3>(dir);
    expectDecomposedCudaMatchesSerialCuda<3>(dir, c.settings.integrator, mdbcWallCuts(comm.size()), 100,
                                             "cuda mDBC 3D, no skin", 0.0);
}

// SPHFOAM_HALO_OVERLAP=1 (CudaHaloOverlap.cu): the interior entries' forces run while the host exchanges the
// halo values, the edge entries' after. The same decomposed run with and without the overlap must give the
// same bits, since each entry's sum is the same; a wrong interior/edge split (an interior particle with a
// halo neighbour) reads a stale halo and shows as a difference.
template <int D>
void expectOverlappedHaloEqualsSynchronousHalo(const std::filesystem::path& caseDir,
                                               IntegratorType integrator, SlabBounds bounds, long steps,
                                               const char* name) {
    std::string why;
    if (!everyRankHasAGpu(why))
        GTEST_SKIP() << "no usable CUDA device: " << why;
    const Communicator comm;
    SeededCase<D> c = seedCaseInMemory<D>(caseDir);
    c.settings.integrator = integrator;
    ASSERT_GT(c.settings.verletSkin, 0) << "the overlap needs a skin (values-only refreshes)";
    setenv("SPHFOAM_HALO_OVERLAP", "0", 1);
    const DecomposedRun<D> sync = runDecomposed(c, c.settings, bounds, steps, 20, 0, EngineChoice::cuda);
    const std::size_t before = cudaOverlappedHaloEvaluations();
    setenv("SPHFOAM_HALO_OVERLAP", "1", 1);
    const DecomposedRun<D> overlap = runDecomposed(c, c.settings, bounds, steps, 20, 0, EngineChoice::cuda);
    unsetenv("SPHFOAM_HALO_OVERLAP");
    const long long overlapped = comm.sum((long long)(cudaOverlappedHaloEvaluations() - before));
    ASSERT_FALSE(sync.fault);
    ASSERT_FALSE(overlap.fault);
    if (comm.rank() != 0)
        return;
    std::cout << "[ " << name << " ] " << comm.size() << " CUDA ranks, " << steps << " steps: " << overlapped
              << " overlapped evaluations (all ranks)\n";
    EXPECT_GT(overlapped, 0) << "the overlap never ran: the test compared the synchronous path with itself";
    ASSERT_EQ(sync.all.size(), overlap.all.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < sync.all.size(); ++i) {
        bool same = sync.all.id[i] == overlap.all.id[i] && sync.all.rho[i] == overlap.all.rho[i];
        for (int k = 0; k < D; ++k)
            same = same && sync.all.x[k][i] == overlap.all.x[k][i] && sync.all.v[k][i] == overlap.all.v[k][i];
        differ += same ? 0 : 1;
    }
    EXPECT_EQ(differ, 0u) << "particles whose state differs with the overlap, of " << sync.all.size();
}

TEST(ParallelCuda, OverlappedHaloEqualsTheSynchronousHalo2D) {
    const Communicator comm;
    expectOverlappedHaloEqualsSynchronousHalo<2>(mpiCaseDir(), IntegratorType::predictorCorrector,
                                                 columnCuts(comm.size()), 300,
                                                 "overlap 2D predictorCorrector");
}

TEST(ParallelCuda, OverlappedHaloEqualsTheSynchronousHaloDbcLeapfrog) {
    const DamBreak2DCut d;
    expectOverlappedHaloEqualsSynchronousHalo<2>(d.dir, IntegratorType::leapfrog, d.bounds, 300,
                                                 "overlap DBC damBreak2D leapfrog");
}

TEST(ParallelCuda, OverlappedHaloEqualsTheSynchronousHalo3D) {
    const Communicator comm;
    const auto dir = sph::test::sourceDir() / "tests" / "data" / "damBreak3DSmall";
    const SeededCase<3> c = seedCaseInMemory<3>(dir);
    expectOverlappedHaloEqualsSynchronousHalo<3>(
        dir, c.settings.integrator, slabsOverTheXExtent(comm.size(), c.particles, false), 100, "overlap 3D");
}

} // namespace
} // namespace sph::test
