// The options beside Monaghan 1994 (issue 4), in runs: the symplectic integrator (Crespo et al. 2015) and
// dynamic boundary particles (Crespo et al. 2007) on isolated blobs run by the CPU engine (conservation,
// closed forms), and the dictionary keys that select every option. The pair terms: test_modern_options.cpp.
#include "case/CaseReaders.hpp"
#include "case/PhysicsOptions.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "physics/Integrators.hpp"
#include "physics/NeighbourContribution.hpp"
#include "test_blob_support.hpp"
#include "test_dictionaries_support.hpp"
#include "test_modern_options_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace sph;
using namespace sph::modern_options_test;
using namespace sph::blob_test;

// ---------------------------------------------------------------------------------------------------------
// Symplectic integrator

// Constant rates: the position is exact, x_n + dt v_n + dt^2/2 a; the density update is
// rho_n (2 - eps)/(2 + eps), eps = -D dt / rho_{n+1/2}, here carried as the deviation rho - rho0.
TEST(ModernOptions, SymplecticUpdatesClosedForm) {
    const double rho0 = 1000;
    Kinematics<2, double> s0{v2(1, 2), v2(0.5, -1), 10, 3}; // rho_n = 1010
    auto r = ParticleRates<2, double>::zero();
    r.dvdt = v2(0, -9.81);
    r.drhodt = 40;
    r.dedt = 2;
    const double dt = 1e-3;
    const auto half = symplecticPredict(s0, r, dt);
    EXPECT_DOUBLE_EQ(half.x[0], 1 + 0.5 * dt * 0.5);
    EXPECT_DOUBLE_EQ(half.v[1], -1 - 0.5 * dt * 9.81);
    EXPECT_DOUBLE_EQ(half.drho, 10 + 0.5 * dt * 40);
    const auto s1 = symplecticCorrect(s0, half, r, dt, rho0);
    EXPECT_NEAR(s1.x[1], 2 - dt - 0.5 * dt * dt * 9.81, 1e-15);
    EXPECT_NEAR(s1.v[1], -1 - dt * 9.81, 1e-15);
    const double eps = -40 / (rho0 + half.drho) * dt;
    EXPECT_NEAR(rho0 + s1.drho, 1010 * (2 - eps) / (2 + eps), 1e-12);
    EXPECT_NEAR(s1.drho, 10 + dt * 40, 1e-3 * dt * 40); // agrees with the Euler update to O(dt^2)
    EXPECT_DOUBLE_EQ(s1.e, 3 + dt * 2);
}

// Why the state carries rho - rho0 (Integrators.hpp, Kinematics): in float, 1000 steps of dt * drho/dt =
// 1e-5 kg/m^3 each (a near-hydrostatic particle's density drift) are all kept on the deviation, and all lost
// on an absolute density of ~1000 kg/m^3, whose ulp is 6e-5.
TEST(ModernOptions, FloatDensityDeviationKeepsIncrementsAnAbsoluteDensityLoses) {
    auto r = ParticleRates<2, float>::zero();
    r.drhodt = 0.01f;
    const float dt = 1e-3f;
    Kinematics<2, float> dev{Vec<2, float>::zero(), Vec<2, float>::zero(), 2.5f, 0.f};
    Kinematics<2, float> abs = dev;
    abs.drho = 1002.5f; // the same update applied to the absolute density, as before session 14
    for (int k = 0; k < 1000; ++k) {
        dev = pcCorrect(dev, dev.v, r, dt);
        abs = pcCorrect(abs, abs.v, r, dt);
    }
    // the 0.01 added, to 0.5 % (each 1e-5 is rounded to the deviation's ulp of 2.4e-7, a bias of 0.06 ulp)
    EXPECT_NEAR(dev.drho, 2.51f, 5e-5f);
    EXPECT_EQ(abs.drho, 1002.5f); // every increment rounded away
}

namespace {

struct BlobRun {
    ParticleSet<2> ps;
    double momentumDrift = 0; // max over axes of |P1 - P0| / sum m |v|
    bool massExact = false;
};

BlobRun runBlob(const EngineSettings<2>& s, int n, double dx, int steps) {
    const auto ps0 = blob<2>(n, dx, 0.5, 19);
    CpuEngine<2> eng(s);
    eng.setState(ps0, TimeState{});
    const Diagnostics d0 = eng.diagnostics();
    const AdvanceResult res = eng.advance(1e9, steps);
    EXPECT_FALSE(res.fault) << res.faultMessage;
    EXPECT_EQ(res.steps, steps);
    BlobRun out;
    TimeState ts;
    eng.getState(out.ps, ts);
    const Diagnostics d1 = eng.diagnostics();
    const double scale = std::max(sumMassSpeed(ps0), sumMassSpeed(out.ps));
    for (int a = 0; a < 2; ++a)
        out.momentumDrift = std::max(out.momentumDrift, std::abs(d1.momentum[a] - d0.momentum[a]) / scale);
    out.massExact = d1.fluidMass == d0.fluidMass && out.ps.size() == ps0.size();
    return out;
}

double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

} // namespace

// Each option on an isolated blob run by the CPU engine: the mass is kept exactly, the momentum to round-off,
// and the option really changed the run.
TEST(ModernOptions, IsolatedBlobConservesWithEachOption) {
    const int n = 14, steps = 40;
    const double dx = 0.05;
    const auto ref = runBlob(blobSettings<2>(n, dx, IntegratorType::predictorCorrector), n, dx, steps);
    struct Option {
        const char* name;
        DensityDiffusionType dd;
        ViscosityModel visc;
        IntegratorType integ;
    };
    const Option options[] = {
        {"molteni2009", DensityDiffusionType::molteni2009, ViscosityModel::artificial,
         IntegratorType::predictorCorrector},
        {"fourtakas2019", DensityDiffusionType::fourtakas2019, ViscosityModel::artificial,
         IntegratorType::predictorCorrector},
        {"laminar", DensityDiffusionType::none, ViscosityModel::laminar, IntegratorType::predictorCorrector},
        {"symplectic", DensityDiffusionType::none, ViscosityModel::artificial, IntegratorType::symplectic},
        {"all", DensityDiffusionType::fourtakas2019, ViscosityModel::laminar, IntegratorType::symplectic},
    };
    for (const auto& o : options) {
        SCOPED_TRACE(o.name);
        auto s = blobSettings<2>(n, dx, o.integ);
        s.params.densityDiffusion = o.dd;
        s.params.delta = 0.1;
        s.params.viscosity = o.visc;
        s.params.nu0 = 1e-3;
        const auto run = runBlob(s, n, dx, steps);
        EXPECT_TRUE(run.massExact);
        EXPECT_LT(run.momentumDrift, 1e-12);
        EXPECT_GT(maxDiff(run.ps.rho, ref.ps.rho) + maxDiff(run.ps.v[0], ref.ps.v[0]), 1e-6); // it acted
        RecordProperty(std::string("momentumDrift_") + o.name, sci(run.momentumDrift));
        RecordProperty(std::string("maxRhoChangeVsMonaghan_") + o.name, sci(maxDiff(run.ps.rho, ref.ps.rho)));
    }
}

// The symplectic scheme on a small blob over many steps: stable (no fault, bounded density), momentum kept,
// and close to the predictor-corrector (both second order).
TEST(ModernOptions, SymplecticStableOnSmallBlob) {
    const int n = 10, steps = 300;
    const double dx = 0.05;
    const auto sym = runBlob(blobSettings<2>(n, dx, IntegratorType::symplectic), n, dx, steps);
    const auto pc = runBlob(blobSettings<2>(n, dx, IntegratorType::predictorCorrector), n, dx, steps);
    EXPECT_LT(sym.momentumDrift, 1e-12);
    double rhoMin = 1e30, rhoMax = 0;
    for (double r : sym.ps.rho)
        rhoMin = std::min(rhoMin, r), rhoMax = std::max(rhoMax, r);
    EXPECT_GT(rhoMin, 0.9 * kRho0);
    EXPECT_LT(rhoMax, 1.1 * kRho0);
    RecordProperty("momentumDrift", sci(sym.momentumDrift));
    RecordProperty("rhoRange", sci(rhoMin) + ".." + sci(rhoMax));
    RecordProperty("maxRhoDiffVsPC", sci(maxDiff(sym.ps.rho, pc.ps.rho)));
}

// ---------------------------------------------------------------------------------------------------------
// Dynamic boundary particles (DBC, Crespo et al. 2007)

// A dynamic boundary neighbour acts on a fluid particle exactly as a fluid particle at rest with its density
// would, less the fluid-only XSPH and density diffusion; a denser boundary pushes the fluid away.
TEST(ModernOptions, DbcBoundaryActsAsFluidWithoutXsphOrDiffusion) {
    auto p = params<2>();
    p.boundary = BoundaryType::dynamic;
    p.densityDiffusion = DensityDiffusionType::molteni2009;
    const auto fi = makeFluidState(p, v2(0, 0), v2(0.2, -0.4), kRho0 + 1, 10.0);
    const auto bj = makeFluidState(p, v2(0.09, -0.06), v2(0, 0), kRho0 + 8, 10.0); // |r| > r0 = dx
    auto rb = ParticleRates<2, double>::zero();
    accumulateNeighbour(p, fi, bj, true, rb);
    auto pf = p;
    pf.xsphEps = 0;
    pf.densityDiffusion = DensityDiffusionType::none;
    const auto rf = pairRates(pf, fi, bj); // the same neighbour as a fluid particle
    for (int k = 0; k < 2; ++k)
        EXPECT_EQ(rb.dvdt[k], rf.dvdt[k]);
    EXPECT_EQ(rb.drhodt, rf.drhodt);
    EXPECT_EQ(rb.dedt, rf.dedt);
    EXPECT_EQ(rb.xsph[0], 0);
    EXPECT_GT(dot(rb.dvdt, fi.x - bj.x), 0); // repelled
    // Lennard-Jones boundaries (the default) do not act at this distance (> r0)
    auto pl = params<2>();
    auto rl = ParticleRates<2, double>::zero();
    accumulateNeighbour(pl, fi, bj, true, rl);
    EXPECT_EQ(rl.dvdt[0], 0);
    EXPECT_EQ(rl.drhodt, 0);
}

// The boundary particle's density rate: continuity over fluid neighbours only.
TEST(ModernOptions, DbcBoundaryDensityRate) {
    auto p = params<2>();
    p.boundary = BoundaryType::dynamic;
    const auto bi = makeFluidState(p, v2(0, 0), v2(0, 0), kRho0, 10.0);
    const auto fj = makeFluidState(p, v2(0, 0.07), v2(0, -0.5), kRho0, 10.0); // falling onto it
    auto r = ParticleRates<2, double>::zero();
    accumulateBoundaryDensity(p, bi, fj, false, r);
    const double F = evalKernel(p.kernel, 0.07 * 0.07).F;
    EXPECT_DOUBLE_EQ(r.drhodt, 10.0 * F * (0.0 - 0.07) * (0.0 - (-0.5)));
    EXPECT_GT(r.drhodt, 0); // compressed
    auto rb = ParticleRates<2, double>::zero();
    accumulateBoundaryDensity(p, bi, fj, true, rb); // boundary-boundary: nothing
    EXPECT_EQ(rb.drhodt, 0);
}

namespace {
// A block of fluid (nx by ny, spacing dx, hydrostatic density) resting on a floor of `layers` rows of
// boundary particles whose top row is at y = 0; the block's lowest row is at y = dx.
ParticleSet<2> blockOnFloor(int nx, int ny, int layers, double dx, const TaitParams<double>& eos, double g) {
    ParticleSet<2> ps;
    auto add = [&](double x, double y, double rho, ParticleKind kind) {
        const std::size_t i = ps.size();
        ps.resize(i + 1);
        ps.x[0][i] = x;
        ps.x[1][i] = y;
        ps.v[0][i] = ps.v[1][i] = 0;
        ps.rho[i] = rho;
        ps.e[i] = 0;
        ps.m[i] = kRho0 * dx * dx;
        ps.kind[i] = kind;
        ps.id[i] = std::int64_t(i);
    };
    const double H = ny * dx + 0.5 * dx;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const double y = (j + 1) * dx;
            add(i * dx, y, taitDensity(eos, hydrostaticPressure(eos.rho0, g, H - y)), ParticleKind::fluid);
        }
    for (int l = 0; l < layers; ++l)
        for (int i = -6; i < nx + 6; ++i)
            add(i * dx, -l * dx, eos.rho0, ParticleKind::boundary);
    return ps;
}
} // namespace

// A block resting on a DBC floor under gravity, with each integrator: the floor particles never move, their
// density rises under the load (never below rho0), and they hold the fluid up (free fall over this time would
// take the lowest row 1.7 spacings down, through the floor's top row).
TEST(ModernOptions, DbcFloorHoldsFluidBlock) {
    const int nx = 10, ny = 8, layers = 4, steps = 300;
    const double dx = 0.05, g = 9.81;
    for (auto integ :
         {IntegratorType::predictorCorrector, IntegratorType::leapfrog, IntegratorType::symplectic}) {
        SCOPED_TRACE("integrator " + std::to_string(int(integ)));
        auto s = blobSettings<2>(nx, dx, integ);
        s.params.eos.c0 = std::sqrt(200 * g * ny * dx);
        s.params.eos.B = kRho0 * s.params.eos.c0 * s.params.eos.c0 / s.params.eos.gamma;
        s.params.g = v2(0, -g);
        s.params.boundary = BoundaryType::dynamic;
        s.meta.domainMin = {-0.6, -0.4, 0};
        s.meta.domainMax = {1.1, 1.0, 0};
        const auto ps0 = blockOnFloor(nx, ny, layers, dx, s.params.eos, g);
        CpuEngine<2> eng(s);
        eng.setState(ps0, TimeState{});
        const Diagnostics d0 = eng.diagnostics();
        const AdvanceResult res = eng.advance(1e9, steps);
        ASSERT_FALSE(res.fault) << res.faultMessage;
        ASSERT_EQ(res.steps, steps);
        ParticleSet<2> ps;
        TimeState ts;
        eng.getState(ps, ts);
        EXPECT_EQ(eng.diagnostics().fluidMass, d0.fluidMass);
        double minFluidY = 1e30, maxBoundRho = 0, minBoundRho = 1e30;
        bool fixed = true;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.kind[i] == ParticleKind::fluid) {
                minFluidY = std::min(minFluidY, ps.x[1][i]);
                continue;
            }
            for (int a = 0; a < 2; ++a)
                fixed = fixed && ps.x[a][i] == ps0.x[a][i] && ps.v[a][i] == 0;
            maxBoundRho = std::max(maxBoundRho, ps.rho[i]);
            minBoundRho = std::min(minBoundRho, ps.rho[i]);
        }
        const double fall = 0.5 * g * ts.time * ts.time;
        EXPECT_GT(fall, 1.5 * dx); // without the floor the lowest row (at y = dx) would be below y = -dx/2
        EXPECT_TRUE(fixed);
        EXPECT_GE(minBoundRho, kRho0);
        EXPECT_GT(maxBoundRho, kRho0 + 1); // the floor carries the load
        EXPECT_GT(minFluidY, 0.5 * dx);
        const std::string tag = std::to_string(int(integ));
        RecordProperty("time" + tag, sci(ts.time));
        RecordProperty("minFluidYOverDx" + tag, sci(minFluidY / dx));
        RecordProperty("maxBoundaryRho" + tag, sci(maxBoundRho));
    }
}

// ---------------------------------------------------------------------------------------------------------
// Dictionary keys

namespace {
const std::string kTransport = "constant/transportProperties";
const std::string kSchemes = "system/sphSchemes";
} // namespace

TEST(ModernOptions, DefaultsAreMonaghan1994) {
    const auto dir = test::goodCase();
    const SphSchemes s = readSphSchemes(dir);
    EXPECT_EQ(s.densityDiffusion, DensityDiffusionType::none);
    EXPECT_DOUBLE_EQ(s.densityDiffusionDelta, 0.1);
    EXPECT_EQ(s.boundaryType, BoundaryType::lennardJones);
    const TransportProperties t = readTransportProperties(dir);
    EXPECT_EQ(t.viscosityModel, ViscosityModel::artificial);
    EXPECT_DOUBLE_EQ(t.nu, 1e-6);
    SphParams<2, double> p = params<2>();
    EXPECT_EQ(p.densityDiffusion, DensityDiffusionType::none); // the struct's own defaults
    EXPECT_EQ(p.viscosity, ViscosityModel::artificial);
    EXPECT_EQ(p.boundary, BoundaryType::lennardJones);
}

TEST(ModernOptions, ReadsNewKeys) {
    test::ScratchCase sc;
    sc.write(kSchemes, "integrator: symplectic\ndensityDiffusion: {type: fourtakas2019, delta: 0.05}\n"
                       "boundaryForce: {type: dynamic}\n");
    const SphSchemes s = readSphSchemes(sc.dir());
    EXPECT_EQ(s.integrator, IntegratorType::symplectic);
    EXPECT_EQ(s.densityDiffusion, DensityDiffusionType::fourtakas2019);
    EXPECT_DOUBLE_EQ(s.densityDiffusionDelta, 0.05);
    EXPECT_EQ(s.boundaryType, BoundaryType::dynamic);
    sc.write(kSchemes, "densityDiffusion:\n  type: molteni2009\n");
    EXPECT_EQ(readSphSchemes(sc.dir()).densityDiffusion, DensityDiffusionType::molteni2009);

    sc.append(kTransport, "viscosityModel: laminar\nnu: 1.5e-6\n");
    const TransportProperties t = readTransportProperties(sc.dir());
    EXPECT_EQ(t.viscosityModel, ViscosityModel::laminar);
    EXPECT_DOUBLE_EQ(t.nu, 1.5e-6);

    SphParams<2, double> p = params<2>();
    applyPhysicsOptions(p, s, t);
    EXPECT_EQ(p.densityDiffusion, DensityDiffusionType::fourtakas2019);
    EXPECT_DOUBLE_EQ(p.delta, 0.05);
    EXPECT_EQ(p.viscosity, ViscosityModel::laminar);
    EXPECT_DOUBLE_EQ(p.nu0, 1.5e-6);
    EXPECT_EQ(p.boundary, BoundaryType::dynamic);
}

TEST(ModernOptions, RejectsBadValues) {
    test::ScratchCase sc;
    sc.write(kSchemes, "densityDiffusion: {type: molteni}\n");
    EXPECT_INPUT_ERROR(readSphSchemes(sc.dir()), kSchemes, 1, "densityDiffusion.type",
                       "unknown value 'molteni'");
    EXPECT_INPUT_ERROR(readSphSchemes(sc.dir()), kSchemes, 1, "densityDiffusion.type",
                       "(allowed: none, molteni2009, fourtakas2019)");
    sc.write(kSchemes, "densityDiffusion: {type: none, deltaa: 0.1}\n");
    EXPECT_INPUT_ERROR(readSphSchemes(sc.dir()), kSchemes, 1, "densityDiffusion.deltaa", "unknown key");
    sc.write(kSchemes, "densityDiffusion: {delta: 2}\n");
    EXPECT_INPUT_ERROR(readSphSchemes(sc.dir()), kSchemes, 1, "densityDiffusion.delta", "must be");
    sc.write(kSchemes, "integrator: verlet\n");
    EXPECT_INPUT_ERROR(readSphSchemes(sc.dir()), kSchemes, 1, "integrator",
                       "(allowed: predictorCorrector, leapfrog, symplectic)");

    test::ScratchCase sc2;
    sc2.append(kTransport, "viscosityModel: sps\n");
    const int line = sc2.lineOf(kTransport, "viscosityModel");
    EXPECT_INPUT_ERROR(readTransportProperties(sc2.dir()), kTransport, line, "viscosityModel",
                       "(allowed: artificial, laminar)");
    test::ScratchCase sc3;
    sc3.append(kTransport, "nu: -1\n");
    EXPECT_INPUT_ERROR(readTransportProperties(sc3.dir()), kTransport, sc3.lineOf(kTransport, "nu:"), "nu",
                       "must be");
}
