// Heavier physics checks on the CPU engine (label long): a tank of water at rest settles with a hydrostatic
// bulk with Lennard-Jones walls, and meets the strict rest and wall-pressure criteria with dynamic boundary
// particles. The dam-break checks are in test_long_dam_break.cpp.
#include "../common/CaseFixture.hpp"
#include "../common/ThreadCount.hpp"
#include "case/ResolveTait.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "post/ShepardInterpolation.hpp"
#include "seed/Seeder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

using namespace sph;
using sph::test::ThreadCount;

namespace {

// A 2D tank at rest, seeded in code exactly as sphSeed would seed it from a seedDict: water of width W and
// height H in a tank of width W (walls at x = 0 and x = W, floor at y = 0), fluid particles a spacing dx from
// every wall (the Monaghan 1994 / damBreakObstacle layout), and the hydrostatic start P = rho0 g (H - y).
// Two wall models:
//  - lennardJones: the damBreakObstacle physics (Gaussian kernel h = 1.3 dx, c0^2 = 200 g H, alpha = 0.01,
//    XSPH 0.5, predictor-corrector or leapfrog), one line of Lennard-Jones boundary particles at dx/2;
//  - dynamic: the cases/hydrostaticTank physics (Wendland C2 with h = 2 dx, c0^2 = 200 g H, alpha = 0.01, no
//    XSPH, fourtakas2019 delta-SPH with delta = 0.1, symplectic), dynamic boundary particles (DBC) in an
//    open-top box of 3 layers at spacing dx grown outward, with the hydrostatic profile continued into them.
struct Tank {
    SeedDict sd;
    CaseDictionaries dicts;
    CaseMeta meta;
    ParticleSet<2> particles;
    EngineSettings<2> settings;
};

enum class Walls { lennardJones, dynamic };

Tank makeTank(double dx, double width, double height,
              IntegratorType integrator = IntegratorType::predictorCorrector,
              Walls walls = Walls::lennardJones) {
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
    if (walls == Walls::lennardJones) {
        tank.type = BoundaryShape::Type::polyline;
        tank.spacing = 0.5 * dx;
        tank.points = {{0, 2 * height, 0}, {0, 0, 0}, {width, 0, 0}, {width, 2 * height, 0}};
    } else {
        tank.type = BoundaryShape::Type::box;
        tank.box.min = {0, 0, 0};
        tank.box.max = {width, 2 * height, 0};
        tank.openTop = true;
        tank.spacing = dx;
        tank.layers = 3;
        tank.layerSide = BoundaryShape::LayerSide::outside;
        t.sd.hydrostaticBoundaries = true;
    }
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
    if (walls == Walls::dynamic) {
        t.dicts.schemes.kernel = KernelType::wendlandC2;
        t.dicts.schemes.hOverDx = 2.0;
        t.dicts.schemes.xsphEpsilon = 0;
        t.dicts.schemes.boundaryType = BoundaryType::dynamic;
        t.dicts.schemes.densityDiffusion = DensityDiffusionType::fourtakas2019;
        t.dicts.schemes.densityDiffusionDelta = 0.1;
    }

    t.meta = seedMeta(t.sd);
    SeedCounts counts;
    t.particles =
        seedParticles<2>(t.sd, t.meta, resolveTait(t.dicts.transport, t.dicts.gravity, t.meta), 9.81, counts);
    t.settings = makeEngineSettings<2>(t.dicts, t.meta);
    return t;
}

// Pressure measurements, all over the interior columns (initial x more than 2.5 dx from the side walls, whose
// kernels are truncated sideways too), rows followed by seeded id:
//  - the row profile: mean y and mean Tait pressure of each initial row of fluid particles;
//  - the bulk fit: a least-squares line P(y) through the rows at least one kernel radius above the floor
//  level
//    and 1.5 dx below the free surface, evaluated at the floor level meta.floorLevel;
//  - the bottom-row estimate: the mean pressure of the lowest row plus rho0 g (y_row - floorLevel);
//  - the Shepard estimate: FluidInterpolator (post/ShepardInterpolation.hpp, fluid particles only) at one
//    interpolation-kernel radius above the floor level, where its support lies wholly in the water, averaged
//    over x in [W/4, 3W/4] and extrapolated to the floor with rho0 g times that radius (at the floor level
//    itself the Shepard sum has water on one side only and reads the pressure of a point about h higher: 3-5
//    % low here).
struct RowProfile {
    std::vector<long> row;
    std::vector<double> y, p; // per row: mean y and mean P
};

RowProfile rowProfile(const ParticleSet<2>& ps, const ParticleSet<2>& seed, const TaitParams<double>& eos,
                      double dx, double width) {
    std::map<long, std::pair<double, double>> sum; // row -> (sum y, sum P)
    std::map<long, int> count;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::fluid)
            continue;
        const double x0 = seed.x[0][i];
        if (x0 < 2.5 * dx || x0 > width - 2.5 * dx)
            continue;
        const long row = std::lround(seed.x[1][i] / dx);
        sum[row].first += ps.x[1][i];
        sum[row].second += taitPressure(eos, ps.rho[i]);
        ++count[row];
    }
    RowProfile r;
    for (auto& [row, s] : sum) {
        r.row.push_back(row);
        r.y.push_back(s.first / count[row]);
        r.p.push_back(s.second / count[row]);
    }
    return r;
}

// Least-squares line through the rows with seeded y in [yLo, yHi]: returns (slope, value at y0).
std::pair<double, double> fitRows(const RowProfile& r, double dx, double yLo, double yHi, double y0) {
    double sy = 0, sp = 0, syy = 0, syp = 0;
    int n = 0;
    for (std::size_t k = 0; k < r.y.size(); ++k) {
        const double yseed = r.row[k] * dx;
        if (yseed < yLo || yseed > yHi)
            continue;
        sy += r.y[k];
        sp += r.p[k];
        syy += r.y[k] * r.y[k];
        syp += r.y[k] * r.p[k];
        ++n;
    }
    const double slope = (n * syp - sy * sp) / (n * syy - sy * sy);
    return {slope, sp / n + slope * (y0 - sy / n)};
}

struct TankRun {
    double maxSpeedEver = 0;                   // m/s, over the whole run
    double maxSpeedLate = 0, rmsSpeedLate = 0; // m/s, largest max and rms speed over the last 0.5 s
    RowProfile lateProfile;                    // time mean over the last 0.5 s
    double bulkSlope = 0, pBulkFloor = 0;      // Pa/m, Pa: bulk fit of the late profile
    double pBottomRow = 0;                     // Pa: bottom-row estimate of the late profile
    double pShepard = 0;                       // Pa: Shepard estimate, time mean over the last 0.5 s
    double crossing = -1e300; // m, deepest position of a fluid particle past a wall (<= 0: none)
    double massDrift = 0;     // -, |M(end) - M(0)| / M(0) of the fluid
};

TankRun runTank(const Tank& t, double endTime) {
    const ThreadCount one(1);
    CpuEngine<2> eng(t.settings);
    eng.setState(t.particles, TimeState{});
    const auto& eos = t.settings.params.eos;
    const double g = 9.81, dx = t.sd.dx, floor = t.meta.floorLevel, surface = floor + t.meta.fluidHeight;
    const double width = t.sd.fluidBlocks[0].max[0] + 0.5 * dx;
    TankRun out;
    const double mass0 = eng.diagnostics().fluidMass;
    int lateN = 0;
    const double sample = 0.02, lateFrom = endTime - 0.5;
    for (int k = 1; k * sample <= endTime + 1e-9; ++k) {
        const double tNow = k * sample;
        const AdvanceResult res = eng.advance(tNow, 1000000);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        if (res.fault)
            break;
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        const Diagnostics d = eng.diagnostics();
        out.maxSpeedEver = std::max(out.maxSpeedEver, d.maxSpeed);
        double v2 = 0;
        std::size_t nf = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.kind[i] == ParticleKind::fluid) {
                out.crossing = std::max({out.crossing, -ps.x[0][i], ps.x[0][i] - width, -ps.x[1][i]});
                v2 += ps.v[0][i] * ps.v[0][i] + ps.v[1][i] * ps.v[1][i];
                ++nf;
            }
        if (tNow < lateFrom + 1e-9)
            continue;
        out.maxSpeedLate = std::max(out.maxSpeedLate, d.maxSpeed);
        out.rmsSpeedLate = std::max(out.rmsSpeedLate, std::sqrt(v2 / double(nf)));
        const RowProfile r = rowProfile(ps, t.particles, eos, dx, width);
        if (lateN == 0) {
            out.lateProfile = r;
        } else {
            for (std::size_t q = 0; q < r.y.size(); ++q) {
                out.lateProfile.y[q] += r.y[q];
                out.lateProfile.p[q] += r.p[q];
            }
        }
        const FluidInterpolator<2> interp(ps, kInterpolationHOverDx * dx);
        const std::vector<double> pr = particlePressures(ps, eos);
        double sp = 0;
        int ns = 0;
        const double yProbe = floor + interp.radius();
        for (double x = 0.25 * width; x <= 0.75 * width + 1e-9; x += 0.5 * dx, ++ns)
            sp += interp.interpolate({x, yProbe}, pr).value + eos.rho0 * g * (yProbe - floor);
        out.pShepard += sp / ns;
        ++lateN;
    }
    out.massDrift = std::abs(eng.diagnostics().fluidMass - mass0) / mass0;
    if (lateN == 0)
        return out;
    for (std::size_t q = 0; q < out.lateProfile.y.size(); ++q) {
        out.lateProfile.y[q] /= lateN;
        out.lateProfile.p[q] /= lateN;
    }
    out.pShepard /= lateN;
    const double radius = t.settings.params.kernel.radius;
    std::tie(out.bulkSlope, out.pBulkFloor) =
        fitRows(out.lateProfile, dx, floor + radius, surface - 1.5 * dx, floor);
    out.pBottomRow = out.lateProfile.p[0] + eos.rho0 * g * (out.lateProfile.y[0] - floor);
    return out;
}

void printTank(const char* what, const Tank& t, const TankRun& r) {
    const double g = 9.81, H = t.meta.fluidHeight, rhoGH = t.settings.params.eos.rho0 * g * H;
    const double sqrtGH = std::sqrt(g * H), surface = t.meta.floorLevel + H;
    std::printf(
        "tank at rest (%s): sqrt(gH) = %.4f m/s, rho0 g H = %.1f Pa\n"
        "  max speed %.4f sqrt(gH) over the run, %.4f over the last 0.5 s (rms %.4f); wall crossing %.3g m\n"
        "  floor pressure / rho0 g H: bulk fit %.4f (dP/dy = %.4f rho0 g), bottom row %.4f, Shepard %.4f\n"
        "  late row profile (row: y, P / rho0 g (H - y)):",
        what, sqrtGH, rhoGH, r.maxSpeedEver / sqrtGH, r.maxSpeedLate / sqrtGH, r.rmsSpeedLate / sqrtGH,
        r.crossing, r.pBulkFloor / rhoGH, r.bulkSlope / (t.settings.params.eos.rho0 * g),
        r.pBottomRow / rhoGH, r.pShepard / rhoGH);
    for (std::size_t q = 0; q < r.lateProfile.y.size(); ++q)
        std::printf("%s %ld: %.4f %.3f", q % 4 ? "," : "\n   ", r.lateProfile.row[q], r.lateProfile.y[q],
                    r.lateProfile.p[q] / (t.settings.params.eos.rho0 * g * (surface - r.lateProfile.y[q])));
    std::printf("\n");
}

} // namespace

// A tank at rest: 2D, dx = 0.05 m, water 1 m wide and 0.6 m high (19 x 12 particles) in a 1 m tank, the
// damBreakObstacle physics (Gaussian kernel h = 1.3 dx, c0^2 = 200 g H, alpha = 0.01, XSPH 0.5, Lennard-Jones
// walls D = 5 g H, r0 = dx), hydrostatic start, 2 s of simulated time, both integrators.
//
// What holds with the Monaghan 1994 boundary (measured, predictor-corrector / leapfrog):
//  - no fluid particle crosses a wall;
//  - the bulk (rows more than one kernel radius from the floor) is hydrostatic: the late-time pressure
//  profile
//    has dP/dy = -1.006 / -1.025 rho0 g and extrapolates to 1.003 / 1.014 rho0 g H at the floor (bound: 2 %,
//    slope 5 %);
//  - the initial transient decays (slowly: alpha = 0.01): over the last 0.5 s, sampled every 0.02 s, the rms
//    speed stays below 0.030 / 0.023 sqrt(gH) (bound 0.05) and the largest particle speed below 0.090 / 0.075
//    sqrt(gH) (bound 0.15, and less than half the 0.30 sqrt(gH) peak of the transient at t = 0.1 s).
// What does not hold (see StrictRestAndWallPressure below, which uses dynamic boundary particles): the rows
// within one kernel radius of the floor do not carry the hydrostatic pressure, and the start is not an
// equilibrium.
TEST(TankAtRest, BulkHydrostaticAndSettling) {
    for (auto integ : {IntegratorType::predictorCorrector, IntegratorType::leapfrog}) {
        SCOPED_TRACE("integrator " + std::to_string(int(integ)));
        const Tank t = makeTank(0.05, 1.0, 0.6, integ);
        ASSERT_EQ(t.particles.countKind(ParticleKind::fluid), 19u * 12u);
        ASSERT_NEAR(t.meta.fluidHeight, 0.6, 1e-12);
        const double g = 9.81, rho0 = t.settings.params.eos.rho0, rhoGH = rho0 * g * t.meta.fluidHeight;
        const double sqrtGH = std::sqrt(g * t.meta.fluidHeight);
        const TankRun r = runTank(t, 2.0);
        printTank(integ == IntegratorType::leapfrog ? "leapfrog" : "predictorCorrector", t, r);
        EXPECT_LE(r.crossing, 0.0);
        EXPECT_NEAR(r.bulkSlope / (-rho0 * g), 1.0, 0.05);
        EXPECT_NEAR(r.pBulkFloor / rhoGH, 1.0, 0.02);
        EXPECT_LT(r.rmsSpeedLate, 0.05 * sqrtGH);
        EXPECT_LT(r.maxSpeedLate, 0.15 * sqrtGH);
        EXPECT_LT(r.maxSpeedLate, 0.5 * r.maxSpeedEver); // it did settle from the start-up transient
    }
}

// The criteria for the tank at rest: the speeds stay small against sqrt(gH) (max speed < 0.05
// sqrt(gH) throughout) and the bottom pressure settles within 2 % of rho0 g H (bottom-row mean extrapolated
// to the floor level, and the Shepard interpolation one kernel radius above the floor extrapolated to it),
// with no fluid particle crossing a wall and the fluid mass kept (< 0.1 %).
//
// The Lennard-Jones boundary cannot meet them (measured with makeTank(..., lennardJones), predictor-corrector
// / leapfrog: max speed 0.30 / 0.30 sqrt(gH) at t = 0.1 s; floor pressure from the bottom row 1.89 / 1.81
// rho0 g H, the bottom row compressed to ~1.9 x its hydrostatic pressure and the second row rarefied to ~0.7
// x, the same at dx = 0.025 m, so not resolution; the Shepard estimate, 0.997 / 1.012, holds because it
// samples the bulk one interpolation radius above the floor; at the floor level itself it read 1.67). Cause:
// Lennard-Jones boundary particles take no part in the SPH sums, so next to a wall the kernel support is cut
// (Shepard sum 0.71 on the bottom row) and the symmetric pressure term -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2)
// grad W_ij keeps a part -2 (P_i/rho_i) sum_j (m_j/rho_j) grad W_ij that does not vanish: at t = 0 the bottom
// row is accelerated at -92 m/s^2 (9.4 g) into the floor while the Lennard-Jones force is zero at r = r0 =
// dx; the near-wall layers rearrange until the truncated-kernel force is balanced. A property of the Monaghan
// 1994 boundary, not of the implementation (BulkHydrostaticAndSettling keeps the Lennard-Jones checks that do
// hold).
//
// So this test uses dynamic boundary particles (DBC, Crespo et al. 2007), which enter the SPH sums: three
// layers fill the kernel support behind the wall surface and carry the hydrostatic density from the start
// (see makeTank). Same tank (dx = 0.05 m, 19 x 12 fluid particles), 2 s, the symplectic and the
// predictor-corrector schemes (at rest, without XSPH, they agree to the 4 digits printed). Measured: max
// speed 0.015 sqrt(gH) over the run (the start-up transient at the free-surface corners), 0.0020 over the
// last 0.5 s (rms 0.0006); bottom row 1.0081 rho0 g H, Shepard 1.0077, bulk fit 0.9994 (dP/dy = -0.991 rho0
// g); every row below the top two within 0.9 % of rho0 g (H - y); mass exact; no wall crossing. About 45 s
// per scheme on one core.
TEST(TankAtRest, StrictRestAndWallPressure) {
    for (auto integ : {IntegratorType::symplectic, IntegratorType::predictorCorrector}) {
        SCOPED_TRACE("integrator " + std::to_string(int(integ)));
        const Tank t = makeTank(0.05, 1.0, 0.6, integ, Walls::dynamic);
        ASSERT_EQ(t.particles.countKind(ParticleKind::fluid), 19u * 12u);
        const double rhoGH = t.settings.params.eos.rho0 * 9.81 * t.meta.fluidHeight;
        const TankRun r = runTank(t, 2.0);
        printTank(integ == IntegratorType::symplectic ? "DBC, symplectic" : "DBC, predictorCorrector", t, r);
        EXPECT_LE(r.crossing, 0.0);
        EXPECT_LT(r.maxSpeedEver, 0.05 * std::sqrt(9.81 * t.meta.fluidHeight));
        EXPECT_NEAR(r.pBottomRow / rhoGH, 1.0, 0.02);
        EXPECT_NEAR(r.pShepard / rhoGH, 1.0, 0.02);
        EXPECT_LT(r.massDrift, 1e-3);
    }
}
