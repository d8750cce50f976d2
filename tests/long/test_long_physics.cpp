// Heavier physics checks on the CPU engine (label long): a tank of water at rest stays at rest with the
// hydrostatic bottom pressure, and no fluid particle crosses a wall or the obstacle during the dam break.
#include "case/ResolveTait.hpp"
#include "common/CaseFixture.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "seed/Seeder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace sph;

namespace {

// A 2D tank at rest, seeded in code exactly as sphSeed would seed it from a seedDict: water of width W and
// height H in a tank of width W (walls at x = 0 and x = W, floor at y = 0), fluid particles a spacing dx from
// every wall (the Monaghan 1994 / damBreakObstacle layout), Lennard-Jones boundary particles at dx/2, and the
// hydrostatic start P = rho0 g (H - y).
struct Tank {
    SeedDict sd;
    CaseDictionaries dicts;
    CaseMeta meta;
    ParticleSet<2> particles;
    EngineSettings<2> settings;
};

Tank makeTank(double dx, double width, double height, IntegratorType integrator = IntegratorType::predictorCorrector) {
    Tank t;
    t.sd.dimension = 2;
    t.sd.dx = dx;
    t.sd.domain.min = {-0.5, -0.5, 0};
    t.sd.domain.max = {width + 0.5, 2 * height + 0.5, 0};
    Box water;
    water.name = "water";
    water.min = {0.5 * dx, 0.5 * dx, 0};
    water.max = {width - 0.5 * dx, height + 0.5 * dx, 0};
    t.sd.fluidBlocks.push_back(water);
    BoundaryShape tank;
    tank.name = "tank";
    tank.type = BoundaryShape::Type::polyline;
    tank.spacing = 0.5 * dx;
    tank.points = {{0, 2 * height, 0}, {0, 0, 0}, {width, 0, 0}, {width, 2 * height, 0}};
    t.sd.boundaries.push_back(tank);
    t.sd.hydrostatic = true;

    // the dictionaries' defaults are those of damBreakObstacle (Monaghan 1994)
    t.dicts.transport = TransportProperties{};
    t.dicts.gravity = Gravity{};
    t.dicts.control.adjustTimeStep = true;
    t.dicts.control.maxCo = 0.2;
    t.dicts.control.deltaT = 1e-4;
    t.dicts.control.maxDeltaT = 1e-3;
    t.dicts.schemes = SphSchemes{};
    t.dicts.schemes.integrator = integrator;

    t.meta = seedMeta(t.sd);
    SeedCounts counts;
    t.particles = seedParticles<2>(t.sd, t.meta, resolveTait(t.dicts.transport, t.dicts.gravity, t.meta), 9.81, counts);
    t.settings = makeEngineSettings<2>(t.dicts, t.meta);
    return t;
}

// Bottom pressure estimate: the Tait pressure averaged over each initial row of fluid particles (rows by
// seeded id, so the same particles are followed), a least-squares line P(y) through the lowest rows, evaluated
// at the floor level meta.floorLevel. Columns next to the side walls are left out (their kernel is truncated
// sideways as well).
struct RowProfile {
    std::vector<double> y, p; // per row: mean y and mean P
};

RowProfile rowProfile(const ParticleSet<2>& ps, const ParticleSet<2>& seed, const TaitParams<double>& eos, double dx,
                      double width) {
    std::map<long, std::pair<double, double>> sum; // row -> (sum y, sum P)
    std::map<long, int> count;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::fluid) continue;
        const double x0 = seed.x[0][i];
        if (x0 < 2.5 * dx || x0 > width - 2.5 * dx) continue;
        const long row = std::lround(seed.x[1][i] / dx);
        sum[row].first += ps.x[1][i];
        sum[row].second += taitPressure(eos, ps.rho[i]);
        ++count[row];
    }
    RowProfile r;
    for (auto& [row, s] : sum) {
        r.y.push_back(s.first / count[row]);
        r.p.push_back(s.second / count[row]);
    }
    return r;
}

double extrapolate(const RowProfile& r, int rows, double y0) {
    double sy = 0, sp = 0, syy = 0, syp = 0;
    for (int k = 0; k < rows; ++k) {
        sy += r.y[k];
        sp += r.p[k];
        syy += r.y[k] * r.y[k];
        syp += r.y[k] * r.p[k];
    }
    const double n = rows, slope = (n * syp - sy * sp) / (n * syy - sy * sy);
    return sp / n + slope * (y0 - sy / n);
}

struct TankRun {
    double maxSpeedEver = 0, maxSpeedLate = 0;   // m/s, over the whole run and over its last 0.5 s
    double pBottomEnd = 0, pBottomLateMean = 0;  // Pa, extrapolated to the floor level
    double pBottomRowEnd = 0;                    // Pa, mean P of the bottom row, plus rho0 g (y_row - floor)
    double slopeEnd = 0;                         // Pa/m, dP/dy from the row profile
    double rhoMinEnd = 0, rhoMaxEnd = 0;
    double crossing = 0;                         // m, deepest penetration of a fluid particle past a wall
};

TankRun runTank(const Tank& t, double endTime, bool verbose) {
    CpuEngine<2> eng(t.settings);
    eng.setState(t.particles, TimeState{});
    const auto& eos = t.settings.params.eos;
    const double g = 9.81, H = t.meta.fluidHeight, floor = t.meta.floorLevel;
    const double width = t.sd.fluidBlocks[0].max[0] + 0.5 * t.sd.dx;
    TankRun out;
    double lateSum = 0;
    int lateN = 0;
    const double sample = 0.02;
    for (int k = 1; k * sample <= endTime + 1e-9; ++k) {
        const double tNow = k * sample;
        const AdvanceResult res = eng.advance(tNow, 1000000);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        if (res.fault) break;
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        const Diagnostics d = eng.diagnostics();
        out.maxSpeedEver = std::max(out.maxSpeedEver, d.maxSpeed);
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == ParticleKind::fluid)
                out.crossing = std::max({out.crossing, -ps.x[0][i], ps.x[0][i] - width, -ps.x[1][i]});
        const RowProfile r = rowProfile(ps, t.particles, eos, t.sd.dx, width);
        const double pb = extrapolate(r, 4, floor);
        if (tNow > endTime - 0.5 + 1e-9) {
            out.maxSpeedLate = std::max(out.maxSpeedLate, d.maxSpeed);
            lateSum += pb;
            ++lateN;
        }
        out.pBottomEnd = pb;
        out.pBottomRowEnd = r.p[0] + eos.rho0 * g * (r.y[0] - floor);
        out.slopeEnd = (r.p[3] - r.p[0]) / (r.y[3] - r.y[0]);
        out.rhoMinEnd = d.minRho;
        out.rhoMaxEnd = d.maxRho;
        if (verbose && k % 5 == 0)
            std::printf("  t = %.2f s  steps %ld  dt %.3g  maxSpeed %.4f m/s  P_bottom %.1f Pa (%.3f of rho0 g H)"
                        "  row0 P %.1f at y %.4f  dP/dy %.1f\n",
                        tNow, long(ts.step), ts.deltaT, d.maxSpeed, pb, pb / (eos.rho0 * g * H), r.p[0], r.y[0],
                        out.slopeEnd);
    }
    out.pBottomLateMean = lateN ? lateSum / lateN : 0;
    return out;
}

} // namespace

// A tank at rest: 2D, dx = 0.05 m, water 1 m wide and 0.6 m high (19 x 12 particles) in a 1 m tank, the
// damBreakObstacle physics (Gaussian kernel h = 1.3 dx, c0^2 = 200 g H, alpha = 0.01, XSPH 0.5, Lennard-Jones
// walls D = 5 g H), hydrostatic start, 2 s of simulated time.
//  - the fluid stays at rest: max speed < 0.05 sqrt(gH) over the whole run (measured: see the report);
//  - the bottom pressure, extrapolated to the floor level from the lowest rows, settles within 2 % of
//    rho0 g H (time mean over the last 0.5 s and the final value).
TEST(TankAtRest, StaysAtRestWithHydrostaticBottomPressure) {
    for (auto integ : {IntegratorType::predictorCorrector, IntegratorType::leapfrog}) {
        SCOPED_TRACE("integrator " + std::to_string(int(integ)));
        const Tank t = makeTank(0.05, 1.0, 0.6, integ);
        ASSERT_EQ(t.particles.countKind(ParticleKind::fluid), 19u * 12u);
        ASSERT_NEAR(t.meta.fluidHeight, 0.6, 1e-12);
        const double g = 9.81, H = t.meta.fluidHeight, rhoGH = t.settings.params.eos.rho0 * g * H;
        const double sqrtGH = std::sqrt(g * H);
        std::printf("tank at rest, integrator %d: sqrt(gH) = %.4f m/s, rho0 g H = %.1f Pa\n", int(integ), sqrtGH, rhoGH);
        const TankRun r = runTank(t, 2.0, true);
        std::printf("  max speed %.4f m/s = %.4f sqrt(gH) (last 0.5 s: %.4f sqrt(gH)); P_bottom end %.4f, "
                    "late mean %.4f, bottom-row estimate %.4f of rho0 g H; rho in [%.3f, %.3f]; wall crossing %.3g m\n",
                    r.maxSpeedEver, r.maxSpeedEver / sqrtGH, r.maxSpeedLate / sqrtGH, r.pBottomEnd / rhoGH,
                    r.pBottomLateMean / rhoGH, r.pBottomRowEnd / rhoGH, r.rhoMinEnd, r.rhoMaxEnd, r.crossing);
        EXPECT_LT(r.maxSpeedEver, 0.05 * sqrtGH);
        EXPECT_LT(r.maxSpeedLate, 0.02 * sqrtGH);
        EXPECT_NEAR(r.pBottomLateMean / rhoGH, 1.0, 0.02);
        EXPECT_NEAR(r.pBottomEnd / rhoGH, 1.0, 0.02);
        EXPECT_LE(r.crossing, 0.0);
    }
}
