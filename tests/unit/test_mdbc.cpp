// mDBC (English et al. 2022): the ghost-node extrapolation of physics/Mdbc.hpp and a tank at rest on the CPU
// engine. The ghost nodes, the reader keys and the engine's checks are in test_mdbc_ghosts.cpp.
#include "case/ResolveTait.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "physics/Mdbc.hpp"
#include "run/CaseSetup.hpp"
#include "seed/Seeder.hpp"
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <random>
#include <vector>

using namespace sph;

namespace {

struct Neighbour {
    std::vector<double> x; // D components
    double m, rho;
};

// A jittered lattice of spacing dx filling the half-space y > 0 within reach of the ghost (its support is cut
// by the plane y = 0), with masses of the volume dx^D and densities rho(x) = rho(x) of the given field.
template <int D, class Field>
std::vector<Neighbour> halfSpace(double dx, const Vec<D, double>& xg, double reach, Field rho,
                                 unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    std::vector<Neighbour> out;
    const int n = int(std::ceil(reach / dx)) + 2;
    const int kmax = D == 3 ? n : 0;
    for (int k = -kmax; k <= kmax; ++k)
        for (int j = 0; j <= 2 * n; ++j)
            for (int i = -n; i <= n; ++i) {
                Neighbour p;
                const int idx[3] = {i, j, k};
                p.x.resize(D);
                for (int a = 0; a < D; ++a)
                    p.x[a] = (a == 1 ? (j + 0.5) * dx : xg[a] + idx[a] * dx) + jitter(gen);
                p.rho = rho(p.x);
                p.m = p.rho * std::pow(dx, D) * (1 + 0.1 * jitter(gen) / dx); // volumes need not be equal
                out.push_back(p);
            }
    return out;
}

template <int D>
GhostMoments<D, double> moments(const KernelParams<double>& k, const Vec<D, double>& xg,
                                const std::vector<Neighbour>& nb) {
    GhostMoments<D, double> acc{};
    for (const auto& p : nb) {
        Vec<D, double> xj;
        for (int a = 0; a < D; ++a)
            xj[a] = p.x[a];
        accumulateGhostMoments(k, xg, xj, p.m, p.rho, acc);
    }
    return acc;
}

MdbcParams<double> mdbcParams(double rho0) {
    return MdbcParams<double>{rho0};
}

template <int D> void checkLinearField(KernelType type) {
    const double dx = 0.01, h = 1.5 * dx;
    const KernelParams<double> k = makeKernelParams<D, double>(type, h);
    // the ghost of an innermost-layer particle: dx/2 above the interface y = 0 and a little off the lattice
    Vec<D, double> xg, xb;
    for (int a = 0; a < D; ++a)
        xg[a] = 0.013 + 0.001 * a;
    xg[1] = 0.5 * dx + 0.0013;
    xb = xg;
    xb[1] = -xg[1];                                 // its mirror below the interface
    double gradient[3] = {3000.0, -5000.0, 1700.0}; // kg/m^4
    auto field = [&](const std::vector<double>& x) {
        double r = 1000;
        for (int a = 0; a < D; ++a)
            r += gradient[a] * (x[a] - xg[a]);
        return r;
    };
    const auto nb = halfSpace<D>(dx, xg, k.radius, field, 7u + D);
    const GhostMoments<D, double> acc = moments<D>(k, xg, nb);
    double exact = 1000;
    for (int a = 0; a < D; ++a)
        exact += gradient[a] * (xb[a] - xg[a]);
    ASSERT_GT(exact, 1000);
    const double rhoB = mdbcBoundaryDensity(acc, xg, xb, mdbcParams(900));
    EXPECT_NEAR(rhoB, exact, 1e-10 * exact) << "D = " << D << ", kernel " << int(type);
    // the Shepard value alone is first-order wrong here (one-sided support): the correction is what fixes it
    const double shepard = acc.b[0] / acc.a[0][0];
    EXPECT_GT(std::abs(shepard - exact), 1.0);
}

} // namespace

TEST(Mdbc, ReproducesLinearDensityOnTruncatedSupport2D) {
    checkLinearField<2>(KernelType::wendlandC2);
    checkLinearField<2>(KernelType::gaussian);
    checkLinearField<2>(KernelType::cubicSpline);
}

TEST(Mdbc, ReproducesLinearDensityOnTruncatedSupport3D) {
    checkLinearField<3>(KernelType::wendlandC2);
    checkLinearField<3>(KernelType::gaussian);
}

TEST(Mdbc, FallsBackToShepardAndRho0) {
    const double dx = 0.01;
    const KernelParams<double> k = makeKernelParams<2, double>(KernelType::wendlandC2, 1.5 * dx);
    const Vec<2, double> xg{{0, 0.005}}, xb{{0, -0.005}};
    // two neighbours on a line through the ghost: the 3x3 system is singular (rank 2)
    std::vector<Neighbour> nb = {{{0.004, 0.005}, 1.0e-1 * 1.02, 1020},
                                 {{-0.008, 0.005}, 1.0e-1 * 1.01, 1010}};
    GhostMoments<2, double> acc = moments<2>(k, xg, nb);
    const double shepard = acc.b[0] / acc.a[0][0];
    EXPECT_GT(shepard, 1010);
    EXPECT_LT(shepard, 1020);
    EXPECT_DOUBLE_EQ(mdbcBoundaryDensity(acc, xg, xb, mdbcParams(1000)), shepard);
    // a full, regular support with an absurd determinant limit takes the Shepard value too
    auto field = [](const std::vector<double>& x) { return 1015 + 2000 * x[1]; };
    std::vector<Neighbour> full = halfSpace<2>(dx, xg, k.radius, field, 3u);
    for (auto& p : full)
        p.x[1] -= 0.03; // the ghost now well inside the lattice
    for (auto& p : full)
        p.rho = field(p.x), p.m = p.rho * dx * dx;
    acc = moments<2>(k, xg, full);
    MdbcParams<double> strict = mdbcParams(1000);
    strict.determinantLimit = 1e30;
    EXPECT_DOUBLE_EQ(mdbcBoundaryDensity(acc, xg, xb, strict), acc.b[0] / acc.a[0][0]);
    EXPECT_NEAR(mdbcBoundaryDensity(acc, xg, xb, mdbcParams(1000)), field({0, xb[1]}), 1e-9);
    // no fluid within the support of the ghost: rho0; and a kernel sum at or below kernelSumLimit: rho0
    GhostMoments<2, double> none{};
    EXPECT_EQ(mdbcBoundaryDensity(none, xg, xb, mdbcParams(1000)), 1000);
    std::vector<Neighbour> far = {{{0.05, 0.005}, 0.1, 1100}};
    EXPECT_EQ(mdbcBoundaryDensity(moments<2>(k, xg, far), xg, xb, mdbcParams(1000)), 1000);
    acc = moments<2>(k, xg, nb);
    MdbcParams<double> sparse = mdbcParams(1000);
    sparse.kernelSumLimit = acc.a[0][0];
    EXPECT_EQ(mdbcBoundaryDensity(acc, xg, xb, sparse), 1000);
    // a field that extrapolates below rho0 at the wall is floored at rho0
    auto falling = [](const std::vector<double>& x) { return 1000.5 + 2000 * x[1]; };
    std::vector<Neighbour> fall = halfSpace<2>(dx, xg, k.radius, falling, 5u);
    EXPECT_LT(falling({0, xb[1]}), 1000);
    EXPECT_EQ(mdbcBoundaryDensity(moments<2>(k, xg, fall), xg, xb, mdbcParams(1000)), 1000);
}

// Between |det| = L and 2L the wall density is blended from the Shepard value into the extrapolation, so it
// has no jump at L: a round-off change of det there must not flip the wall particle between two densities.
// A diagonal system diag(1, d, 1) has det = d; b chosen so that the gradient is (0, -2000) kg/m^4 whatever d,
// so Shepard gives 1010 and the extrapolation 0.01 m below the ghost 1030 kg/m^3.
TEST(Mdbc, BlendsContinuouslyFromShepardIntoTheExtrapolation) {
    const Vec<2, double> xg{{0, 0.005}}, xb{{0, -0.005}};
    const MdbcParams<double> p = mdbcParams(1000); // determinantLimit L = 1e-3
    ASSERT_EQ(p.determinantLimit, 1e-3);
    auto rhoAt = [&](double d, const MdbcParams<double>& params) {
        GhostMoments<2, double> acc{};
        acc.a[0][0] = 1, acc.a[1][1] = d, acc.a[2][2] = 1;
        acc.b[0] = 1010, acc.b[1] = 0, acc.b[2] = -2000;
        return mdbcBoundaryDensity(acc, xg, xb, params);
    };
    EXPECT_DOUBLE_EQ(rhoAt(0.5e-3, p), 1010);  // below L: Shepard
    EXPECT_DOUBLE_EQ(rhoAt(1.0e-3, p), 1010);  // at L: still Shepard, the ramp starts from it
    EXPECT_NEAR(rhoAt(1.5e-3, p), 1020, 1e-9); // half way
    EXPECT_NEAR(rhoAt(2.0e-3, p), 1030, 1e-9); // from 2L: the extrapolation
    EXPECT_NEAR(rhoAt(0.5, p), 1030, 1e-9);
    // no step anywhere across the ramp: 20 kg/m^3 over a width L, so at most 20 * step / L between samples
    const double step = 1e-3 / 1000;
    double worst = 0;
    for (double d = 0.8e-3; d < 2.2e-3; d += step)
        worst = std::max(worst, std::abs(rhoAt(d + step, p) - rhoAt(d, p)));
    EXPECT_LT(worst, 20 * step / 1e-3 * 1.001);
    // a limit of 0 keeps the plain extrapolation for every regular system
    MdbcParams<double> none = p;
    none.determinantLimit = 0;
    EXPECT_NEAR(rhoAt(1e-6, none), 1030, 1e-9);
}

// ---------------------------------------------------------------------------------------------------------
// A tank at rest on the CPU engine

namespace {

// Water W wide and H deep in an open box of 3 layers of boundary particles at spacing dx (innermost layer on
// x = 0, x = W, y = 0, so the wall surfaces are dx/2 inside them and the fluid's first row dx from them), the
// physics of cases/hydrostaticTank with h = 1.5 dx (Wendland C2, delta-SPH of Fourtakas et al. 2019, no XSPH,
// symplectic), hydrostatic start of fluid and walls.
SeededCase<2> restingTank(double dx, double width, double height, BoundaryType walls, bool hydrostaticWalls) {
    SeedDict sd;
    sd.dimension = 2;
    sd.dx = dx;
    sd.domain.min = {-0.5, -0.5, 0};
    sd.domain.max = {width + 0.5, 2 * height + 0.5, 0};
    Box water;
    water.min = {0.5 * dx, 0.5 * dx, 0};
    water.max = {width - 0.5 * dx, height + 0.5 * dx, 0};
    sd.fluidBlocks.push_back(water);
    BoundaryShape tank;
    tank.name = "tank";
    tank.type = BoundaryShape::Type::box;
    tank.box.min = {0, 0, 0};
    tank.box.max = {width, 2 * height, 0};
    tank.openTop = true;
    tank.spacing = dx;
    tank.layers = 3;
    tank.layerSide = BoundaryShape::LayerSide::outside;
    sd.boundaries.push_back(tank);
    sd.hydrostaticBoundaries = hydrostaticWalls;
    SeededCase<2> c;
    c.dicts.control.adjustTimeStep = true;
    c.dicts.control.maxCo = 0.2;
    c.dicts.control.deltaT = 1e-4;
    c.dicts.control.maxDeltaT = 1e-3;
    c.dicts.schemes.integrator = IntegratorType::symplectic;
    c.dicts.schemes.kernel = KernelType::wendlandC2;
    c.dicts.schemes.hOverDx = 1.5;
    c.dicts.schemes.xsphEpsilon = 0;
    c.dicts.schemes.boundaryType = walls;
    c.dicts.schemes.densityDiffusion = DensityDiffusionType::fourtakas2019;
    c.meta = seedMeta(sd);
    SeedCounts counts;
    c.particles =
        seedParticles<2>(sd, c.meta, resolveTait(c.dicts.transport, c.dicts.gravity, c.meta), 9.81, counts);
    c.settings = makeEngineSettings<2>(c.dicts, c.meta);
    attachBoundaryGhosts<2>(c.settings, sd, c.particles);
    return c;
}

struct RestResult {
    double gap = 0; // m, mean height of the lowest fluid row above the floor surface (seeded: dx/2)
    double pFloor =
        0; // Pa, the lowest row's mean pressure plus rho0 g times its height above the floor surface
    double pWall = 0;    // Pa, mean Tait pressure of the innermost floor layer (y = 0), interior columns
    double maxSpeed = 0; // m/s, over the run
};

// Time means over the second half of the run, interior columns only (more than 2.5 dx from the side walls).
RestResult runRest(const SeededCase<2>& c, double endTime) {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1); // small: one thread is faster than a shared team (test_long_physics.cpp)
    CpuEngine<2> eng(c.settings);
    eng.setState(c.particles, TimeState{});
    const double dx = c.meta.dx, floor = c.meta.floorLevel;
    const auto& eos = c.settings.params.eos;
    double xMax = 0;
    for (std::size_t i = 0; i < c.particles.size(); ++i)
        xMax = std::max(xMax, c.particles.x[0][i]);
    const double wallRight = xMax - 2 * dx; // the innermost layer of the right wall
    RestResult r;
    int n = 0;
    const double sample = 0.02;
    for (int k = 1; k * sample <= endTime + 1e-9; ++k) {
        const AdvanceResult res = eng.advance(k * sample, 1000000);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        if (res.fault)
            break;
        r.maxSpeed = std::max(r.maxSpeed, eng.diagnostics().maxSpeed);
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        if (k * sample < 0.5 * endTime)
            continue;
        double sy = 0, sp = 0, sw = 0;
        int ny = 0, nw = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            const double x0 = c.particles.x[0][i], y0 = c.particles.x[1][i];
            if (x0 < 2.5 * dx || x0 > wallRight - 2.5 * dx)
                continue;
            if (ps.kind[i] == ParticleKind::fluid && std::abs(y0 - dx) < 1e-9) {
                sy += ps.x[1][i];
                sp += taitPressure(eos, ps.rho[i]);
                ++ny;
            } else if (ps.kind[i] == ParticleKind::boundary && std::abs(y0) < 1e-9) {
                sw += taitPressure(eos, ps.rho[i]);
                ++nw;
            }
        }
        const double yRow = sy / ny;
        r.gap += yRow - floor;
        r.pFloor += sp / ny + eos.rho0 * 9.81 * (yRow - floor);
        r.pWall += sw / nw;
        ++n;
    }
    omp_set_num_threads(threads);
    r.gap /= n;
    r.pFloor /= n;
    r.pWall /= n;
    return r;
}

} // namespace

// The tank at rest with mDBC, the walls seeded at rho0 (their densities come from the ghosts from the first
// evaluation on): the floor pressure within 2 % of rho0 g H, the innermost floor layer at the hydrostatic
// pressure of its depth, and the lowest fluid row where it was seeded, dx/2 above the floor surface (no gap).
// dx = 0.05 m, water 0.5 m wide and 0.6 m deep (9 x 12 particles), 2 s, about 2 s of CPU time.
// Measured: gap 0.498 dx, floor 1.0139 rho0 g H, wall layer 1.0567 (hydrostatic at its depth: 1.0417), max
// speed 0.127 m/s = 0.052 sqrt(gH) at t = 0.12 s, a start-up transient of the two fluid particles in the
// free-surface corners beside the walls: there the ghosts of the wall particles just above the surface see
// only the surface rows, whose density the truncated kernel has raised, and extrapolate it upward (the same
// tank with DBC and the hydrostatic wall start: 0.009 m/s; with boundaryForce.kernelSumLimit 0.2: 0.066 m/s).
TEST(Mdbc, TankAtRestHydrostaticWithoutGap) {
    const double dx = 0.05, H = 0.6, g = 9.81;
    const SeededCase<2> m = restingTank(dx, 0.5, H, BoundaryType::mdbc, false);
    const double rhoGH = m.settings.params.eos.rho0 * g * H;
    const RestResult r = runRest(m, 2.0);
    std::printf(
        "tank at rest, mDBC: gap %.3f dx, floor pressure %.4f rho0 g H, wall layer %.4f, max speed %.4f "
        "m/s\n",
        r.gap / dx, r.pFloor / rhoGH, r.pWall / rhoGH, r.maxSpeed);
    EXPECT_NEAR(r.pFloor / rhoGH, 1.0, 0.02);
    EXPECT_NEAR(r.pWall / rhoGH, (H + 0.5 * dx) / H, 0.03);
    EXPECT_LT(r.gap, 0.6 * dx);
    EXPECT_GT(r.gap, 0.4 * dx);
    EXPECT_LT(r.maxSpeed, 0.08 * std::sqrt(g * H));
}

// boundaryForce.determinantLimit is a real choice: with 10 (above every |det| of the corrected system, so
// every wall particle takes the Shepard density) the wall densities after 100 steps differ from the default
// 1e-3's (extrapolation wherever the support is not truncated) by more than 1e-3 rho0, ten times the 1e-4
// that CudaEngine.AgreesWithCpuMdbcAtTheCasesLimits allows between the engines, so that GPU test would catch
// a GPU that ignored the case's limit (measured: 2.0e-3).
TEST(Mdbc, TheDeterminantLimitChangesTheWallDensities) {
    SeededCase<2> c = restingTank(0.05, 0.5, 0.6, BoundaryType::mdbc, false);
    auto wallDensities = [&](double limit) {
        c.settings.params.mdbc.determinantLimit = limit;
        CpuEngine<2> eng(c.settings);
        eng.setState(c.particles, TimeState{});
        const AdvanceResult res = eng.advance(1e9, 100);
        EXPECT_FALSE(res.fault) << res.faultMessage;
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        return ps;
    };
    const ParticleSet<2> a = wallDensities(1e-3), b = wallDensities(10);
    const double rho0 = c.settings.params.eos.rho0;
    double maxDiff = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a.kind[i] == ParticleKind::boundary)
            maxDiff = std::max(maxDiff, std::abs(a.rho[i] - b.rho[i]) / rho0);
    std::printf("mDBC determinantLimit 1e-3 against 10: max wall |drho| / rho0 = %.3e after 100 steps\n",
                maxDiff);
    EXPECT_GT(maxDiff, 1e-3);
}
