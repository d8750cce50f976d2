// The domain decomposition on 2 or 3 CPU ranks (whatever mpirun -np gives) against the serial CPU engine.
#include "ParallelTestSupport.hpp"
#include "neighbours/NeighbourList.hpp"
#include <gtest/gtest.h>
#include <limits>
#include <map>

namespace sph::test {
namespace {

constexpr long kSteps = 500;

struct Runs {
    ParticleSet<2> serial;
    DecomposedRun<2> parallel;
};

// One serial and one decomposed run per integrator, shared by the tests below (each is seconds of work).
const Runs& runsFor(IntegratorType integrator) {
    static std::map<IntegratorType, Runs> cache;
    auto it = cache.find(integrator);
    if (it != cache.end())
        return it->second;
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    c.settings.integrator = integrator;
    Runs r;
    if (comm.rank() == 0)
        r.serial = runSerial(c, c.settings, kSteps);
    r.parallel = runDecomposed(c, c.settings, columnCuts(comm.size()), kSteps, 20);
    return cache.emplace(integrator, std::move(r)).first->second;
}

void expectMatchesSerial(IntegratorType integrator, const char* name) {
    const Communicator comm;
    const Runs& r = runsFor(integrator);
    ASSERT_FALSE(r.parallel.fault);
    if (comm.rank() != 0)
        return;
    ASSERT_EQ(r.parallel.all.size(), r.serial.size());
    const auto d = compareBitwise(r.parallel.all, r.serial);
    std::cout << "[ " << name << " ] " << comm.size() << " ranks, " << kSteps << " steps, " << r.serial.size()
              << " particles: " << d.differing << " differ from the serial run (max |dx| = " << d.maxDx
              << " m), " << r.parallel.migrated << " migrated in " << r.parallel.migrations
              << " migrations\n";
    // The neighbour sums run in the serial order and the step is the serial one: bit-identical, not close.
    EXPECT_EQ(d.differing, 0u);
    EXPECT_EQ(d.maxDx, 0.0);
}

TEST(ParallelRun, PredictorCorrector500StepsBitIdenticalToSerial) {
    expectMatchesSerial(IntegratorType::predictorCorrector, "predictorCorrector");
}

TEST(ParallelRun, Leapfrog500StepsBitIdenticalToSerial) {
    // leapfrog carries its last rates from step to step: they migrate with the particles
    expectMatchesSerial(IntegratorType::leapfrog, "leapfrog");
}

TEST(ParallelRun, LeapfrogWithAnEmptyRankBitIdenticalToSerial) {
    // Slabs along y, the last one above everything (the tank walls end at y = 12 m): that rank owns no
    // particle, yet must make the same collective calls as the others at every step (rates, step, fault).
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    c.settings.integrator = IntegratorType::leapfrog;
    SlabBounds b = equalWidthSlabs(comm.size() - 1, 1, -1, 13);
    b.cuts.push_back(20);
    b.cutIds.push_back(SlabBounds::kWholePlane);
    constexpr long steps = 200;
    const DecomposedRun<2> run = runDecomposed(c, c.settings, b, steps, 20);
    ASSERT_FALSE(run.fault);
    EXPECT_EQ(comm.max(comm.rank() == comm.size() - 1 ? double(run.owned.size()) : 0.0), 0.0);
    if (comm.rank() != 0)
        return;
    const ParticleSet<2> serial = runSerial(c, c.settings, steps);
    ASSERT_EQ(run.all.size(), serial.size());
    const auto d = compareBitwise(run.all, serial);
    std::cout << "[ leapfrog, empty rank ] " << comm.size() << " ranks along y, " << steps
              << " steps: " << d.differing << " particles differ from the serial run\n";
    EXPECT_EQ(d.differing, 0u);
}

// The carried stable step is the min over the ranks that hold rates: a rank without (one that read no state
// file, or owns no particle) has the default 0, which must not win, or the next step is 0 s.
TEST(ParallelCarried, StableStepIsTheMinOverRanksHoldingRates) {
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    ParticleSet<2> ps;
    CarriedState<2> carried;
    if (comm.rank() == 0) { // as sphFoam -parallel restarts: rank 0 read the whole state file
        ps = c.particles;
        carried.resize(ps.size());
        carried.stableDeltaT = 2.5e-3;
    }
    SlabBounds b = equalWidthSlabs(comm.size() - 1, 1, -1, 13); // the last rank gets no particle
    b.cuts.push_back(20);
    b.cutIds.push_back(SlabBounds::kWholePlane);
    DomainExchange<2> ex(comm, b, interactionRadius(c.settings.params));
    ex.migrate(ps, &carried);
    EXPECT_EQ(carried.stableDeltaT, 2.5e-3) << "after migrate, rank " << comm.rank();
    if (comm.rank() == comm.size() - 1) {
        EXPECT_TRUE(carried.empty());
        carried = CarriedState<2>(); // as the engine of an empty rank may export: nothing, stableDeltaT 0
    } else if (comm.rank() == 0) {
        carried.stableDeltaT = 1.5e-3;
    }
    CarriedState<2> all;
    ex.gather(ps, &carried, &all);
    if (comm.rank() == 0) {
        EXPECT_EQ(all.size(), c.particles.size());
        EXPECT_EQ(all.stableDeltaT, 1.5e-3);
    }
}

TEST(ParallelRun, MigrationNeitherLosesNorDuplicatesParticles) {
    const Communicator comm;
    const Runs& r = runsFor(IntegratorType::predictorCorrector);
    for (const auto& p : r.parallel.problems)
        ADD_FAILURE() << p;
    // the test is only worth something if particles did cross the bounds
    EXPECT_GT(r.parallel.migrated, 20);
    EXPECT_GE(r.parallel.migrations, int(kSteps / 20) - 1);
}

struct IdPair {
    std::int64_t i, j;
};

// (id_i, id_j) of every neighbour j of the first `owned` particles, in list order.
template <int D>
std::vector<IdPair> neighbourPairs(const ParticleSet<D>& ps, std::size_t owned, const EngineSettings<D>& s,
                                   bool idOrder) {
    NeighbourList<D> nl;
    if (idOrder)
        nl.setOrderKey(ps.id.data());
    std::array<const double*, D> x;
    for (int k = 0; k < D; ++k)
        x[k] = ps.x[k].data();
    nl.buildCellList(x, ps.size(), interactionRadius(s.params), s.meta.domainMin.data(),
                     s.meta.domainMax.data());
    std::vector<IdPair> out;
    for (std::size_t i = 0; i < owned; ++i)
        for (const std::uint32_t* j = nl.begin(i); j != nl.end(i); ++j)
            out.push_back({ps.id[i], ps.id[*j]});
    return out;
}

// Each rank's owned particles, with the halo refresh() gives them, have exactly the serial neighbour lists
// (same ids, same order), at the start and after 200 steps of collapse (particles off their slabs by then).
void expectSerialNeighbourLists(long steps) {
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    const DecomposedRun<2> run = runDecomposed(c, c.settings, columnCuts(comm.size()), steps, 20);
    DomainExchange<2> ex(comm, run.bounds, interactionRadius(c.settings.params));
    ParticleSet<2> local = run.owned;
    ex.setOwned(local.size());
    ex.refresh(local);
    const auto mine = neighbourPairs(local, ex.owned(), c.settings, true);
    const long long haloTotal = comm.sum((long long)ex.haloSize());
    std::vector<IdPair> gathered = comm.gatherToRoot(mine);
    if (comm.rank() != 0)
        return;
    std::stable_sort(gathered.begin(), gathered.end(),
                     [](const IdPair& a, const IdPair& b) { return a.i < b.i; });
    const auto serial = neighbourPairs(run.all, run.all.size(), c.settings, false); // index order = id order
    ASSERT_EQ(gathered.size(), serial.size());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < serial.size(); ++k)
        differing += gathered[k].i != serial[k].i || gathered[k].j != serial[k].j;
    std::cout << "[ neighbours ] after " << steps << " steps: " << serial.size() << " pairs, " << differing
              << " differ; " << haloTotal << " halo copies on " << comm.size() << " ranks\n";
    EXPECT_EQ(differing, 0u);
    EXPECT_GT(haloTotal, 0);
}

TEST(ParallelHalo, NeighbourListsEqualSerialAtStart) {
    expectSerialNeighbourLists(0);
}
TEST(ParallelHalo, NeighbourListsEqualSerialAfter200Steps) {
    expectSerialNeighbourLists(200);
}

// The CUDA engine's halo behind a skin (CudaEngineDecomposed.cu): bands widened by a margin hold at least
// the particles of the plain bands, and exchangeAgain brings the same particles, in the same order, with
// their owners' new values; a candidate set of another size is refused.
TEST(ParallelHalo, ExchangeAgainBringsTheSameParticlesWithNewValues) {
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    const DecomposedRun<2> run = runDecomposed(c, c.settings, columnCuts(comm.size()), 100, 20);
    const double radius = interactionRadius(c.settings.params);
    DomainExchange<2> ex(comm, run.bounds, radius);
    ParticleSet<2> owned = run.owned;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : owned.x[0]) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    ex.bands(lo, hi, 0.0);
    const long long plain = comm.sum((long long)ex.exchange(owned).size());
    ex.bands(lo, hi, 0.5 * radius);
    const ParticleSet<2> first = ex.exchange(owned);
    const long long wide = comm.sum((long long)first.size());
    EXPECT_GT(plain, 0);
    EXPECT_GT(wide, plain); // the margin is more than a particle spacing
    // new values that say whose they are: x moved by 1e-4 m, rho by 1e-6 id
    ParticleSet<2> moved = owned;
    for (std::size_t i = 0; i < moved.size(); ++i) {
        moved.x[0][i] += 1e-4;
        moved.rho[i] += 1e-6 * double(moved.id[i]);
    }
    const ParticleSet<2> again = ex.exchangeAgain(moved);
    ASSERT_EQ(again.size(), first.size());
    std::size_t wrong = 0;
    for (std::size_t h = 0; h < again.size(); ++h)
        wrong += again.id[h] != first.id[h] || again.x[0][h] != first.x[0][h] + 1e-4 ||
                 again.rho[h] != first.rho[h] + 1e-6 * double(first.id[h]) || again.x[1][h] != first.x[1][h];
    EXPECT_EQ(wrong, 0u);
    ParticleSet<2> fewer = owned;
    fewer.resize(owned.size() > 0 ? owned.size() - 1 : 1);
    // every rank throws before communicating (the count is checked first): no rank is left waiting
    EXPECT_THROW(ex.exchangeAgain(fewer), Error);
    if (comm.rank() == 0)
        std::cout << "[ halo again ] " << comm.size() << " ranks: " << plain << " halo copies, " << wide
                  << " with a margin of radius/2, all brought again with their new values\n";
}

// The step loop's combined vote (a fault, a re-sort): each bit is set where any rank set it, and only there.
TEST(ParallelHalo, AnyRankEachVotesEveryBitApart) {
    const Communicator comm;
    const SlabBounds bounds = equalWidthSlabs(comm.size(), 0, 0.0, 1.0);
    DomainExchange<2> ex(comm, bounds, 0.1);
    const int n = HaloExchange<2>::kAnyRankBits;
    const unsigned mine = 1u << (comm.rank() % n); // each rank its own bit
    unsigned expected = 0;
    for (int r = 0; r < comm.size(); ++r)
        expected |= 1u << (r % n);
    EXPECT_EQ(ex.anyRankEach(mine), expected);
    EXPECT_EQ(ex.anyRankEach(0u), 0u);
    const unsigned last = comm.rank() == comm.size() - 1 ? 1u << (n - 1) : 0u; // one rank, the top bit
    EXPECT_EQ(ex.anyRankEach(last), 1u << (n - 1));
}

TEST(ParallelBalanced, MovesBoundsAndKeepsFluidCountsWithin10Percent) {
    const Communicator comm;
    SeededCase<2> c = seedCaseInMemory<2>(mpiCaseDir());
    // simple slabs of the domain leave all the fluid (x < 8.25 m of [-1, 33] m) on rank 0
    const SlabBounds simple = equalWidthSlabs(comm.size(), 0, c.meta.domainMin[0], c.meta.domainMax[0]);
    ParticleSet<2> ps;
    if (comm.rank() == 0)
        ps = c.particles;
    DomainExchange<2> ex(comm, simple, interactionRadius(c.settings.params));
    ex.migrate(ps);
    const double before = countImbalance(comm.allgather((long long)ps.countKind(ParticleKind::fluid)));
    ex.setBounds(balancedBounds(comm, 0, ps));
    ex.migrate(ps);
    const auto fluid = comm.allgather((long long)ps.countKind(ParticleKind::fluid));
    const double after = countImbalance(fluid);
    EXPECT_NE(ex.bounds().cuts, simple.cuts);
    EXPECT_NEAR(before, comm.size() - 1.0, 1e-12);
    // lattice planes of 16 particles are split by id: the counts are equal to one particle
    long long lo = fluid[0], hi = fluid[0];
    for (long long f : fluid) {
        lo = std::min(lo, f);
        hi = std::max(hi, f);
    }
    EXPECT_LE(hi - lo, 1);
    EXPECT_LE(after, 0.10);
    // During the collapse: bounds moved every 100 steps, counts within 10 % after each move.
    const DecomposedRun<2> run = runDecomposed(c, c.settings, balancedBounds(comm, 0, ps), 400, 20, 100);
    ASSERT_FALSE(run.fault);
    EXPECT_EQ(run.imbalanceAfterRebalance.size(), 4u);
    EXPECT_GE(run.boundMoves, 3);
    double worst = 0;
    for (double i : run.imbalanceAfterRebalance)
        worst = std::max(worst, i);
    EXPECT_LE(worst, 0.10);
    for (const auto& p : run.problems)
        ADD_FAILURE() << p;
    if (comm.rank() == 0)
        std::cout << "[ balanced ] " << comm.size() << " ranks: imbalance " << 100 * before
                  << " % (simple) -> " << 100 * after << " % (balanced); during 400 steps at most "
                  << 100 * worst << " % after " << run.boundMoves << " moves of the bounds\n";
}

} // namespace
} // namespace sph::test
