// mDBC (English et al. 2022): the ghost nodes of the seedDict shapes (seed/GhostNodes.hpp), the reader keys
// of boundaryForce type mdbc, and the CPU engine's checks of the ghost table.
#include "case/CaseReaders.hpp"
#include "case/PhysicsOptions.hpp"
#include "core/Error.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "seed/GhostNodes.hpp"
#include "seed/Seeder.hpp"
#include "test_dictionaries_support.hpp"
#include <gtest/gtest.h>
#include <memory>

using namespace sph;

namespace {

BoundaryShape tankBox(int D, bool openTop) {
    BoundaryShape s;
    s.name = "tank";
    s.type = BoundaryShape::Type::box;
    s.box.min = {0, 0, 0};
    s.box.max = {1, 1, D == 3 ? 1.0 : 0.0};
    s.spacing = 0.1;
    s.layers = 3;
    s.layerSide = BoundaryShape::LayerSide::outside;
    s.openTop = openTop;
    return s;
}

void expectPoint(const Point3& got, const Point3& want, int D) {
    for (int k = 0; k < D; ++k)
        EXPECT_NEAR(got[k], want[k], 1e-12) << "component " << k;
}

} // namespace

TEST(MdbcGhosts, BoxTank2D) {
    const BoundaryShape s = tankBox(2, false);
    // the interface is the box shrunk by half a spacing: x = 0.05 and 0.95, y = 0.05 and 0.95
    expectPoint(ghostNode(s, 2, {0, 0.5, 0}), {0.1, 0.5, 0}, 2);     // innermost layer of the left wall
    expectPoint(ghostNode(s, 2, {-0.2, 0.5, 0}), {0.3, 0.5, 0}, 2);  // outermost layer
    expectPoint(ghostNode(s, 2, {0.6, 1.1, 0}), {0.6, 0.8, 0}, 2);   // lid, second layer
    expectPoint(ghostNode(s, 2, {0, 0, 0}), {0.1, 0.1, 0}, 2);       // corner: through the corner point
    expectPoint(ghostNode(s, 2, {-0.1, -0.2, 0}), {0.2, 0.3, 0}, 2); // corner block, off the diagonal
    expectPoint(ghostNode(s, 2, {1.2, 0.0, 0}), {0.7, 0.1, 0}, 2);   // far bottom corner block
    // open top: the side walls reach up to y = max without a lid to mirror through
    const BoundaryShape open = tankBox(2, true);
    expectPoint(ghostNode(open, 2, {0, 1, 0}), {0.1, 1, 0}, 2);
    expectPoint(ghostNode(open, 2, {-0.1, 1, 0}), {0.2, 1, 0}, 2);
}

TEST(MdbcGhosts, BoxTank3D) {
    const BoundaryShape s = tankBox(3, false);
    expectPoint(ghostNode(s, 3, {0.5, 0, 0.5}), {0.5, 0.1, 0.5}, 3);   // floor
    expectPoint(ghostNode(s, 3, {0.5, 0.5, 1.1}), {0.5, 0.5, 0.8}, 3); // back wall, second layer
    expectPoint(ghostNode(s, 3, {0, 0, 0.5}), {0.1, 0.1, 0.5}, 3);     // edge
    expectPoint(ghostNode(s, 3, {-0.1, 0, -0.2}), {0.2, 0.1, 0.3}, 3); // corner
}

TEST(MdbcGhosts, ObstacleBoxInside) {
    BoundaryShape s;
    s.name = "block";
    s.type = BoundaryShape::Type::box;
    s.box.min = {1.0, 0, 0};
    s.box.max = {1.4, 0.4, 0};
    s.spacing = 0.1;
    s.layers = 2;
    s.layerSide = BoundaryShape::LayerSide::inside;
    // the interface is the box grown by half a spacing: x = 0.95 and 1.45, y = -0.05 and 0.45
    expectPoint(ghostNode(s, 2, {1.0, 0.2, 0}), {0.9, 0.2, 0}, 2); // front face
    expectPoint(ghostNode(s, 2, {1.1, 0.2, 0}), {0.8, 0.2, 0}, 2); // second layer behind it
    expectPoint(ghostNode(s, 2, {1.2, 0.4, 0}), {1.2, 0.5, 0}, 2); // top face
    expectPoint(ghostNode(s, 2, {1.0, 0.4, 0}), {0.9, 0.5, 0}, 2); // convex corner: through the corner point
    expectPoint(ghostNode(s, 2, {1.1, 0.3, 0}), {0.8, 0.6, 0}, 2); // on the corner's diagonal
    expectPoint(ghostNode(s, 2, {1.1, 0.35, 0}), {1.1, 0.55, 0}, 2); // nearer the top face than the front
}

TEST(MdbcGhosts, Polyline) {
    BoundaryShape s;
    s.name = "tank";
    s.type = BoundaryShape::Type::polyline;
    s.points = {{0, 1, 0}, {0, 0, 0}, {2, 0, 0}};
    s.spacing = 0.1;
    s.layers = 3;
    s.layerSide =
        BoundaryShape::LayerSide::right; // right of downward, then of +x: outward, the fluid at x, y > 0
    expectPoint(ghostNode(s, 2, {0, 0.5, 0}), {0.1, 0.5, 0}, 2);
    expectPoint(ghostNode(s, 2, {-0.2, 0.5, 0}), {0.3, 0.5, 0}, 2);
    expectPoint(ghostNode(s, 2, {1, 0, 0}), {1, 0.1, 0}, 2);
    expectPoint(ghostNode(s, 2, {1, -0.1, 0}), {1, 0.2, 0}, 2);
    expectPoint(ghostNode(s, 2, {0, 0, 0}), {0.1, 0.1, 0}, 2);       // corner
    expectPoint(ghostNode(s, 2, {-0.1, -0.1, 0}), {0.2, 0.2, 0}, 2); // mitred corner of layer 1
    s.layerSide = BoundaryShape::LayerSide::outside; // what a polyline without layerSide holds
    s.layers = 1;
    EXPECT_THROW(ghostNode(s, 2, {0, 0.5, 0}), Error);
}

TEST(MdbcGhosts, TableFromSeedDictMatchesParticles) {
    SeedDict sd;
    sd.dimension = 2;
    sd.dx = 0.1;
    sd.domain.min = {-1, -1, 0};
    sd.domain.max = {2, 2, 0};
    Box water;
    water.min = {0, 0, 0};
    water.max = {1, 0.5, 0};
    sd.fluidBlocks.push_back(water);
    BoundaryShape tank = tankBox(2, true);
    tank.box.min = {-0.05, -0.05, 0};
    tank.box.max = {1.05, 0.95, 0};
    sd.boundaries.push_back(tank);
    const CaseMeta meta = seedMeta(sd);
    SeedCounts counts;
    const TaitParams<double> eos{1000, 1e5, 7, 10};
    ParticleSet<2> ps = seedParticles<2>(sd, meta, eos, 9.81, counts);
    const BoundaryGhosts<2> g = makeBoundaryGhosts<2>(sd, ps);
    ASSERT_EQ(g.ids.size(), counts.boundary);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Vec<2, double>* p = g.find(ps.id[i]);
        if (ps.kind[i] == ParticleKind::fluid) {
            EXPECT_EQ(p, nullptr);
            continue;
        }
        ASSERT_NE(p, nullptr);
        const Point3 want = ghostNode(tank, 2, {ps.x[0][i], ps.x[1][i], 0});
        EXPECT_DOUBLE_EQ((*p)[0], want[0]);
        EXPECT_DOUBLE_EQ((*p)[1], want[1]);
        EXPECT_GT((*p)[1], 0.0); // every ghost lies on the fluid side of the floor plane y = 0 ...
        EXPECT_GT((*p)[0], 0.0); // ... and of the side walls
        EXPECT_LT((*p)[0], 1.0);
    }
    // a boundary particle that no shape seeds has no ghost
    ps.x[0][ps.size() - 1] += 0.03;
    EXPECT_THROW(makeBoundaryGhosts<2>(sd, ps), Error);
}

TEST(Mdbc, ReaderKeysAndSettings) {
    test::ScratchCase sc;
    sc.write("system/sphSchemes",
             "boundaryForce: {type: mdbc, determinantLimit: 0.01, kernelSumLimit: 0.05}\n");
    const SphSchemes s = readSphSchemes(sc.dir());
    EXPECT_EQ(s.boundaryType, BoundaryType::mdbc);
    EXPECT_DOUBLE_EQ(s.mdbcDeterminantLimit, 0.01);
    EXPECT_DOUBLE_EQ(s.mdbcKernelSumLimit, 0.05);
    SphParams<2, double> p{};
    p.eos.rho0 = 998;
    applyPhysicsOptions(p, s, TransportProperties{});
    EXPECT_EQ(p.boundary, BoundaryType::mdbc);
    EXPECT_DOUBLE_EQ(p.mdbc.rho0, 998);
    EXPECT_DOUBLE_EQ(p.mdbc.determinantLimit, 0.01);
    EXPECT_DOUBLE_EQ(p.mdbc.kernelSumLimit, 0.05);
    sc.write("system/sphSchemes", "boundaryForce: {type: mdbc, kernelSumLimit: 2}\n");
    EXPECT_THROW(readSphSchemes(sc.dir()), InputError);
    sc.write("system/sphSchemes", "boundaryForce: {type: mdbc, determinantLimit: -1}\n");
    EXPECT_THROW(readSphSchemes(sc.dir()), InputError);
}

TEST(Mdbc, EngineNeedsGhosts) {
    EngineSettings<2> s;
    s.params.boundary = BoundaryType::mdbc;
    ParticleSet<2> ps;
    ps.resize(1);
    ps.kind[0] = ParticleKind::boundary;
    ps.id[0] = 5;
    CpuEngine<2> none(s);
    EXPECT_THROW(none.setState(ps, TimeState{}), Error); // no table at all
    auto table = std::make_shared<BoundaryGhosts<2>>();
    table->ids = {4};
    table->position = {Vec<2, double>{{0, 0}}};
    s.ghosts = table;
    CpuEngine<2> missing(s);
    EXPECT_THROW(missing.setState(ps, TimeState{}), Error); // id 5 has none
}
