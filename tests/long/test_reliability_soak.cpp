// Soak test (issue 5, label long): 1e5 steps of a coarse dam break on the CPU engine, with a restart half-way
// (startFrom latestTime). Checks: no numerical fault; no particle lost; the fluid mass exactly that of 0/ at
// every write; the total energy (kinetic + internal + potential) bounded, and steady once the flow has
// settled; every time directory readable; memory steady between the two halves.
// That energy is not conserved exactly: the Lennard-Jones wall potential and the elastic energy of the
// compressed initial column are not part of it. In the first run of this test it rose by 4.9 % during the
// collapse (the first 2 s), then stayed within 1.1e-4 of its value for the remaining 78 s.
#include "../unit/test_reliability_support.hpp"
#include "engines/Engine.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

namespace fs = std::filesystem;
using namespace sph;
using namespace sph::test;

namespace {

// Resident set size of this process, kB (Linux), or -1.
long residentKb() {
    std::ifstream is("/proc/self/status");
    std::string key;
    while (is >> key) {
        if (key == "VmRSS:") {
            long kb = -1;
            is >> kb;
            return kb;
        }
        std::getline(is, key);
    }
    return -1;
}

double fluidMass(const ParticleSet<2>& ps) {
    double m = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.kind[i] == ParticleKind::fluid)
            m += ps.m[i];
    return m;
}

} // namespace

// A 3 m x 3 m column (dx = 0.25 m: 144 fluid particles) in a 6 m wide tank with 9 m walls (boundary spacing
// 0.125 m: 193 boundary particles), leapfrog (one evaluation per step, and the integrator whose restart needs
// the carried rates); writes every 2 s of simulated time.
TEST_F(ReliabilityCase, SoakHundredThousandStepsWithARestartHalfWay) {
    writeText(dir_ / "system" / "seedDict", R"(dimension: 2
dx: 0.25
domain:
  min: [-1, -1]
  max: [7, 11]
fluidBlocks:
  - name: column
    min: [0.125, 0.125]
    max: [3.125, 3.125]
boundaries:
  - name: tank
    type: polyline
    spacing: 0.125
    points: [[0, 9], [0, 0], [6, 0], [6, 9]]
hydrostatic:
  enabled: yes
)");
    std::string schemes = readText(dir_ / "system" / "sphSchemes");
    const auto pos = schemes.find("r0: 0.125");
    ASSERT_NE(pos, std::string::npos);
    schemes.replace(pos, 9, "r0: 0.25"); // the Lennard-Jones cut-off follows dx
    const auto integrator = schemes.find("integrator: predictorCorrector");
    ASSERT_NE(integrator, std::string::npos);
    schemes.replace(integrator, std::string("integrator: predictorCorrector").size(), "integrator: leapfrog");
    writeText(dir_ / "system" / "sphSchemes", schemes);
    const long half = 50000;
    control({{"maxSteps", std::to_string(half)},
             {"endTime", "1000"},
             {"writeInterval", "2"},
             {"maxDeltaT", "1"},
             {"writeFormat", "binary"}});
    seed();
    const State initial = read(dir_ / "0" / kStateFileName);
    const double m0 = fluidMass(initial.ps);
    const Diagnostics d0 = computeDiagnostics(initial.ps, Vec<2, double>{{0.0, -9.81}});
    const double e0 = d0.totalEnergy();
    const double scale = std::abs(d0.potentialEnergy) + d0.internalEnergy; // J per metre, for the bounds

    auto t0 = std::chrono::steady_clock::now();
    ASSERT_NO_THROW(run()) << lastLog_;
    const long rssFirst = residentKb();
    const State mid = latest();
    ASSERT_EQ(mid.ts.step, half);
    control({{"maxSteps", std::to_string(half)},
             {"endTime", "1000"},
             {"writeInterval", "2"},
             {"maxDeltaT", "1"},
             {"startFrom", "latestTime"}});
    ASSERT_NO_THROW(run()) << lastLog_;
    const long rssSecond = residentKb();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(lastLog_.find("out of domain"), std::string::npos) << lastLog_;
    EXPECT_EQ(lastLog_.find("warning"), std::string::npos) << lastLog_; // the leapfrog rates were carried
    EXPECT_NE(lastLog_.find("step " + std::to_string(half) + ")"), std::string::npos) << lastLog_;

    const State end = latest();
    EXPECT_EQ(end.ts.step, 2 * half);
    double eMin = 1e300, eMax = -1e300, eLateMin = 1e300, eLateMax = -1e300;
    std::size_t times = 0, lateTimes = 0;
    for (const auto& t : listTimeDirectories(dir_)) {
        State s;
        ASSERT_NO_THROW(s = read(t.path / kStateFileName)) << t.path;
        ASSERT_EQ(s.ps.size(), initial.ps.size()) << t.path;
        EXPECT_EQ(fluidMass(s.ps), m0) << t.path; // carried, never integrated: exact
        const double e = computeDiagnostics(s.ps, Vec<2, double>{{0.0, -9.81}}).totalEnergy();
        eMin = std::min(eMin, e);
        eMax = std::max(eMax, e);
        if (s.ts.time >= 10) { // settled: the surge has died out
            eLateMin = std::min(eLateMin, e);
            eLateMax = std::max(eLateMax, e);
            ++lateTimes;
        }
        ++times;
    }
    std::printf(
        "soak: %zu fluid + %zu boundary particles, %ld steps to t = %.3f s in %.1f s wall, %zu time "
        "directories; total energy in [%.6g, %.6g] J/m (initial %.6g), from t = 10 s on (%zu times) in "
        "[%.6g, %.6g]; "
        "RSS %ld kB after the first half, %ld kB after the second\n",
        initial.ps.countKind(ParticleKind::fluid), initial.ps.countKind(ParticleKind::boundary), end.ts.step,
        end.ts.time, wall, times, eMin, eMax, e0, lateTimes, eLateMin, eLateMax, rssFirst, rssSecond);
    EXPECT_GT(times, 10u);
    EXPECT_LT(eMax, e0 + 0.1 * scale) << "energy grew by more than 10 %";
    EXPECT_GT(eMin, e0 - 0.1 * scale) << "energy fell by more than 10 %";
    // Without two settled samples the drift bound below would hold whatever the energy did.
    ASSERT_GE(lateTimes, 2u) << "fewer than two written times at t >= 10 s (end time " << end.ts.time
                             << " s)";
    EXPECT_LT(eLateMax - eLateMin, 1e-3 * scale) << "energy drifts after the flow has settled";
    // An unreadable resident set size would skip the memory check; this test runs on Linux only.
    ASSERT_GT(rssFirst, 0) << "VmRSS not found in /proc/self/status";
    ASSERT_GT(rssSecond, 0) << "VmRSS not found in /proc/self/status";
    EXPECT_LT(rssSecond - rssFirst, 20 * 1024) << "memory grew by > 20 MB";
}
