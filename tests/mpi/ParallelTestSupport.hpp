#pragma once
// Shared pieces of the MPI tests: the small 2D case, a decomposed run with the checks made at every
// migration, and the comparison with a serial run.
#include "../common/SourceDir.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "parallel/DomainExchange.hpp"
#include "parallel/ParallelSupport.hpp"
#include "physics/NeighbourContribution.hpp"
#include "run/CaseSetup.hpp"
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace sph::test {

inline std::filesystem::path mpiCaseDir() {
    return sph::test::sourceDir() / "tests" / "data" / "damBreak2DParallel";
}

// Bounds inside the fluid column (x in [0.25, 8.25] m), off the particle lattice, so that the column is cut
// and particles cross the bounds as it collapses.
inline SlabBounds columnCuts(int ranks) {
    SlabBounds b = equalWidthSlabs(ranks, 0, 0.25, 8.25);
    for (double& c : b.cuts)
        c += 0.1;
    return b;
}

// Equal-width slabs along x over the x extent of ps's particles (of its fluid only when fluidOnly).
template <int D> SlabBounds slabsOverTheXExtent(int ranks, const ParticleSet<D>& ps, bool fluidOnly) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (!fluidOnly || ps.kind[i] == ParticleKind::fluid) {
            lo = std::min(lo, ps.x[0][i]);
            hi = std::max(hi, ps.x[0][i]);
        }
    return equalWidthSlabs(ranks, 0, lo, hi);
}

// tests/data/damBreak3DMdbc cut along x near its walls: the column is x in [1.98, 3.22] against the tank wall
// (boundary particles to x = 3.30). A cut 0.05 m inside the wall puts the wall on one rank and the fluid at
// its ghosts on the other; with 3 ranks a second cut crosses the column; ranks beyond 3 get empty slabs.
inline SlabBounds mdbcWallCuts(int ranks) {
    SlabBounds b;
    b.axis = 0;
    if (ranks >= 3)
        b.cuts.push_back(2.61);
    b.cuts.push_back(3.17);
    while (int(b.cuts.size()) < ranks - 1)
        b.cuts.push_back(3.40 + 0.1 * double(b.cuts.size()));
    b.cutIds.assign(b.cuts.size(), SlabBounds::kWholePlane);
    return b;
}

template <int D> struct DecomposedRun {
    ParticleSet<D> all;     // rank 0: every particle at the end, sorted by id
    ParticleSet<D> owned;   // this rank's particles at the end
    SlabBounds bounds;      // at the end
    double haloWidth = 0;   // m, the exchange's: the interaction radius plus mDBC's largest ghost offset
    long long migrated = 0; // particles that changed rank, all migrations together
    int migrations = 0;
    std::vector<std::string> problems; // rank 0: a lost or duplicated particle, after which migration
    std::vector<double> imbalanceAfterRebalance; // fluid count imbalance after each move of the bounds
    int boundMoves = 0;                          // rebalances that changed the bounds
    bool fault = false;
};

// The ids of every rank's particles must be exactly 0..n-1, each once (checked on rank 0).
template <int D>
void checkIdSet(const Communicator& comm, const DomainExchange<D>& ex, const ParticleSet<D>& owned,
                std::size_t n, const std::string& when, std::vector<std::string>& problems) {
    const ParticleSet<D> all = ex.gather(owned);
    if (comm.rank() != 0)
        return;
    if (all.size() != n)
        problems.push_back(when + ": " + std::to_string(all.size()) + " particles, not " + std::to_string(n));
    for (std::size_t i = 0; i < all.size(); ++i)
        if (all.id[i] != std::int64_t(i)) {
            problems.push_back(when + ": id " + std::to_string(i) + " missing or duplicated");
            break;
        }
}

// Distributes the case's particles (all on rank 0 at first, as sphFoam reads them) over the bounds, then
// advances `steps` steps in chunks of `chunk`, migrating after each chunk and, every rebalanceEvery steps
// (0: never), moving the bounds to equal fluid counts first.
// engine: cpu, or cuda (one GPU per rank; the caller makes sure every rank has one).
template <int D>
DecomposedRun<D> runDecomposed(const SeededCase<D>& c, const EngineSettings<D>& s, const SlabBounds& bounds,
                               long steps, long chunk, long rebalanceEvery = 0,
                               EngineChoice engineChoice = EngineChoice::cpu) {
    const Communicator comm;
    DecomposedRun<D> out;
    ParticleSet<D> ps;
    if (comm.rank() == 0)
        ps = c.particles;
    const std::size_t n = c.particles.size();
    // as sphFoam -parallel: mDBC widens the halo by the largest ghost offset (shareBoundaryGhosts)
    const double ghostReach = s.ghosts ? maxGhostOffset(*s.ghosts, c.particles) : 0.0;
    // SPHFOAM_TEST_HALO_EXTRA (m, a diagnostic): a wider halo than needed, which must change nothing
    const char* extra = std::getenv("SPHFOAM_TEST_HALO_EXTRA");
    out.haloWidth = interactionRadius(s.params) + ghostReach + (extra ? std::atof(extra) : 0.0);
    DomainExchange<D> ex(comm, bounds, out.haloWidth);
    out.migrated += comm.sum((long long)ex.migrate(ps));
    checkIdSet(comm, ex, ps, n, "initial distribution", out.problems);
    std::string note;
    const auto enginePtr = makeEngine<D>(engineChoice, s, note);
    Engine<D>& engine = *enginePtr;
    engine.setHaloExchange(&ex);
    TimeState ts;
    ts.deltaT = s.deltaT;
    engine.setState(ps, ts);
    long done = 0;
    while (done < steps) {
        const AdvanceResult r = engine.advance(1e9, std::min(chunk, steps - done));
        done += r.steps;
        if (r.fault || r.steps == 0) {
            out.fault = true;
            break;
        }
        engine.getState(ps, ts);
        ps.resize(ex.owned());
        CarriedState<D> carried = engine.exportCarried();
        if (!carried.empty())
            carried.resize(ex.owned());
        if (rebalanceEvery > 0 && done % rebalanceEvery == 0) {
            const SlabBounds before = ex.bounds();
            ex.setBounds(balancedBounds(comm, ex.bounds().axis, ps));
            out.boundMoves += (before.cuts != ex.bounds().cuts || before.cutIds != ex.bounds().cutIds);
        }
        const long long moved = comm.sum((long long)ex.migrate(ps, &carried));
        out.migrated += moved;
        ++out.migrations;
        if (rebalanceEvery > 0 && done % rebalanceEvery == 0)
            out.imbalanceAfterRebalance.push_back(
                countImbalance(comm.allgather((long long)ps.countKind(ParticleKind::fluid))));
        checkIdSet(comm, ex, ps, n, "after the migration at step " + std::to_string(done), out.problems);
        engine.setState(ps, ts);
        engine.importCarried(carried);
    }
    engine.getState(ps, ts);
    ps.resize(ex.owned());
    out.all = ex.gather(ps);
    out.owned = ps;
    out.bounds = ex.bounds();
    return out;
}

template <int D>
ParticleSet<D> runSerial(const SeededCase<D>& c, const EngineSettings<D>& s, long steps,
                         EngineChoice engineChoice = EngineChoice::cpu) {
    std::string note;
    const auto enginePtr = makeEngine<D>(engineChoice, s, note);
    Engine<D>& engine = *enginePtr;
    TimeState ts;
    ts.deltaT = s.deltaT;
    engine.setState(c.particles, ts);
    engine.advance(1e9, steps);
    ParticleSet<D> ps;
    engine.getState(ps, ts);
    return ps;
}

// Fields of particle i that differ bit for bit, and the largest position difference.
template <int D> struct Difference {
    std::size_t differing = 0;
    double maxDx = 0;
};
template <int D> Difference<D> compareBitwise(const ParticleSet<D>& a, const ParticleSet<D>& b) {
    Difference<D> d;
    auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        bool eq = a.id[i] == b.id[i] && same(a.rho[i], b.rho[i]) && same(a.e[i], b.e[i]);
        for (int k = 0; k < D; ++k) {
            eq = eq && same(a.x[k][i], b.x[k][i]) && same(a.v[k][i], b.v[k][i]);
            d.maxDx = std::max(d.maxDx, std::abs(a.x[k][i] - b.x[k][i]));
        }
        d.differing += !eq;
    }
    return d;
}

} // namespace sph::test
