#include "seed/BoundaryShapes.hpp"
#include "core/Error.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace sph {

// The polyline offset by distance d to one side (d > 0: the chosen side), with mitred corners: each inner
// vertex moves to the intersection of the two offset segments, p + d (n1 + n2) / (1 + n1 . n2) for the unit
// normals n1, n2 of the segments on either side, so a right-angled corner moves by d along both normals and
// the offset lines stay on the lattice of spacing d of an axis-aligned polyline. The ends move along the
// normal of their segment.
std::vector<Point3> offsetPolyline(const BoundaryShape& shape, double d) {
    const auto& p = shape.points;
    const double sign =
        shape.layerSide == BoundaryShape::LayerSide::left ? 1.0 : -1.0; // left of (tx, ty) is (-ty, tx)
    std::vector<std::array<double, 2>> normal;
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
        const double tx = p[k + 1][0] - p[k][0], ty = p[k + 1][1] - p[k][1], len = std::hypot(tx, ty);
        if (!(len > 0))
            throw Error(
                fmt::format("seedDict: boundaries '{}': points {} and {} coincide", shape.name, k, k + 1));
        normal.push_back({-sign * ty / len, sign * tx / len});
    }
    std::vector<Point3> q(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
        std::array<double, 2> n;
        if (k == 0 || k + 1 == p.size()) {
            n = normal[k == 0 ? 0 : k - 1];
        } else {
            const auto& a = normal[k - 1];
            const auto& b = normal[k];
            const double c = 1 + a[0] * b[0] + a[1] * b[1];
            if (c < 1e-6)
                throw Error(
                    fmt::format("seedDict: boundaries '{}': the polyline turns back on itself at point {}; "
                                "layers cannot be offset there",
                                shape.name, k));
            n = {(a[0] + b[0]) / c, (a[1] + b[1]) / c};
        }
        q[k] = {p[k][0] + d * n[0], p[k][1] + d * n[1], 0};
    }
    // An offset segment that reverses (or shrinks below a spacing) means the layers collapse inside the
    // shape.
    for (std::size_t k = 0; k + 1 < p.size(); ++k) {
        const double tx = p[k + 1][0] - p[k][0], ty = p[k + 1][1] - p[k][1];
        const double ux = q[k + 1][0] - q[k][0], uy = q[k + 1][1] - q[k][1];
        if (d > 0 && (tx * ux + ty * uy) < 0.5 * shape.spacing * std::hypot(tx, ty))
            throw Error(
                fmt::format("seedDict: boundaries '{}': {} layers of spacing {} m do not fit: segment {} "
                            "collapses at layer distance {} m",
                            shape.name, shape.layers, shape.spacing, k, d));
    }
    return q;
}

namespace {

using Side = BoundaryShape::LayerSide;

// Points along a segment a->b at a spacing as close to s as fits a whole number of intervals; the end point b
// is left to the next segment (or added by the caller) so shared vertices are seeded once.
void seedSegment(const Point3& a, const Point3& b, double s, std::vector<Point3>& out) {
    double len = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                           (b[2] - a[2]) * (b[2] - a[2]));
    long n = std::max(1l, std::lround(len / s));
    for (long k = 0; k < n; ++k) {
        double t = double(k) / double(n);
        out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
}

void seedPolyline(const BoundaryShape& shape, std::vector<Point3>& out) {
    for (int l = 0; l < shape.layers; ++l) {
        const std::vector<Point3> q = l == 0 ? shape.points : offsetPolyline(shape, l * shape.spacing);
        for (std::size_t k = 0; k + 1 < q.size(); ++k)
            seedSegment(q[k], q[k + 1], shape.spacing, out);
        out.push_back(q.back());
    }
}

// A box on a lattice of spacing s_k = (max_k - min_k) / n_k, n_k = round((max_k - min_k) / s), index i_k = 0
// at min_k and n_k at max_k. One layer is the surface (some i_k = 0 or n_k). Layer l (0 .. layers-1) is
//  - outside: the surface of the box grown by l s_k in every direction (indices -l .. n_k + l);
//  - inside: the lattice sites l sites in from the nearest face (min_k min(i_k, n_k - i_k) = l).
// openTop leaves out the top face (y = max) and grows no layer above it: the side walls end at y = max.
// The loop order (x outermost) is that of the single-layer seeder, so one layer seeds as before.
template <int D> void seedBoxLattice(const BoundaryShape& shape, std::vector<Point3>& out) {
    const Box& b = shape.box;
    const long L = shape.layers - 1;
    const bool outside = shape.layerSide == Side::outside;
    long n[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int k = 0; k < D; ++k) {
        n[k] = std::max(1l, std::lround((b.max[k] - b.min[k]) / shape.spacing));
        lo[k] = outside ? -L : 0;
        hi[k] = outside ? n[k] + L : n[k];
    }
    if (outside && shape.openTop)
        hi[1] = n[1];
    // Inward layers beyond the middle of the box simply fill it: a solid obstacle (layers large enough).
    for (long i = lo[0]; i <= hi[0]; ++i)
        for (long j = lo[1]; j <= hi[1]; ++j)
            for (long k = lo[2]; k <= hi[2]; ++k) {
                const long idx[3] = {i, j, k};
                bool seed = false;
                if (outside) {
                    // on or outside the surface: some index at or beyond a face (no top face when open)
                    for (int a = 0; a < D; ++a) {
                        const bool topOpen = shape.openTop && a == 1;
                        seed = seed || idx[a] <= 0 || (!topOpen && idx[a] >= n[a]);
                    }
                } else {
                    long depth = 1l << 40; // lattice sites to the nearest face (the open top not counted)
                    for (int a = 0; a < D; ++a) {
                        depth = std::min(depth, idx[a]);
                        if (!(shape.openTop && a == 1))
                            depth = std::min(depth, n[a] - idx[a]);
                    }
                    seed = depth <= L;
                }
                if (!seed)
                    continue;
                Point3 p{0, 0, 0};
                for (int a = 0; a < D; ++a)
                    p[a] = b.min[a] + (b.max[a] - b.min[a]) * double(idx[a]) /
                                          double(n[a]); // as the single-layer seeder rounds
                out.push_back(p);
            }
}

// The 2D outline of one layer, as the original seeder walks it (anticlockwise from min).
void seedBoxOutline2D(const Box& b, double s, std::vector<Point3>& out) {
    Point3 p0{b.min[0], b.min[1], 0}, p1{b.max[0], b.min[1], 0}, p2{b.max[0], b.max[1], 0},
        p3{b.min[0], b.max[1], 0};
    seedSegment(p0, p1, s, out);
    seedSegment(p1, p2, s, out);
    seedSegment(p2, p3, s, out);
    seedSegment(p3, p0, s, out);
}

} // namespace

void seedBoundaryShape(const BoundaryShape& shape, int dimension, std::vector<Point3>& out) {
    if (shape.type == BoundaryShape::Type::polyline) {
        seedPolyline(shape, out);
    } else if (dimension == 2 && shape.layers == 1 && !shape.openTop) {
        seedBoxOutline2D(shape.box, shape.spacing, out); // the single-layer outline, in its original order
    } else if (dimension == 2) {
        seedBoxLattice<2>(shape, out);
    } else {
        seedBoxLattice<3>(shape, out);
    }
}

} // namespace sph
