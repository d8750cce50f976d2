// Reliability checks too slow for the unit label (docs/RELIABILITY.md): exact restart at several points and
// chunkings for every integrator, and a dam break with its tank removed (the fluid leaves the domain).
#include "../unit/test_reliability_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fs = std::filesystem;
using namespace sph;
using namespace sph::test;

// Predictor-corrector, CPU: 24 steps straight == restart after step 5 or 13 (between write times and near
// one), in chunks of 7; bit-identical in every array.
TEST_F(ReliabilityCase, RestartAtSeveralPointsIsBitIdenticalPredictorCorrector) {
    const long n = 24;
    control({{"maxSteps", std::to_string(n)}});
    seed();
    run();
    State straight = latest();
    ASSERT_EQ(straight.ts.step, n);
    ASSERT_GT(listTimeDirectories(dir_).size(), 3u) << "the run should cross several write times";
    for (long first : {5L, 13L}) {
        State restarted = restartAfter(first, n);
        SCOPED_TRACE("restart after step " + std::to_string(first));
        expectIdentical(straight.ts, restarted.ts);
        expectIdentical(straight.ps, restarted.ps);
    }
}

// Leapfrog (which carries the rates of its last evaluation into the next step, now stored in the state file)
// and symplectic: 24 steps straight == restart after step 5 or 13, in chunks of 7; bit-identical in every
// array, the carried rates included.
TEST_F(ReliabilityCase, RestartAtSeveralPointsIsBitIdenticalLeapfrogAndSymplectic) {
    for (const std::string integrator : {"leapfrog", "symplectic"}) {
        SCOPED_TRACE(integrator);
        SetUp();
        std::string schemes = readText(dir_ / "system" / "sphSchemes");
        const auto pos = schemes.find("integrator: predictorCorrector");
        ASSERT_NE(pos, std::string::npos);
        schemes.replace(pos, std::string("integrator: predictorCorrector").size(),
                        "integrator: " + integrator);
        writeText(dir_ / "system" / "sphSchemes", schemes);
        const long n = 24;
        control({{"maxSteps", std::to_string(n)}});
        seed();
        run();
        State straight = latest();
        const std::string straightFile = readText(listTimeDirectories(dir_).back().path / kStateFileName);
        ASSERT_EQ(straight.ts.step, n);
        for (long first : {5L, 13L}) {
            State restarted = restartAfter(first, n);
            SCOPED_TRACE("restart after step " + std::to_string(first));
            expectIdentical(straight.ts, restarted.ts);
            expectIdentical(straight.ps, restarted.ps);
            // the whole file, carried rates included, byte for byte
            EXPECT_TRUE(readText(listTimeDirectories(dir_).back().path / kStateFileName) == straightFile);
        }
    }
}

// The tank removed from seedDict (the obstacle stays), a smaller, coarser column (4 m x 4 m at dx = 0.25 m,
// 256 fluid particles, so the test takes seconds) and the domain's floor drawn at the column's base: the
// unsupported fluid falls out of the domain. The run removes the particles outside at the write time (logging
// each) and stops with an error since more than 1 % of the fluid has left, after writing that time; the
// earlier time directories stay readable.
TEST_F(ReliabilityCase, DamBreakWithoutItsTankStopsWhenTheFluidLeavesTheDomain) {
    writeText(dir_ / "system" / "seedDict", R"(dimension: 2
dx: 0.25
domain:
  min: [0.0625, 0.0625]
  max: [33, 24]
fluidBlocks:
  - name: column
    min: [0.0625, 0.0625]
    max: [4.0625, 4.0625]
boundaries:
  - name: obstacle
    type: polyline
    spacing: 0.125
    points: [[20, 0], [20, 4], [24, 4], [24, 0]]
hydrostatic:
  enabled: yes
)");
    std::string schemes = readText(dir_ / "system" / "sphSchemes");
    const auto pos = schemes.find("r0: 0.125");
    ASSERT_NE(pos, std::string::npos);
    schemes.replace(pos, 9, "r0: 0.25"); // the Lennard-Jones cut-off follows dx
    writeText(dir_ / "system" / "sphSchemes", schemes);
    control({{"maxSteps", "1000"}, {"writeInterval", "0.01"}});
    seed();
    State initial = read(dir_ / "0" / kStateFileName);
    try {
        run();
        ADD_FAILURE() << "no error:\n" << lastLog_;
    } catch (const InputError& e) {
        ADD_FAILURE() << e.what();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("have left the domain"), std::string::npos) << e.what();
    }
    EXPECT_NE(lastLog_.find("--> out of domain: removed fluid particle id"), std::string::npos) << lastLog_;
    auto times = listTimeDirectories(dir_);
    ASSERT_GE(times.size(), 2u);
    State last = read(times.back().path / kStateFileName);
    const std::size_t removed = initial.ps.size() - last.ps.size();
    EXPECT_GT(double(removed), 0.01 * 256) << "stopped too early";
    EXPECT_LT(last.ts.time, 0.5);
    for (std::size_t i = 0; i < last.ps.size(); ++i)
        for (int k = 0; k < 2 && last.ps.kind[i] == ParticleKind::fluid; ++k) { // boundary particles stay
            EXPECT_GE(last.ps.x[k][i], last.meta.domainMin[k]);
            EXPECT_LE(last.ps.x[k][i], last.meta.domainMax[k]);
        }
    // every earlier time directory is readable and holds at least as many particles as the last
    for (const auto& t : times)
        EXPECT_GE(read(t.path / kStateFileName).ps.size(), last.ps.size());
}
