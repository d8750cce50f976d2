// mDBC (English et al. 2022) walls on 2 or 3 CPU ranks against the serial CPU engine. A boundary particle's
// density comes from the fluid around its ghost node, up to a few dx into the fluid: the halo is widened by
// the largest ghost offset, every rank sets its own boundary particles' densities, and the halo copies get
// them (refreshAgain) before the rates. The ghost sums run over the fluid in id order, as in the serial run,
// so the result is the serial one bit for bit. The cuts lie near the walls, where a ghost's fluid is on the
// other rank: a halo too thin, or halo copies with stale densities, change the bits at once.
#include "ParallelTestSupport.hpp"
#include <gtest/gtest.h>

namespace sph::test {
namespace {

TEST(ParallelMdbc, ThreeDimensionsBitIdenticalToSerial) {
    const Communicator comm;
    const auto dir = std::filesystem::path(SPHFOAM_SOURCE_DIR) / "tests" / "data" / "damBreak3DMdbc";
    const SeededCase<3> c = seedCaseInMemory<3>(dir);
    ASSERT_EQ(c.settings.params.boundary, BoundaryType::mdbc);
    ASSERT_TRUE(c.settings.ghosts);
    const double reach = maxGhostOffset(*c.settings.ghosts, c.particles);
    EXPECT_GT(reach, c.meta.dx); // the outer layers' ghosts lie several dx into the fluid
    // Slabs along x. The column is x in [1.98, 3.22] against the tank wall (boundary particles to x = 3.30):
    // a cut 0.05 m inside the wall puts the wall on one rank and the fluid at its ghosts on the other; with
    // 3 ranks a second cut crosses the column.
    SlabBounds b;
    b.axis = 0;
    if (comm.size() >= 3)
        b.cuts.push_back(2.61);
    b.cuts.push_back(3.17);
    while (int(b.cuts.size()) < comm.size() - 1)
        b.cuts.push_back(3.40 + 0.1 * double(b.cuts.size())); // ranks beyond 3 get empty slabs
    b.cutIds.assign(b.cuts.size(), SlabBounds::kWholePlane);
    constexpr long kSteps = 40;
    const DecomposedRun<3> run = runDecomposed(c, c.settings, b, kSteps, 10);
    ASSERT_FALSE(run.fault);
    if (comm.rank() != 0)
        return;
    for (const auto& p : run.problems)
        ADD_FAILURE() << p;
    const ParticleSet<3> serial = runSerial(c, c.settings, kSteps);
    ASSERT_EQ(run.all.size(), serial.size());
    const auto d = compareBitwise(run.all, serial);
    std::cout << "[ mdbc 3D ] " << comm.size() << " ranks, " << kSteps << " steps, " << serial.size()
              << " particles (largest ghost offset " << reach << " m): " << d.differing
              << " differ from the serial run (max |dx| = " << d.maxDx << " m)\n";
    EXPECT_EQ(d.differing, 0u);
    EXPECT_EQ(d.maxDx, 0.0);
    // the wall densities travel too: compareBitwise covers rho of every particle, boundary ones included
}

} // namespace
} // namespace sph::test
