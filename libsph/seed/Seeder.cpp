#include "seed/Seeder.hpp"
#include "core/Error.hpp"
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

namespace sph {

namespace {

double freeSurfaceLevel(const SeedDict& sd) {
    if (sd.freeSurface) return *sd.freeSurface;
    double top = -1e300;
    for (const auto& b : sd.fluidBlocks) top = std::max(top, b.max[1]);
    return top;
}

// Number of lattice sites of spacing dx that fit in [lo, hi] with half a spacing to each side; the 1e-9
// tolerance keeps an exact fit (8 m / 0.125 m = 64) from losing a row to rounding.
long latticeCount(double lo, double hi, double dx) { return long(std::floor((hi - lo) / dx + 1e-9)); }

// Points along a segment a->b at a spacing as close to s as fits a whole number of intervals; the end point b
// is left to the next segment (or added by the caller) so shared vertices are seeded once.
void seedSegment(const Point3& a, const Point3& b, double s, std::vector<Point3>& out) {
    double len = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
    long n = std::max(1l, std::lround(len / s));
    for (long k = 0; k < n; ++k) {
        double t = double(k) / double(n);
        out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
}

// The surface of a box: in 2D its outline, in 3D its six faces on a lattice of spacing s.
void seedBoxSurface(const Box& b, double s, int dim, std::vector<Point3>& out) {
    if (dim == 2) {
        Point3 p0{b.min[0], b.min[1], 0}, p1{b.max[0], b.min[1], 0}, p2{b.max[0], b.max[1], 0}, p3{b.min[0], b.max[1], 0};
        seedSegment(p0, p1, s, out);
        seedSegment(p1, p2, s, out);
        seedSegment(p2, p3, s, out);
        seedSegment(p3, p0, s, out);
        return;
    }
    long n[3];
    for (int k = 0; k < 3; ++k) n[k] = std::max(1l, std::lround((b.max[k] - b.min[k]) / s));
    for (long i = 0; i <= n[0]; ++i)
        for (long j = 0; j <= n[1]; ++j)
            for (long k = 0; k <= n[2]; ++k) {
                bool onFace = i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0 || k == n[2];
                if (!onFace) continue;
                out.push_back({b.min[0] + (b.max[0] - b.min[0]) * double(i) / double(n[0]),
                               b.min[1] + (b.max[1] - b.min[1]) * double(j) / double(n[1]),
                               b.min[2] + (b.max[2] - b.min[2]) * double(k) / double(n[2])});
            }
}

} // namespace

CaseMeta seedMeta(const SeedDict& sd) {
    CaseMeta m;
    m.dimension = sd.dimension;
    m.dx = sd.dx;
    double floor = 1e300;
    for (const auto& b : sd.fluidBlocks) floor = std::min(floor, b.min[1]);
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
        for (int k = 0; k < D; ++k) n[k] = latticeCount(b.min[k], b.max[k], sd.dx);
        for (long k = 0; k < n[2]; ++k)
            for (long j = 0; j < n[1]; ++j)
                for (long i = 0; i < n[0]; ++i)
                    fluid.push_back({b.min[0] + (double(i) + 0.5) * sd.dx, b.min[1] + (double(j) + 0.5) * sd.dx,
                                     D == 3 ? b.min[2] + (double(k) + 0.5) * sd.dx : 0.0});
    }
    if (fluid.empty()) throw Error("seedDict: the fluid blocks hold no particle at dx = " + std::to_string(sd.dx));

    // Boundary particles; a point within 1e-6 spacing of an earlier one (a shared vertex of two shapes) is
    // dropped, so walls and obstacles that touch are not doubled.
    std::vector<Point3> wall;
    std::set<std::tuple<long long, long long, long long>> seen;
    for (const auto& shape : sd.boundaries) {
        std::vector<Point3> pts;
        if (shape.type == BoundaryShape::Type::box) {
            seedBoxSurface(shape.box, shape.spacing, D, pts);
        } else {
            for (std::size_t k = 0; k + 1 < shape.points.size(); ++k)
                seedSegment(shape.points[k], shape.points[k + 1], shape.spacing, pts);
            pts.push_back(shape.points.back());
        }
        double q = 1e-6 * shape.spacing;
        for (const auto& p : pts) {
            auto key = std::make_tuple(std::llround(p[0] / q), std::llround(p[1] / q), std::llround(p[2] / q));
            if (seen.insert(key).second) wall.push_back(p);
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
            double rho = eos.rho0;
            if (isFluid && sd.hydrostatic)
                rho = taitDensity(eos, hydrostaticPressure(eos.rho0, gMagnitude, std::max(0.0, surface - p[1])));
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

template ParticleSet<2> seedParticles<2>(const SeedDict&, const CaseMeta&, const TaitParams<double>&, double, SeedCounts&);
template ParticleSet<3> seedParticles<3>(const SeedDict&, const CaseMeta&, const TaitParams<double>&, double, SeedCounts&);

} // namespace sph
