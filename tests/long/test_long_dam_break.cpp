// Heavier physics checks on the CPU engine (label long): no fluid particle crosses a wall or enters the
// obstacle during the dam break of damBreakObstacle, as shipped and at half its resolution.
#include "../common/CaseFixture.hpp"
#include "../common/ThreadCount.hpp"
#include "engines/cpu/CpuEngine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace sph;
using sph::test::ThreadCount;

namespace {

// Runs a seeded dam break to endTime and checks every `check` s of simulated time that every fluid particle
// is inside the tank (0 < x < 32, y > 0) and outside the obstacle [20, 24] x [0, 4]. Mass is conserved
// exactly.
struct DamBreakRun {
    long steps = 0, violations = 0;
    double minX = 1e300, maxX = -1e300, minY = 1e300, maxSpeed = 0;
    double frontX = 0;          // m, largest x reached by a fluid particle below y = 1 m
    double obstacleGap = 1e300; // m, smallest distance of a fluid particle to the obstacle box (inside: < 0)
    double runUp = 0, runUpTime = 0; // m, s: highest fluid particle within 1 m of the obstacle's front face
    double contactTime = -1;         // s, first time a fluid particle came within r0 of the obstacle
    bool massConserved = false;
};

DamBreakRun runDamBreak(const SeededCase<2>& c, double endTime, double check) {
    const ThreadCount one(1);
    CpuEngine<2> eng(c.settings);
    eng.setState(c.particles, TimeState{});
    const double mass0 = eng.diagnostics().fluidMass;
    DamBreakRun r;
    for (int k = 1; k * check <= endTime + 1e-9; ++k) {
        const AdvanceResult res = eng.advance(k * check, 1000000);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        if (res.fault)
            break;
        r.steps += res.steps;
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        r.maxSpeed = std::max(r.maxSpeed, eng.diagnostics().maxSpeed);
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] != ParticleKind::fluid)
                continue;
            const double x = ps.x[0][i], y = ps.x[1][i];
            r.minX = std::min(r.minX, x);
            r.maxX = std::max(r.maxX, x);
            r.minY = std::min(r.minY, y);
            if (y < 1.0)
                r.frontX = std::max(r.frontX, x);
            // signed distance to the box [20, 24] x [-inf, 4]: negative inside
            const double ox = std::max(20.0 - x, x - 24.0), oy = y - 4.0;
            const double gap = (ox > 0 && oy > 0) ? std::hypot(ox, oy) : std::max(ox, oy);
            r.obstacleGap = std::min(r.obstacleGap, gap);
            if (gap < c.settings.params.lj.r0 && r.contactTime < 0)
                r.contactTime = ts.time;
            if (x > 19 && x < 20 && y > r.runUp) {
                r.runUp = y;
                r.runUpTime = ts.time;
            }
            const bool bad = !(x > 0 && x < 32 && y > 0) || gap <= 0;
            if (bad && r.violations++ < 10)
                ADD_FAILURE() << "t = " << ts.time << " s: fluid particle id " << ps.id[i] << " at (" << x
                              << ", " << y << ") is outside the tank or inside the obstacle";
        }
    }
    r.massConserved = eng.diagnostics().fluidMass == mass0;
    std::printf(
        "dam break to %.2f s: %ld steps, fluid x in [%.4f, %.4f], min y %.4f, front (y < 1 m) at x = %.3f m, "
        "max speed %.2f m/s, closest approach to the obstacle %.4f m (first within r0 at %.3f s), run-up on "
        "its "
        "face %.3f m at %.3f s\n",
        endTime, r.steps, r.minX, r.maxX, r.minY, r.frontX, r.maxSpeed, r.obstacleGap, r.contactTime, r.runUp,
        r.runUpTime);
    return r;
}

} // namespace

// damBreakObstacle as shipped (dx = 0.125 m, 4096 fluid particles), 0.6 s: the column collapses against the
// back wall and the surge runs along the floor (front at about x = 11.7 m; the obstacle at 20 m is reached at
// about 1.1 s, see the coarse test below).
TEST(DamBreakObstacle, NoFluidParticleCrossesAWall) {
    const auto c = seedCaseInMemory<2>(test::sourceDir() / "cases" / "damBreakObstacle");
    const DamBreakRun r = runDamBreak(c, 0.6, 0.005);
    EXPECT_EQ(r.violations, 0);
    EXPECT_TRUE(r.massConserved);
    // only meaningful if the surge got going: the front has left the column (8 m) by more than 2 m
    EXPECT_GT(r.frontX, 10.0);
    EXPECT_LT(r.minX, 0.2); // fluid stays against the back wall (its first column sits at x = 0.125)
}

namespace {
// A scratch copy of a case directory, removed at the end.
struct ScratchCopy {
    std::filesystem::path dir;
    explicit ScratchCopy(const std::filesystem::path& from) {
        std::random_device rd;
        dir = std::filesystem::temp_directory_path() /
              ("sphFoam-long-" + std::to_string(rd()) + std::to_string(rd()));
        std::filesystem::create_directories(dir);
        std::filesystem::copy(from, dir, std::filesystem::copy_options::recursive);
    }
    ~ScratchCopy() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    void replace(const std::string& rel, const std::string& from, const std::string& to) const {
        std::ifstream in(dir / rel);
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        std::size_t pos = text.find(from);
        ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in " << rel;
        while (pos != std::string::npos) {
            text.replace(pos, from.size(), to);
            pos = text.find(from, pos + to.size());
        }
        std::ofstream(dir / rel, std::ios::trunc) << text;
    }
};
} // namespace

// The same tank and obstacle at half the resolution (dx = 0.25 m, 1024 fluid particles, boundary spacing and
// r0 scaled with dx), run to 2 s: the surge reaches the obstacle's face at about 1.3 s and runs up it.
TEST(DamBreakObstacle, CoarseSurgeRunsUpTheObstacleAndStaysOutOfIt) {
    ScratchCopy s(test::sourceDir() / "cases" / "damBreakObstacle");
    s.replace("system/seedDict", "dx: 0.125", "dx: 0.25");
    s.replace("system/seedDict", "min: [0.0625, 0.0625]", "min: [0.125, 0.125]");
    s.replace("system/seedDict", "max: [8.0625, 8.0625]", "max: [8.125, 8.125]");
    s.replace("system/seedDict", "spacing: 0.0625", "spacing: 0.125");
    s.replace("system/sphSchemes", "r0: 0.125", "r0: 0.25");
    const auto c = seedCaseInMemory<2>(s.dir);
    ASSERT_EQ(c.particles.countKind(ParticleKind::fluid), 1024u);
    ASSERT_NEAR(c.meta.fluidHeight, 8.0, 1e-12);
    const DamBreakRun r = runDamBreak(c, 2.0, 0.005);
    EXPECT_EQ(r.violations, 0);
    EXPECT_TRUE(r.massConserved);
    // the surge reached the obstacle (within the Lennard-Jones range of its face) and ran up the face
    EXPECT_LT(r.obstacleGap, c.settings.params.lj.r0);
    EXPECT_GT(r.runUp, 4.0);
}
