// Run-time probes (controlDict probeInterval, run/RunTimeProbes.hpp) on the CPU engine: the samples at the
// written times equal the probes utility's readings of those states (ProbeSampler on the whole state, where
// the run reads only the particles near the probes); the samples are taken at the first step end at or after
// each multiple of the interval; a run with them takes exactly the steps of a run without; bad settings are
// input errors naming the key.
#include "case/ResolveTait.hpp"
#include "post/ProbeSampler.hpp"
#include "test_reliability_support.hpp"

#include <cmath>

namespace sph::test {
namespace {

// A probesDict with every kind of probe on damBreakObstacle (8 m column against x = 0, floor y = 0): point
// probes (one dry), wall sensors of the three methods, and the case's height gauges.
const char* kProbesDict = R"(pressureProbes:
  - [2.0, 0.25]
  - [0.5, 4.0]
  - [30.0, 5.0]
wallPressureProbes:
  - {name: back, position: [0, 1.0], normal: [1, 0], radius: 0.25}
  - {name: backFit, position: [0, 2.0], normal: [1, 0], radius: 0.25, method: extrapolated}
  - {name: floorLoad, position: [3.0, 0], normal: [0, 1], radius: 0.5, method: boundaryForce}
heightGauges: [4.0, 12.0]
)";

using Table = ProbesFile;

class RunTimeProbesCase : public ReliabilityCase {
  protected:
    void SetUp() override {
        ReliabilityCase::SetUp();
        writeText(dir_ / "system" / "probesDict", kProbesDict);
    }
    fs::path probesDir() const { return dir_ / "postProcessing" / "runTimeProbes" / "0"; }
};

TEST_F(RunTimeProbesCase, SamplesAtTheWrittenTimesEqualTheProbesUtilityReadings) {
    control({{"endTime", "0.01"}, {"writeInterval", "0.002"}, {"probeInterval", "0.002"}});
    seed();
    const std::string log = run();
    EXPECT_NE(log.find("Probes = 6 samples every 0.002 s"), std::string::npos) << log;
    const Table p = readProbesFile(probesDir() / "p"), w = readProbesFile(probesDir() / "pWall"),
                h = readProbesFile(probesDir() / "height");
    ASSERT_EQ(p.times.size(), 6u);
    ASSERT_EQ(w.times, p.times);
    ASSERT_EQ(h.times, p.times);

    const auto dicts = readCaseDictionaries(dir_);
    const auto times = listTimeDirectories(dir_);
    ASSERT_EQ(times.size(), 6u);
    std::size_t wet = 0;
    for (std::size_t k = 0; k < times.size(); ++k) {
        const State s = read(times[k].path / kStateFileName);
        EXPECT_NEAR(p.times[k], s.ts.time, 1e-12);
        const auto prm = makeEngineSettings<2>(dicts, s.meta).params;
        const ProbeSampler<2> sampler(readProbesSettings(dir_),
                                      resolveTait(dicts.transport, dicts.gravity, s.meta), s.meta, prm, s.ps);
        const ProbeReadings r = sampler.sample(s.ps); // the whole state, as the probes utility reads it
        ASSERT_EQ(p.rows[k].size(), r.p.size());
        ASSERT_EQ(w.rows[k].size(), r.pWall.size());
        ASSERT_EQ(h.rows[k].size(), r.height.size());
        // The files hold 8 significant digits.
        const auto close = [](double file, double want) {
            return std::abs(file - want) <= 1e-7 * (std::abs(want) + 1);
        };
        for (std::size_t i = 0; i < r.p.size(); ++i)
            EXPECT_TRUE(close(p.rows[k][i], r.p[i]))
                << "p" << i << " at t = " << p.times[k] << ": " << p.rows[k][i] << " vs " << r.p[i];
        for (std::size_t i = 0; i < r.pWall.size(); ++i) {
            EXPECT_TRUE(close(w.rows[k][i], r.pWall[i]))
                << "pWall" << i << " at t = " << w.times[k] << ": " << w.rows[k][i] << " vs " << r.pWall[i];
            // The shepard sensor; the others read Lennard-Jones walls poorly (the fit extrapolates the wall
            // layer's noise, and the walls push only inside r0), which is not what this test is about.
            wet += i == 0 && r.pWall[i] > 1000;
        }
        for (std::size_t i = 0; i < r.height.size(); ++i)
            EXPECT_TRUE(close(h.rows[k][i], r.height[i])) << "height" << i << " at t = " << h.times[k];
        EXPECT_EQ(r.p[2], 0.0) << "the probe at (30, 5) is dry";
    }
    EXPECT_EQ(wet, times.size()) << "the back-wall sensor reads the column's load";
    EXPECT_NEAR(h.rows[0][0], 8.0, 0.2) << "gauge at x = 4: the 8 m column";
}

TEST_F(RunTimeProbesCase, EachSampleIsTheFirstStepEndAtOrAfterAMultipleAndTheRunIsUnchanged) {
    // Fixed steps of 1e-4 s and an interval of 3.5 steps: the samples fall at 4, 7, 11, 14, ... steps.
    const std::map<std::string, std::string> fixed = {
        {"endTime", "0.006"}, {"writeInterval", "0.002"}, {"adjustTimeStep", "no"}, {"deltaT", "1.0e-4"}};
    control(fixed);
    seed();
    run(7);
    const State plain = latest();
    removeLaterTimes();
    auto withProbes = fixed;
    withProbes["probeInterval"] = "3.5e-4";
    control(withProbes);
    run(7);
    const State probed = latest();
    expectIdentical(plain.ts, probed.ts);
    expectIdentical(plain.ps, probed.ps);

    const Table p = readProbesFile(probesDir() / "p");
    const double I = 3.5e-4, dt = 1e-4;
    ASSERT_EQ(p.times.size(), std::size_t(std::floor(0.006 / I)) + 1);
    EXPECT_EQ(p.times[0], 0.0);
    for (std::size_t k = 1; k < p.times.size(); ++k) {
        const double want = std::ceil(double(k) * I / dt - 1e-6) * dt;
        EXPECT_NEAR(p.times[k], want, 1e-9) << "sample " << k;
    }
}

// Adapted steps, a sample interval that does not divide the write interval, a first step (controlDict's
// deltaT) far from the adapted ones, and landings on the write times: each sample is still the first step end
// at or after its multiple, as a run that samples every step shows (it takes the same steps).
TEST_F(RunTimeProbesCase, AdaptedStepsSampleTheFirstStepEndAtOrAfterEachMultiple) {
    const std::map<std::string, std::string> keys = {
        {"endTime", "0.02"}, {"writeInterval", "0.003"}, {"deltaT", "1.0e-5"}};
    control(keys);
    seed();
    auto everyStep = keys;
    everyStep["probeInterval"] = "1e-9";
    control(everyStep);
    run();
    const State reference = latest();
    const std::vector<double> stepEnds = readProbesFile(probesDir() / "height").times;
    ASSERT_GT(stepEnds.size(), 60u) << "a sample at every step";
    for (std::size_t k = 1; k < stepEnds.size(); ++k)
        ASSERT_GT(stepEnds[k], stepEnds[k - 1]);

    removeLaterTimes();
    auto probed = keys;
    probed["probeInterval"] = "0.001";
    control(probed);
    run(1000); // long chunks: the engine, not the chunking, must stop at the sample steps
    const State withProbes = latest();
    expectIdentical(reference.ts, withProbes.ts);
    expectIdentical(reference.ps, withProbes.ps);
    const std::vector<double> samples = readProbesFile(probesDir() / "height").times;
    ASSERT_EQ(samples.size(), 21u);
    for (std::size_t k = 1; k < samples.size(); ++k) {
        const double multiple = 0.001 * double(k);
        const auto first =
            std::find_if(stepEnds.begin(), stepEnds.end(), [&](double t) { return t >= multiple - 1e-12; });
        ASSERT_NE(first, stepEnds.end());
        EXPECT_EQ(samples[k], *first) << "sample " << k << " (" << multiple << " s)";
    }
}

TEST_F(RunTimeProbesCase, BadProbeSettingsAreInputErrorsNamingTheKey) {
    control({});
    seed();
    control({{"probeInterval", "-1e-3"}});
    try {
        run();
        FAIL() << "a negative probeInterval was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("probeInterval"), std::string::npos) << e.what();
    }
    fs::remove(dir_ / "system" / "probesDict");
    control({{"probeInterval", "1e-3"}});
    try {
        run();
        FAIL() << "probeInterval without a probesDict was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("controlDict"), std::string::npos) << what;
        EXPECT_NE(what.find("probeInterval"), std::string::npos) << what;
        EXPECT_NE(what.find("probesDict"), std::string::npos) << what;
    }
    writeText(dir_ / "system" / "probesDict", "heightGauges: []\n");
    try {
        run();
        FAIL() << "a probesDict without probes was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no probes"), std::string::npos) << e.what();
    }
}

TEST(ProbeSamplerSubset, NearProbesReadsLikeTheWholeStateAndIsSmaller) {
    const auto dir = sourceDir() / "cases" / "damBreakObstacle";
    SeededCase<2> c = seedCaseInMemory<2>(dir);
    const fs::path tmp = fs::temp_directory_path() / ("sphfoam_subset_" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp / "system");
    writeText(tmp / "system" / "probesDict", kProbesDict);
    const ProbeSampler<2> sampler(readProbesSettings(tmp),
                                  resolveTait(c.dicts.transport, c.dicts.gravity, c.meta), c.meta,
                                  c.settings.params, c.particles);
    fs::remove_all(tmp);
    const ParticleSet<2> near = sampler.nearProbes(c.particles);
    EXPECT_LT(near.size(), c.particles.size() / 2);
    const ProbeReadings all = sampler.sample(c.particles), some = sampler.sample(near);
    for (std::size_t i = 0; i < all.p.size(); ++i)
        EXPECT_NEAR(some.p[i], all.p[i], 1e-9 * (std::abs(all.p[i]) + 1)) << "p" << i;
    for (std::size_t i = 0; i < all.pWall.size(); ++i)
        EXPECT_NEAR(some.pWall[i], all.pWall[i], 1e-9 * (std::abs(all.pWall[i]) + 1)) << "pWall" << i;
    for (std::size_t i = 0; i < all.height.size(); ++i)
        EXPECT_NEAR(some.height[i], all.height[i], 1e-12) << "height" << i;
    EXPECT_GT(all.pWall[0], 1e4) << "the back-wall sensor reads the column";
}

TEST(ProbeSamplerSubset, ThreeDimensionalSensorsAndGaugesReadLikeTheWholeState) {
    SeededCase<3> c = seedCaseInMemory<3>(sourceDir() / "tests" / "data" / "damBreak3DSmall");
    const fs::path tmp = fs::temp_directory_path() / ("sphfoam_subset3_" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp / "system");
    // The column fills [0.01, 0.21] x [0.01, 0.31] x [0.01, 0.19]: sensors on its back wall x = 0 and the
    // floor, of the three methods, and gauges in and beside it.
    writeText(tmp / "system" / "probesDict", R"(pressureProbes:
  - [0.1, 0.05, 0.1]
wallPressureProbes:
  - {name: back, position: [0, 0.1, 0.1], normal: [1, 0, 0], radius: 0.03}
  - {name: backFit, position: [0, 0.15, 0.1], normal: [1, 0, 0], radius: 0.03, method: extrapolated}
  - {name: floor, position: [0.1, 0, 0.1], normal: [0, 1, 0], radius: 0.04, method: boundaryForce}
heightGauges:
  - [0.1, 0.1]
  - [0.5, 0.1]
)");
    const ProbeSampler<3> sampler(readProbesSettings(tmp),
                                  resolveTait(c.dicts.transport, c.dicts.gravity, c.meta), c.meta,
                                  c.settings.params, c.particles);
    fs::remove_all(tmp);
    const ParticleSet<3> near = sampler.nearProbes(c.particles);
    EXPECT_LT(near.size(), c.particles.size());
    const ProbeReadings all = sampler.sample(c.particles), some = sampler.sample(near);
    for (std::size_t i = 0; i < all.pWall.size(); ++i)
        EXPECT_NEAR(some.pWall[i], all.pWall[i], 1e-9 * (std::abs(all.pWall[i]) + 1)) << "pWall" << i;
    EXPECT_NEAR(some.p[0], all.p[0], 1e-9 * (std::abs(all.p[0]) + 1));
    EXPECT_GT(all.p[0], 1000.0) << "inside the column";
    EXPECT_GT(all.pWall[0], 1000.0) << "the back wall under 0.2 m of water";
    EXPECT_NEAR(all.height[0], 0.30, 0.03) << "the column is 0.30 m deep";
    EXPECT_EQ(all.height[1], 0.0) << "dry beside the column";
    EXPECT_EQ(some.height, all.height);
}

} // namespace
} // namespace sph::test
