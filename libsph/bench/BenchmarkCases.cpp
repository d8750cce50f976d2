#include "bench/BenchmarkCases.hpp"
#include "neighbours/CellGrid.hpp"
#include "seed/Seeder.hpp"
#include <algorithm>
#include <cmath>

namespace sph {

namespace {
BoundaryShape plate(const char* name, Point3 lo, Point3 hi, double s) {
    BoundaryShape b;
    b.name = name;
    b.type = BoundaryShape::Type::box;
    b.box = {name, lo, hi};
    b.spacing = s;
    return b;
}
} // namespace

template <int D> BenchmarkCase<D> makeDamBreakBenchmark(double dx) {
    SeedDict sd;
    sd.dimension = D;
    sd.dx = dx;
    if constexpr (D == 2) {
        sd.domain = {"domain", {-0.1, -0.1, 0}, {4.1, 3.5, 0}};
        sd.fluidBlocks.push_back({"column", {0.5 * dx, 0.5 * dx, 0}, {1.0 + 0.5 * dx, 2.0 + 0.5 * dx, 0}});
        BoundaryShape tank;
        tank.name = "tank";
        tank.spacing = dx;
        tank.points = {{0, 3, 0}, {0, 0, 0}, {4, 0, 0}, {4, 3, 0}};
        sd.boundaries.push_back(tank);
    } else {
        sd.domain = {"domain", {-0.05, -0.05, -0.05}, {1.65, 0.55, 0.72}};
        sd.fluidBlocks.push_back({"column", {0.5 * dx, 0.5 * dx, 0.5 * dx}, {0.4 + 0.5 * dx, 0.3 + 0.5 * dx, 0.67 - 0.5 * dx}});
        // An open tank: floor and four walls as flat plates (a zero-thickness box is one layer of particles).
        sd.boundaries.push_back(plate("floor", {0, 0, 0}, {1.6, 0, 0.67}, dx));
        sd.boundaries.push_back(plate("left", {0, 0, 0}, {0, 0.4, 0.67}, dx));
        sd.boundaries.push_back(plate("right", {1.6, 0, 0}, {1.6, 0.4, 0.67}, dx));
        sd.boundaries.push_back(plate("back", {0, 0, 0}, {1.6, 0.4, 0}, dx));
        sd.boundaries.push_back(plate("front", {0, 0, 0.67}, {1.6, 0.4, 0.67}, dx));
        sd.boundaries.push_back(plate("obstacle", {0.9, 0, 0.24}, {1.02, 0.45, 0.36}, dx));
    }
    BenchmarkCase<D> c;
    c.meta = seedMeta(sd);
    const double g = 9.81, H = c.meta.fluidHeight;
    TaitParams<double> eos{1000.0, 0, 7.0, 20.0 * std::sqrt(g * H)}; // DualSPHysics CoefSound = 20
    eos.B = eos.rho0 * eos.c0 * eos.c0 / eos.gamma;
    SeedCounts counts;
    c.particles = seedParticles<D>(sd, c.meta, eos, g, counts);
    auto& s = c.settings;
    const double h = (D == 2 ? std::sqrt(2.0) : std::sqrt(3.0)) * dx;
    s.params.kernel = makeKernelParams<D, double>(KernelType::wendlandC2, h);
    s.params.eos = eos;
    s.params.alpha = 0.01;
    s.params.beta = 0;
    s.params.eta2 = 0.01 * h * h;
    s.params.xsphEps = 0; // DualSPHysics uses no XSPH
    s.params.lj = {5.0 * g * H, 12, 4, dx};
    s.params.g = Vec<D, double>::zero();
    s.params.g[1] = -g;
    s.integrator = IntegratorType::leapfrog;
    s.maxCo = 0.2;
    s.deltaT = 1e-5;
    s.meta = c.meta;
    return c;
}

template <int D> double meanNeighbours(const ParticleSet<D>& ps, double radius, std::size_t stride) {
    double lo[D], hi[D];
    for (int k = 0; k < D; ++k) {
        lo[k] = *std::min_element(ps.x[k].begin(), ps.x[k].end());
        hi[k] = *std::max_element(ps.x[k].begin(), ps.x[k].end());
    }
    CellGrid<D, double> grid = makeCellGrid<D, double>(lo, hi, radius);
    std::vector<std::vector<std::uint32_t>> cells(std::size_t(grid.numCells()));
    auto pos = [&](std::size_t i) {
        Vec<D, double> p;
        for (int k = 0; k < D; ++k) p[k] = ps.x[k][i];
        return p;
    };
    for (std::size_t i = 0; i < ps.size(); ++i) cells[std::size_t(grid.cellOf(pos(i)))].push_back(std::uint32_t(i));
    double total = 0;
    std::size_t samples = 0;
    for (std::size_t i = 0; i < ps.size(); i += stride, ++samples) {
        int c[D];
        for (int k = 0; k < D; ++k) c[k] = grid.coord(ps.x[k][i], k);
        int o[3] = {0, 0, 0};
        for (o[2] = (D == 3 ? -1 : 0); o[2] <= (D == 3 ? 1 : 0); ++o[2])
            for (o[1] = -1; o[1] <= 1; ++o[1])
                for (o[0] = -1; o[0] <= 1; ++o[0]) {
                    int q[D];
                    bool inside = true;
                    for (int k = 0; k < D; ++k) {
                        q[k] = c[k] + o[k];
                        inside = inside && q[k] >= 0 && q[k] < grid.dims[k];
                    }
                    if (!inside) continue;
                    for (std::uint32_t j : cells[std::size_t(grid.linear(q))])
                        if (j != i && norm2(pos(i) - pos(j)) < radius * radius) total += 1;
                }
    }
    return total / double(samples);
}

template BenchmarkCase<2> makeDamBreakBenchmark<2>(double);
template BenchmarkCase<3> makeDamBreakBenchmark<3>(double);
template double meanNeighbours<2>(const ParticleSet<2>&, double, std::size_t);
template double meanNeighbours<3>(const ParticleSet<3>&, double, std::size_t);

} // namespace sph
