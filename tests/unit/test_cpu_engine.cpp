// The CPU reference engine: conservation of momentum and mass for an isolated fluid blob, energy bookkeeping,
// determinism (run to run, across OpenMP thread counts, cell list against all pairs), landing on the target
// time, the state capture of the write path, the float-state diagnostic.
#include "../common/CaseFixture.hpp"
#include "../common/ThreadCount.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "test_blob_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <omp.h>
#include <random>
#include <string>

using namespace sph;
using sph::test::ThreadCount;
using namespace sph::blob_test;

namespace {

std::string sci(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

template <int D> bool bitIdentical(const ParticleSet<D>& a, const ParticleSet<D>& b, std::string& what) {
    auto same = [](const auto& u, const auto& w) {
        return u.size() == w.size() && std::memcmp(u.data(), w.data(), u.size() * sizeof(u[0])) == 0;
    };
    for (int k = 0; k < D; ++k) {
        if (!same(a.x[k], b.x[k]))
            return what = "x" + std::to_string(k), false;
        if (!same(a.v[k], b.v[k]))
            return what = "v" + std::to_string(k), false;
    }
    if (!same(a.rho, b.rho))
        return what = "rho", false;
    if (!same(a.e, b.e))
        return what = "e", false;
    if (!same(a.m, b.m))
        return what = "m", false;
    if (!same(a.kind, b.kind))
        return what = "kind", false;
    if (!same(a.id, b.id))
        return what = "id", false;
    return true;
}

template <int D> void checkMomentum(IntegratorType integrator, int n) {
    const ThreadCount one(1);
    const double dx = 0.05;
    const auto ps0 = blob<D>(n, dx, 0.5, 17 + D);
    CpuEngine<D> eng(blobSettings<D>(n, dx, integrator));
    eng.setState(ps0, TimeState{});
    const Diagnostics d0 = eng.diagnostics();
    const double scale0 = sumMassSpeed(ps0);
    ASSERT_GT(std::abs(d0.momentum[0]), 0.1 * scale0); // the drift makes the momentum non-trivial

    const AdvanceResult res = eng.advance(1e9, 50);
    ASSERT_FALSE(res.fault) << res.faultMessage;
    ASSERT_EQ(res.steps, 50);
    ParticleSet<D> ps;
    TimeState ts;
    eng.getState(ps, ts);
    const Diagnostics d1 = eng.diagnostics();
    const double scale = std::max(scale0, sumMassSpeed(ps));
    double moved = 0, maxRhoDev = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        for (int a = 0; a < D; ++a)
            moved = std::max(moved, std::abs(ps.v[a][i] - ps0.v[a][i]));
        maxRhoDev = std::max(maxRhoDev, std::abs(ps.rho[i] - ps0.rho[i]));
    }
    // the run must have done something for the conservation to mean anything
    EXPECT_GT(moved, 1e-3);
    EXPECT_GT(maxRhoDev, 1e-2);
    double drift = 0;
    for (int a = 0; a < D; ++a)
        drift = std::max(drift, std::abs(d1.momentum[a] - d0.momentum[a]) / scale);
    ::testing::Test::RecordProperty("relativeMomentumDrift", sci(drift));
    ::testing::Test::RecordProperty("maxVelocityChange", sci(moved));
    for (int a = 0; a < D; ++a)
        EXPECT_NEAR(d1.momentum[a], d0.momentum[a], 1e-12 * scale)
            << "axis " << a << ", after " << ts.time << " s (relative drift "
            << std::abs(d1.momentum[a] - d0.momentum[a]) / scale << ")";
    // mass is carried, never changed
    EXPECT_EQ(d1.fluidMass, d0.fluidMass);
    EXPECT_EQ(ps.countKind(ParticleKind::fluid), ps0.size());
}

// The state of eng after `steps` steps from ps0.
template <int D> ParticleSet<D> stateAfter(CpuEngine<D>& eng, const ParticleSet<D>& ps0, long steps) {
    eng.setState(ps0, TimeState{});
    EXPECT_FALSE(eng.advance(1e9, steps).fault);
    ParticleSet<D> ps;
    TimeState ts;
    eng.getState(ps, ts);
    return ps;
}

} // namespace

TEST(CpuEngine, IsolatedBlobConservesMomentumPredictorCorrector2D) {
    checkMomentum<2>(IntegratorType::predictorCorrector, 20);
}
TEST(CpuEngine, IsolatedBlobConservesMomentumLeapfrog2D) {
    checkMomentum<2>(IntegratorType::leapfrog, 20);
}
TEST(CpuEngine, IsolatedBlobConservesMomentumPredictorCorrector3D) {
    checkMomentum<3>(IntegratorType::predictorCorrector, 6);
}
TEST(CpuEngine, IsolatedBlobConservesMomentumLeapfrog3D) {
    checkMomentum<3>(IntegratorType::leapfrog, 6);
}

// Without XSPH the semi-discrete equations conserve E = sum m (v^2/2 + e) exactly (the energy equation is the
// work of the pair forces); the time integration leaves a drift of order dt^2. Bound it against the kinetic
// energy exchanged.
TEST(CpuEngine, IsolatedBlobEnergyBookkeeping) {
    const ThreadCount one(1);
    for (auto integ : {IntegratorType::predictorCorrector, IntegratorType::leapfrog}) {
        const int n = 20;
        const double dx = 0.05;
        const auto ps0 = blob<2>(n, dx, 0.5, 3);
        CpuEngine<2> eng(blobSettings<2>(n, dx, integ, 0.0));
        eng.setState(ps0, TimeState{});
        const Diagnostics d0 = eng.diagnostics();
        ASSERT_FALSE(eng.advance(1e9, 50).fault);
        const Diagnostics d1 = eng.diagnostics();
        const double e0 = d0.kineticEnergy + d0.internalEnergy, e1 = d1.kineticEnergy + d1.internalEnergy;
        const double exchanged = std::abs(d1.internalEnergy - d0.internalEnergy);
        RecordProperty("energyDriftOverExchanged" + std::to_string(int(integ)),
                       sci(std::abs(e1 - e0) / exchanged));
        RecordProperty("exchangedOverKinetic" + std::to_string(int(integ)),
                       sci(exchanged / d0.kineticEnergy));
        EXPECT_GT(exchanged, 1e-6 * d0.kineticEnergy); // work was done
        EXPECT_LT(std::abs(e1 - e0), 1e-2 * exchanged + 1e-9 * d0.kineticEnergy)
            << "integrator " << int(integ) << ": E0 = " << e0 << " E1 = " << e1 << " exchanged " << exchanged;
    }
}

// Two runs of the seeded dam break from the same state are bit-identical, also when the thread count differs.
TEST(CpuEngine, DeterministicAcrossRunsAndThreadCounts) {
    const auto c = seedCaseInMemory<2>(test::sourceDir() / "cases" / "damBreakObstacle");
    const ThreadCount restore(omp_get_max_threads());
    auto run = [&](int threads, IntegratorType integ) {
        omp_set_num_threads(threads);
        auto s = c.settings;
        s.integrator = integ;
        CpuEngine<2> eng(s);
        eng.setState(c.particles, TimeState{});
        AdvanceResult res = eng.advance(1e9, 10);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        EXPECT_EQ(res.steps, 10);
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        return std::make_pair(ps, ts);
    };
    for (auto integ : {IntegratorType::predictorCorrector, IntegratorType::leapfrog}) {
        SCOPED_TRACE("integrator " + std::to_string(int(integ)));
        const auto a = run(2, integ), b = run(2, integ), one = run(1, integ);
        std::string what;
        EXPECT_TRUE(bitIdentical(a.first, b.first, what)) << "repeat run differs in " << what;
        EXPECT_TRUE(bitIdentical(a.first, one.first, what)) << "1 vs 2 threads differ in " << what;
        EXPECT_EQ(std::memcmp(&a.second, &b.second, sizeof(TimeState)), 0);
        EXPECT_EQ(std::memcmp(&a.second, &one.second, sizeof(TimeState)), 0);
        // the state did move (the column starts to collapse), so the comparison is not of two copies of the
        // seed
        std::string w;
        EXPECT_FALSE(bitIdentical(a.first, c.particles, w));
        EXPECT_GT(a.second.time, 0.0);
    }
}

// The cell list and the all-pairs search give the same neighbours in the same order, hence bit-identical
// runs.
TEST(CpuEngine, CellListAndAllPairsRunsIdentical) {
    const ThreadCount one(1);
    const int n = 20;
    const double dx = 0.05;
    const auto ps0 = blob<2>(n, dx, 0.5, 11);
    auto s = blobSettings<2>(n, dx, IntegratorType::predictorCorrector);
    // a domain smaller than the blob: part of it is clamped into the edge cells
    s.meta.domainMin = {0.2, 0.2, 0};
    s.meta.domainMax = {0.6, 0.6, 0};
    auto runWith = [&](NeighbourSearch ns) {
        auto si = s;
        si.neighbourSearch = ns;
        CpuEngine<2> eng(si);
        return stateAfter(eng, ps0, 10);
    };
    std::string what;
    EXPECT_TRUE(bitIdentical(runWith(NeighbourSearch::cellList), runWith(NeighbourSearch::allPairs), what))
        << what;
}

// Mass is exactly conserved on the seeded dam break (fluid and boundary particles), and advance lands on the
// target time exactly.
TEST(CpuEngine, DamBreakMassConservedAndTargetTimeHit) {
    const ThreadCount one(1);
    const auto c = seedCaseInMemory<2>(test::sourceDir() / "cases" / "damBreakObstacle");
    CpuEngine<2> eng(c.settings);
    eng.setState(c.particles, TimeState{});
    const Diagnostics d0 = eng.diagnostics();
    EXPECT_NEAR(d0.fluidMass, 4096 * 1000 * 0.125 * 0.125, 1e-6);
    const double tTarget = 0.0071;
    const AdvanceResult res = eng.advance(tTarget, 1000);
    ASSERT_FALSE(res.fault) << res.faultMessage;
    EXPECT_GT(res.steps, 5);
    ParticleSet<2> ps;
    TimeState ts;
    eng.getState(ps, ts);
    EXPECT_EQ(ts.time, tTarget);
    EXPECT_EQ(ts.step, res.steps);
    const Diagnostics d1 = eng.diagnostics();
    EXPECT_EQ(d1.fluidMass, d0.fluidMass);
    ASSERT_EQ(ps.size(), c.particles.size());
    EXPECT_EQ(ps.countKind(ParticleKind::fluid), c.particles.countKind(ParticleKind::fluid));
    // boundary particles are fixed
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == ParticleKind::boundary) {
            ASSERT_EQ(ps.x[0][i], c.particles.x[0][i]);
            ASSERT_EQ(ps.x[1][i], c.particles.x[1][i]);
        }
    // the column falls: gravity acts, momentum points down
    EXPECT_LT(d1.momentum[1], 0.0);
}

// The default state capture (the solver's write path): what it collects is getState's state at the capture,
// also after the engine has gone on, and a second collect is an error.
TEST(CpuEngine, CaptureHoldsTheStateOfItsMoment) {
    const ThreadCount one(1);
    const auto c = seedCaseInMemory<2>(test::sourceDir() / "cases" / "damBreakObstacle");
    CpuEngine<2> eng(c.settings);
    eng.setState(c.particles, TimeState{});
    ASSERT_FALSE(eng.advance(1e9, 5).fault);
    ParticleSet<2> now;
    TimeState tsNow;
    eng.getState(now, tsNow);
    auto cap = eng.captureState();
    EXPECT_EQ(cap->timeState().step, tsNow.step);
    EXPECT_EQ(cap->timeState().time, tsNow.time);
    ASSERT_FALSE(eng.advance(1e9, 5).fault);
    ParticleSet<2> got;
    cap->collect(got);
    EXPECT_EQ(got.x[0], now.x[0]);
    EXPECT_EQ(got.x[1], now.x[1]);
    EXPECT_EQ(got.rho, now.rho);
    EXPECT_EQ(got.id, now.id);
    EXPECT_THROW(cap->collect(got), Error);
}

// SPHFOAM_CPU_FLOAT_STATE (the diagnostic that measures the CUDA engine's float storage with the reference
// engine's double arithmetic, bench/NOTES.md): each bit rounds what it says and nothing else.
TEST(CpuEngine, FloatStateDiagnosticRoundsWhatItSays) {
    const ThreadCount one(1);
    const int n = 8;
    const double dx = 0.05;
    const auto ps0 = blob<2>(n, dx, 0.5, 29);
    auto runWith = [&](const char* bits) {
        if (bits)
            setenv("SPHFOAM_CPU_FLOAT_STATE", bits, 1);
        CpuEngine<2> eng(blobSettings<2>(n, dx, IntegratorType::symplectic, 0.0));
        unsetenv("SPHFOAM_CPU_FLOAT_STATE");
        return stateAfter(eng, ps0, 20);
    };
    auto isFloat = [](double x) { return double(float(x)) == x; };
    struct Count {
        std::size_t x = 0, v = 0, rho = 0; // entries that a float holds exactly
    };
    auto count = [&](const ParticleSet<2>& ps) {
        Count c;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            c.x += isFloat(ps.x[0][i]) && isFloat(ps.x[1][i]);
            c.v += isFloat(ps.v[0][i]) && isFloat(ps.v[1][i]);
            c.rho += isFloat(ps.rho[i]);
        }
        return c;
    };
    const std::size_t all = ps0.size();
    const ParticleSet<2> plain = runWith(nullptr), every = runWith("7"), rho = runWith("4"),
                         forces = runWith("8"), deviation = runWith("16");
    const Count p = count(plain), e = count(every), r = count(rho), f = count(forces);
    EXPECT_LT(p.x, all / 10); // double state: hardly any entry is a float by chance
    EXPECT_LT(p.rho, all / 10);
    EXPECT_EQ(e.x, all);
    EXPECT_EQ(e.v, all);
    EXPECT_EQ(e.rho, all);
    EXPECT_EQ(r.rho, all);
    EXPECT_LT(r.x, all / 10);
    EXPECT_LT(f.x, all / 10);                         // bit 8 rounds what the forces see, not the state
    std::size_t deviationIsFloat = 0, rhoIsFloat = 0; // bit 16: rho - rho0 is a float, rho itself is not
    for (std::size_t i = 0; i < all; ++i) {
        deviationIsFloat += isFloat(deviation.rho[i] - kBlobRho0);
        rhoIsFloat += isFloat(deviation.rho[i]);
    }
    EXPECT_EQ(deviationIsFloat, all);
    EXPECT_LT(rhoIsFloat, all / 10);
    EXPECT_LT(count(deviation).x, all / 10);
    // ... and the forces did see other positions: the run differs from the plain one, by round-off
    double maxDiff = 0;
    for (std::size_t i = 0; i < all; ++i)
        maxDiff = std::max(maxDiff, std::abs(forces.x[0][i] - plain.x[0][i]));
    EXPECT_GT(maxDiff, 0.0);
    EXPECT_LT(maxDiff, 1e-6 * dx);
}
