#include "seed/GhostNodes.hpp"
#include "core/Error.hpp"
#include "seed/BoundaryShapes.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <set>
#include <tuple>

namespace sph {

namespace {

using Side = BoundaryShape::LayerSide;

// The lattice spacing of a box along axis k, as seedBoxLattice lays it out.
double boxSpacing(const BoundaryShape& shape, int k) {
    const double len = shape.box.max[k] - shape.box.min[k];
    return len / double(std::max(1l, std::lround(len / shape.spacing)));
}

Point3 nearestOnTank(const BoundaryShape& shape, int dimension, const Point3& x) {
    Point3 p = x;
    for (int k = 0; k < dimension; ++k) {
        const double h = 0.5 * boxSpacing(shape, k);
        const double lo = shape.box.min[k] + h;
        const double hi =
            (shape.openTop && k == 1) ? std::numeric_limits<double>::infinity() : shape.box.max[k] - h;
        p[k] = std::max(lo, std::min(x[k], hi));
    }
    return p;
}

Point3 nearestOnObstacle(const BoundaryShape& shape, int dimension, const Point3& x) {
    double lo[3], hi[3], dLo[3], dHi[3];
    double dmin = std::numeric_limits<double>::infinity();
    for (int k = 0; k < dimension; ++k) {
        const double h = 0.5 * boxSpacing(shape, k);
        lo[k] = shape.box.min[k] - h;
        hi[k] = shape.box.max[k] + h;
        dLo[k] = x[k] - lo[k];
        dHi[k] = (shape.openTop && k == 1) ? std::numeric_limits<double>::infinity() : hi[k] - x[k];
        dmin = std::min({dmin, dLo[k], dHi[k]});
    }
    const double tol = 1e-6 * shape.spacing;
    Point3 p = x;
    for (int k = 0; k < dimension; ++k) {
        if (dLo[k] <= dmin + tol)
            p[k] = lo[k];
        else if (dHi[k] <= dmin + tol)
            p[k] = hi[k];
    }
    return p;
}

Point3 nearestOnPolyline(const BoundaryShape& shape, const Point3& x) {
    if (shape.layerSide != Side::left && shape.layerSide != Side::right)
        throw Error(fmt::format("seedDict: boundaries '{}': boundaryForce type mdbc needs layerSide (left | "
                                "right) on a polyline, to know which side the fluid is on",
                                shape.name));
    const std::vector<Point3> q = offsetPolyline(shape, -0.5 * shape.spacing);
    Point3 best = q.front();
    double bestD2 = std::numeric_limits<double>::infinity();
    const double tol2 = 1e-12 * shape.spacing * shape.spacing;
    for (std::size_t k = 0; k + 1 < q.size(); ++k) {
        const double ex = q[k + 1][0] - q[k][0], ey = q[k + 1][1] - q[k][1];
        const double len2 = ex * ex + ey * ey;
        double t = len2 > 0 ? ((x[0] - q[k][0]) * ex + (x[1] - q[k][1]) * ey) / len2 : 0.0;
        t = std::max(0.0, std::min(1.0, t));
        const Point3 p{q[k][0] + t * ex, q[k][1] + t * ey, 0};
        const double d2 = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]);
        if (d2 < bestD2 - tol2) { // the first segment of equal distance: a shared vertex is the same point
            bestD2 = d2;
            best = p;
        }
    }
    return best;
}

using Key = std::tuple<long long, long long, long long>;
Key quantise(const Point3& p, double q) {
    return {std::llround(p[0] / q), std::llround(p[1] / q), std::llround(p[2] / q)};
}

} // namespace

Point3 ghostNode(const BoundaryShape& shape, int dimension, const Point3& x) {
    Point3 p;
    if (shape.type == BoundaryShape::Type::polyline)
        p = nearestOnPolyline(shape, x);
    else if (shape.layerSide == Side::inside)
        p = nearestOnObstacle(shape, dimension, x);
    else
        p = nearestOnTank(shape, dimension, x);
    Point3 g{0, 0, 0};
    for (int k = 0; k < dimension; ++k)
        g[k] = 2 * p[k] - x[k];
    return g;
}

template <int D> BoundaryGhosts<D> makeBoundaryGhosts(const SeedDict& sd, const ParticleSet<D>& ps) {
    // The seeded positions of each shape, quantised as sphSeed does to drop coincident points.
    std::vector<std::set<Key>> seeded(sd.boundaries.size());
    for (std::size_t s = 0; s < sd.boundaries.size(); ++s) {
        std::vector<Point3> pts;
        seedBoundaryShape(sd.boundaries[s], D, pts);
        for (const auto& p : pts)
            seeded[s].insert(quantise(p, 1e-6 * sd.boundaries[s].spacing));
    }
    std::vector<std::pair<std::int64_t, Vec<D, double>>> rows;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::boundary)
            continue;
        Point3 x{0, 0, 0};
        for (int k = 0; k < D; ++k)
            x[k] = ps.x[k][i];
        std::size_t s = 0;
        while (s < seeded.size() && !seeded[s].count(quantise(x, 1e-6 * sd.boundaries[s].spacing)))
            ++s;
        if (s == seeded.size())
            throw Error(
                fmt::format("mdbc: boundary particle id {} at ({}) lies on no boundary of system/seedDict, "
                            "so it has no ghost node (was the state seeded from another seedDict?)",
                            ps.id[i], fmt::join(x.begin(), x.begin() + D, ", ")));
        const Point3 g = ghostNode(sd.boundaries[s], D, x);
        Vec<D, double> gv;
        for (int k = 0; k < D; ++k)
            gv[k] = g[k];
        rows.push_back({ps.id[i], gv});
    }
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    BoundaryGhosts<D> t;
    for (const auto& r : rows) {
        if (!t.ids.empty() && t.ids.back() == r.first)
            throw Error(fmt::format("mdbc: boundary particle id {} appears twice in the state", r.first));
        t.ids.push_back(r.first);
        t.position.push_back(r.second);
    }
    return t;
}

template BoundaryGhosts<2> makeBoundaryGhosts<2>(const SeedDict&, const ParticleSet<2>&);
template BoundaryGhosts<3> makeBoundaryGhosts<3>(const SeedDict&, const ParticleSet<3>&);

} // namespace sph
