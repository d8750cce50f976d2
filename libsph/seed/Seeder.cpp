#include "seed/Seeder.hpp"
#include "core/Error.hpp"
#include "seed/BoundaryShapes.hpp"
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace sph {

namespace {

double freeSurfaceLevel(const SeedDict& sd) {
    if (sd.freeSurface)
        return *sd.freeSurface;
    double top = -1e300;
    for (const auto& b : sd.fluidBlocks)
        top = std::max(top, b.max[1]);
    return top;
}

// Number of lattice sites of spacing dx that fit in [lo, hi] with half a spacing to each side; the 1e-9
// tolerance keeps an exact fit (8 m / 0.125 m = 64) from losing a row to rounding.
long latticeCount(double lo, double hi, double dx) {
    return long(std::floor((hi - lo) / dx + 1e-9));
}

} // namespace

CaseMeta seedMeta(const SeedDict& sd) {
    CaseMeta m;
    m.dimension = sd.dimension;
    m.dx = sd.dx;
    double floor = 1e300;
    for (const auto& b : sd.fluidBlocks)
        floor = std::min(floor, b.min[1]);
    m.floorLevel = floor;
    m.fluidHeight = freeSurfaceLevel(sd) - floor;
    m.domainMin = sd.domain.min;
    m.domainMax = sd.domain.max;
    return m;
}

template <int D>
ParticleSet<D> seedParticles(const SeedDict& sd, const CaseMeta& meta, const TaitParams<double>& eos,
                             double gMagnitude, SeedCounts& counts) {
    std::vector<Point3> fluid;
    for (const auto& b : sd.fluidBlocks) {
        long n[3] = {1, 1, 1};
        for (int k = 0; k < D; ++k)
            n[k] = latticeCount(b.min[k], b.max[k], sd.dx);
        for (long k = 0; k < n[2]; ++k)
            for (long j = 0; j < n[1]; ++j)
                for (long i = 0; i < n[0]; ++i)
                    fluid.push_back({b.min[0] + (double(i) + 0.5) * sd.dx,
                                     b.min[1] + (double(j) + 0.5) * sd.dx,
                                     D == 3 ? b.min[2] + (double(k) + 0.5) * sd.dx : 0.0});
    }
    if (fluid.empty())
        throw Error("seedDict: the fluid blocks hold no particle at dx = " + std::to_string(sd.dx));

    // Boundary particles; a point within 1e-6 spacing of an earlier one (a shared vertex of two shapes) is
    // dropped, so walls and obstacles that touch are not doubled.
    std::vector<Point3> wall;
    std::set<std::tuple<long long, long long, long long>> seen;
    for (const auto& shape : sd.boundaries) {
        std::vector<Point3> pts;
        seedBoundaryShape(shape, D, pts);
        double q = 1e-6 * shape.spacing;
        for (const auto& p : pts) {
            auto key =
                std::make_tuple(std::llround(p[0] / q), std::llround(p[1] / q), std::llround(p[2] / q));
            if (seen.insert(key).second)
                wall.push_back(p);
        }
    }

    ParticleSet<D> ps;
    ps.resize(fluid.size() + wall.size());
    const double surface = meta.floorLevel + meta.fluidHeight;
    const double mass = eos.rho0 * std::pow(sd.dx, D); // uniform particle mass, rho0 dx^D
    std::size_t i = 0;
    for (const auto* set : {&fluid, &wall}) {
        bool isFluid = set == &fluid;
        for (const auto& p : *set) {
            for (int k = 0; k < D; ++k) {
                ps.x[k][i] = p[k];
                ps.v[k][i] = 0;
            }
            // Dynamic boundary particles (hydrostaticBoundaries) continue the fluid's hydrostatic profile
            // below the floor and beside the walls: they push on the fluid with the Tait pressure of their
            // density, so at rho0 the fluid next to a wall would first fall into it until the continuity
            // equation had compressed them to the load, a start-up transient that the balanced start avoids.
            double rho = eos.rho0;
            if ((isFluid && sd.hydrostatic) || (!isFluid && sd.hydrostaticBoundaries))
                rho = taitDensity(eos,
                                  hydrostaticPressure(eos.rho0, gMagnitude, std::max(0.0, surface - p[1])));
            ps.rho[i] = rho;
            ps.e[i] = 0;
            ps.m[i] = mass;
            ps.kind[i] = isFluid ? ParticleKind::fluid : ParticleKind::boundary;
            ps.id[i] = std::int64_t(i);
            ++i;
        }
    }
    counts.fluid = fluid.size();
    counts.boundary = wall.size();
    return ps;
}

template ParticleSet<2> seedParticles<2>(const SeedDict&, const CaseMeta&, const TaitParams<double>&, double,
                                         SeedCounts&);
template ParticleSet<3> seedParticles<3>(const SeedDict&, const CaseMeta&, const TaitParams<double>&, double,
                                         SeedCounts&);

} // namespace sph
