// Exact restart with every integrator (docs/RELIABILITY.md): the state file (version 2) carries what the
// integrator carries between steps (leapfrog: the rates of its last evaluation), version 1 files still read
// (with a warning where that is missing), and fluid leaving the domain between write times is removed at the
// next chunk boundary.
#include "test_reliability_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace fs = std::filesystem;
using namespace sph;
using namespace sph::test;

namespace {

void expectIdentical(const CarriedState<2>& a, const CarriedState<2>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(a.dvdt[k], b.dvdt[k]) << "dvdt" << k;
        EXPECT_EQ(a.xsph[k], b.xsph[k]) << "xsph" << k;
    }
    EXPECT_EQ(a.drhodt, b.drhodt);
    EXPECT_EQ(a.dedt, b.dedt);
    EXPECT_EQ(a.stableDeltaT, b.stableDeltaT);
}

CarriedState<2> readCarried(const fs::path& f) {
    ParticleSet<2> ps;
    TimeState ts;
    CaseMeta meta;
    CarriedState<2> c;
    readState<2>(f, ps, ts, meta, &c);
    return c;
}

std::uint64_t fnv1a64(const std::string& s, std::size_t n) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= static_cast<unsigned char>(s[i]);
        h *= 1099511628211ull;
    }
    return h;
}

// Sets the trailer's checksum of the state file bytes s to match its body.
void fixChecksum(std::string& s) {
    const std::uint64_t h = fnv1a64(s, s.size() - 16);
    std::memcpy(s.data() + s.size() - 16, &h, 8); // little-endian host (x86-64, aarch64)
}

// Rewrites a version-2 state file without carried state as the version-1 file an older sphFoam wrote: version
// word 1, no carried word, checksum over the shorter body.
void convertToVersion1(const fs::path& f) {
    std::string s = readText(f);
    ASSERT_GE(s.size(), 124u + 20u);
    std::uint32_t carried = 0;
    std::memcpy(&carried, s.data() + s.size() - 20, 4);
    ASSERT_EQ(carried, 0u) << "only a file without carried state has a version-1 equivalent";
    s.erase(s.size() - 20, 4);
    const std::uint32_t one = 1;
    std::memcpy(s.data() + 8, &one, 4);
    fixChecksum(s);
    writeText(f, s);
}

void useIntegrator(const fs::path& caseDir, const std::string& name) {
    std::string schemes = readText(caseDir / "system" / "sphSchemes");
    const std::string from = "integrator: predictorCorrector";
    const auto pos = schemes.find(from);
    ASSERT_NE(pos, std::string::npos);
    schemes.replace(pos, from.size(), "integrator: " + name);
    writeText(caseDir / "system" / "sphSchemes", schemes);
}

ParticleSet<2> randomParticles(std::size_t n, unsigned seed) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    ParticleSet<2> ps;
    ps.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 2; ++k) {
            ps.x[k][i] = u(g);
            ps.v[k][i] = u(g);
        }
        ps.rho[i] = 1000 + u(g);
        ps.e[i] = u(g);
        ps.m[i] = 1;
        ps.kind[i] = i % 5 ? ParticleKind::fluid : ParticleKind::boundary;
        ps.id[i] = std::int64_t(i);
    }
    return ps;
}

CarriedState<2> randomCarried(std::size_t n, unsigned seed) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-10, 10);
    CarriedState<2> c;
    c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 2; ++k) {
            c.dvdt[k][i] = u(g);
            c.xsph[k][i] = u(g);
        }
        c.drhodt[i] = u(g);
        c.dedt[i] = u(g);
    }
    c.stableDeltaT = 3.0e-4 + 1e-19;
    return c;
}

CaseMeta meta2() {
    CaseMeta m;
    m.dimension = 2;
    m.dx = 0.1;
    return m;
}

} // namespace

// ---------------------------------------------------------------------------------------------------------
// The state file's carried section

TEST_F(ReliabilityCase, StateFileCarriesIntegratorStateBitExactAndReadsVersion1) {
    const fs::path f = dir_ / "particles";
    const auto ps = randomParticles(50, 3);
    const auto carried = randomCarried(50, 4);
    writeState<2>(f, ps, TimeState{0.5, 7, 1e-4}, meta2(), &carried);
    StateHeader h = readStateHeader(f);
    EXPECT_EQ(h.version, 2u);
    EXPECT_TRUE(h.hasCarried);
    expectIdentical(readCarried(f), carried);
    expectIdentical(read(f).ps, ps);

    // without carried state: an empty one comes back, and a version-1 file reads the same particles
    writeState<2>(f, ps, TimeState{0.5, 7, 1e-4}, meta2());
    EXPECT_FALSE(readStateHeader(f).hasCarried);
    EXPECT_TRUE(readCarried(f).empty());
    convertToVersion1(f);
    h = readStateHeader(f);
    EXPECT_EQ(h.version, 1u);
    EXPECT_FALSE(h.hasCarried);
    CarriedState<2> stale = carried; // must be cleared
    ParticleSet<2> in;
    TimeState ts;
    CaseMeta m;
    readState<2>(f, in, ts, m, &stale);
    EXPECT_TRUE(stale.empty());
    expectIdentical(in, ps);
    EXPECT_EQ(ts.step, 7);

    // a carried state of the wrong size is refused by the writer
    auto wrong = randomCarried(49, 5);
    EXPECT_THROW(writeState<2>(f, ps, TimeState{}, meta2(), &wrong), Error);
}

TEST_F(ReliabilityCase, CorruptCarriedSectionIsReported) {
    const fs::path f = dir_ / "particles";
    const auto ps = randomParticles(20, 1);
    const auto carried = randomCarried(20, 2);
    auto expectError = [&](const std::string& what) {
        try {
            readCarried(f);
            ADD_FAILURE() << "accepted; expected " << what;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
        }
    };
    writeState<2>(f, ps, TimeState{}, meta2(), &carried);
    const std::string good = readText(f);
    const std::size_t kindAt = 124 + 20 * (16 * 2 + 3 * 8 + 1 + 8);

    std::string s = good;
    s[kindAt] = 7;
    fixChecksum(s);
    writeText(f, s);
    expectError("invalid carried-state kind 7");

    s = good;
    std::memcpy(s.data() + kindAt + 4, "\0\0\0\0\0\0\xf8\x7f", 8); // stableDeltaT = NaN
    fixChecksum(s);
    writeText(f, s);
    expectError("invalid carried stable time step");

    writeText(f, good.substr(0, good.size() - 100)); // cut inside the rates
    expectError("truncated: expected " + std::to_string(good.size()) + " bytes");
    writeText(f, good.substr(0, kindAt + 2)); // cut inside the carried word
    expectError("truncated");
}

// ---------------------------------------------------------------------------------------------------------
// Bit-identical restarts: N steps straight == N1 steps, restart from latestTime, N - N1 more, for a restart
// between write times (after step 5) and on one (the straight run's second write), for every integrator. The
// leapfrog rates in the final files are compared as well.

class ReliabilityRestart : public ReliabilityCase, public ::testing::WithParamInterface<std::string> {};

TEST_P(ReliabilityRestart, BitIdenticalBetweenAndOnWriteTimes) {
    useIntegrator(dir_, GetParam());
    const long n = 12;
    const std::string interval = "0.001"; // about 4 steps
    control({{"maxSteps", std::to_string(n)}, {"writeInterval", interval}});
    seed();
    run();
    State straight = latest();
    const CarriedState<2> straightCarried =
        readCarried(listTimeDirectories(dir_).back().path / kStateFileName);
    ASSERT_EQ(straight.ts.step, n);
    auto times = listTimeDirectories(dir_);
    ASSERT_GE(times.size(), 4u) << "the run should cross several write times";
    EXPECT_EQ(straightCarried.empty(), GetParam() != "leapfrog");
    const long onWrite = read(times[2].path / kStateFileName).ts.step; // the second write after 0/

    for (long first :
         {onWrite, 5L}) { // on a write first, while the straight run's time directories are there
        SCOPED_TRACE(GetParam() + ", restart after step " + std::to_string(first));
        for (const auto& t : listTimeDirectories(dir_))
            if (first == onWrite ? read(t.path / kStateFileName).ts.step > first : t.time > 0)
                fs::remove_all(t.path);
        if (first != onWrite) {
            control({{"maxSteps", std::to_string(first)}, {"writeInterval", interval}});
            run(3);
        }
        ASSERT_EQ(latest().ts.step, first);
        control({{"maxSteps", std::to_string(n - first)},
                 {"writeInterval", interval},
                 {"startFrom", "latestTime"}});
        const std::string log = run(2);
        EXPECT_EQ(log.find("warning"), std::string::npos) << log;
        State restarted = latest();
        expectIdentical(straight.ts, restarted.ts);
        expectIdentical(straight.ps, restarted.ps);
        expectIdentical(straightCarried, readCarried(listTimeDirectories(dir_).back().path / kStateFileName));
    }
}

INSTANTIATE_TEST_SUITE_P(Integrators, ReliabilityRestart,
                         ::testing::Values("leapfrog", "symplectic", "predictorCorrector"));

// A leapfrog restart from a version-1 file (no rates) warns and stays close; predictor-corrector, which
// carries nothing, is still bit-identical from a version-1 file.
TEST_F(ReliabilityCase, RestartFromVersion1FileWarnsForLeapfrogOnly) {
    for (const std::string integrator : {"leapfrog", "predictorCorrector"}) {
        SCOPED_TRACE(integrator);
        SetUp();
        useIntegrator(dir_, integrator);
        const long n = 10, first = 5;
        control({{"maxSteps", std::to_string(n)}, {"writeInterval", "0.05"}});
        seed();
        run();
        State straight = latest();
        for (const auto& t : listTimeDirectories(dir_))
            if (t.time > 0)
                fs::remove_all(t.path);
        control({{"maxSteps", std::to_string(first)}, {"writeInterval", "0.05"}});
        run();
        const fs::path mid = listTimeDirectories(dir_).back().path / kStateFileName;
        if (integrator == "leapfrog") {
            // an older sphFoam wrote no rates: drop them, then convert
            State s = read(mid);
            writeState<2>(mid, s.ps, s.ts, s.meta);
        }
        convertToVersion1(mid);
        control({{"maxSteps", std::to_string(n - first)},
                 {"writeInterval", "0.05"},
                 {"startFrom", "latestTime"}});
        const std::string log = run();
        State restarted = latest();
        EXPECT_EQ(restarted.ts.step, n);
        if (integrator == "leapfrog") {
            EXPECT_NE(log.find("(state file version 1) holds no carried integrator state"), std::string::npos)
                << log;
            const double rms = rmsPositionDifference(straight.ps, restarted.ps);
            std::printf("leapfrog restart from a version-1 file: rms position difference %.3g m\n", rms);
            EXPECT_GT(rms, 0.0);
            EXPECT_LT(rms, 1e-6);
        } else {
            EXPECT_EQ(log.find("warning"), std::string::npos) << log;
            expectIdentical(straight.ps, restarted.ps);
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// Out of the domain between write times: 3 fluid particles launched at 2000 m/s leave the domain in the first
// step; with a write interval of 0.05 s and chunks of 2 steps they are removed at the first chunk boundary
// (step 2), not at the write at the end (step 6). With leapfrog the carried rates are filtered alike.

TEST_F(ReliabilityCase, ParticlesLeavingTheDomainAreRemovedBetweenWrites) {
    for (const std::string integrator : {"predictorCorrector", "leapfrog"}) {
        SCOPED_TRACE(integrator);
        SetUp();
        useIntegrator(dir_, integrator);
        control({{"maxSteps", "6"}, {"writeInterval", "0.05"}});
        seed([](ParticleSet<2>& ps, const CaseMeta& meta) {
            std::size_t done = 0;
            for (std::size_t i = ps.size(); i-- > 0 && done < 3;) {
                if (ps.kind[i] != ParticleKind::fluid)
                    continue;
                ps.x[0][i] = meta.domainMax[0] - 0.01 * double(++done);
                ps.x[1][i] = meta.domainMax[1] - 0.5;
                ps.v[0][i] = 2000;
            }
        });
        const std::size_t initial = read(dir_ / "0" / kStateFileName).ps.size();
        const std::string log = run(2);
        State end = latest();
        EXPECT_EQ(end.ts.step, 6);
        EXPECT_EQ(end.ps.size(), initial - 3);
        const auto at = log.find("3 fluid particles removed at time ");
        ASSERT_NE(at, std::string::npos) << log;
        const std::string when = log.substr(at + 34, log.find(' ', at + 34) - at - 34);
        EXPECT_NE(when, timeName(end.ts.time)) << "removed only at the write time:\n" << log;
        EXPECT_LT(std::stod(when), end.ts.time);
        EXPECT_EQ(readCarried(listTimeDirectories(dir_).back().path / kStateFileName).size(),
                  integrator == "leapfrog" ? end.ps.size() : 0u);
    }
}
