// Run-time probes (controlDict probeInterval) on the CUDA engine: a sample is a state capture taken between
// chunks while the writer's capture may still be in flight (the engine's pool of capture buffers), read on a
// worker thread. Checked: the samples at the written times equal the readings of the written states (the same
// device state, downloaded twice), the run with samples takes exactly the steps of the run without (a sample
// never shortens a step; the cell sort runs only when the skin is used up, so the chunking changes nothing),
// and the number of samples. Skips, with the reason printed, where no CUDA device is usable.
#include "../common/GpuTestSupport.hpp"
#include "../unit/test_reliability_support.hpp"
#include "case/ResolveTait.hpp"
#include "post/ProbeSampler.hpp"

#include <cmath>

namespace sph::test {
namespace {

using CudaRunTimeProbes = ReliabilityCase;

TEST_F(CudaRunTimeProbes, SamplesMatchTheWrittenStatesAndTheRunIsUnchanged) {
    SPH_REQUIRE_GPU();
    writeText(dir_ / "system" / "probesDict", R"(pressureProbes:
  - [2.0, 0.25]
wallPressureProbes:
  - {name: back, position: [0, 1.0], normal: [1, 0], radius: 0.25}
  - {name: backFit, position: [0, 2.0], normal: [1, 0], radius: 0.25, method: extrapolated}
heightGauges: [4.0, 12.0]
)");
    const std::map<std::string, std::string> keys = {
        {"engine", "cuda"}, {"endTime", "0.02"}, {"writeInterval", "0.004"}};
    control(keys);
    seed();
    run();
    const State plain = latest();
    removeLaterTimes();
    auto probed = keys;
    probed["probeInterval"] = "0.001";
    control(probed);
    const std::string log = run();
    EXPECT_NE(log.find("Probes = 21 samples every 0.001 s"), std::string::npos) << log;
    const State withProbes = latest();
    expectIdentical(plain.ts, withProbes.ts);
    expectIdentical(plain.ps, withProbes.ps);

    const fs::path out = dir_ / "postProcessing" / "runTimeProbes" / "0";
    const ProbesFile pf = readProbesFile(out / "p"), wf = readProbesFile(out / "pWall"),
                     hf = readProbesFile(out / "height");
    const auto &p = pf.rows, &w = wf.rows, &h = hf.rows;
    ASSERT_EQ(p.size(), 21u);
    ASSERT_EQ(w.size(), 21u);
    ASSERT_EQ(h.size(), 21u);
    const auto dicts = readCaseDictionaries(dir_);
    std::size_t matched = 0;
    for (const auto& t : listTimeDirectories(dir_)) {
        const State s = read(t.path / kStateFileName);
        const ProbeSampler<2> sampler(readProbesSettings(dir_),
                                      resolveTait(dicts.transport, dicts.gravity, s.meta), s.meta,
                                      makeEngineSettings<2>(dicts, s.meta).params, s.ps);
        const ProbeReadings r = sampler.sample(s.ps);
        for (std::size_t k = 0; k < p.size(); ++k) {
            if (std::abs(pf.times[k] - s.ts.time) > 1e-12)
                continue;
            ++matched;
            const auto close = [](double file, double want) {
                return std::abs(file - want) <= 1e-7 * (std::abs(want) + 1);
            };
            EXPECT_TRUE(close(p[k][0], r.p[0])) << "t = " << s.ts.time;
            for (std::size_t i = 0; i < 2; ++i)
                EXPECT_TRUE(close(w[k][i], r.pWall[i])) << "pWall" << i << " t = " << s.ts.time;
            for (std::size_t i = 0; i < 2; ++i)
                EXPECT_TRUE(close(h[k][i], r.height[i])) << "height" << i << " t = " << s.ts.time;
        }
    }
    EXPECT_EQ(matched, 6u) << "a sample at each written time, 0 to 0.02 s";
}

} // namespace
} // namespace sph::test
