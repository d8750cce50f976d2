// Neighbour search: the cell list must give exactly the all-pairs list (same neighbours, same order) on
// random clouds, on points sitting exactly on cell edges, and on points outside the domain (clamped).
#include "neighbours/NeighbourList.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace sph;

namespace {

template <int D> struct Cloud {
    std::array<std::vector<double>, D> x;
    void add(const std::array<double, D>& p) {
        for (int k = 0; k < D; ++k)
            x[k].push_back(p[k]);
    }
    std::size_t size() const { return x[0].size(); }
    std::array<const double*, D> ptrs() const {
        std::array<const double*, D> p;
        for (int k = 0; k < D; ++k)
            p[k] = x[k].data();
        return p;
    }
};

// Compares the two lists entry by entry and returns the number of pairs found.
template <int D>
std::size_t expectSameLists(const Cloud<D>& c, double radius, const double* lo, const double* hi) {
    NeighbourList<D> cell, all;
    cell.buildCellList(c.ptrs(), c.size(), radius, lo, hi);
    all.buildAllPairs(c.ptrs(), c.size(), radius);
    EXPECT_EQ(cell.size(), c.size());
    EXPECT_EQ(all.size(), c.size());
    EXPECT_EQ(cell.totalPairs(), all.totalPairs());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        std::vector<std::uint32_t> a(cell.begin(i), cell.end(i)), b(all.begin(i), all.end(i));
        if (a != b && mismatches++ < 5) {
            std::string p, missed;
            for (int k = 0; k < D; ++k)
                p += std::to_string(c.x[k][i]) + " ";
            for (std::uint32_t j : b)
                if (std::find(a.begin(), a.end(), j) == a.end()) {
                    double r2 = 0;
                    for (int k = 0; k < D; ++k)
                        r2 += (c.x[k][i] - c.x[k][j]) * (c.x[k][i] - c.x[k][j]);
                    char buf[96];
                    std::snprintf(buf, sizeof buf, " %u (1 - r/radius = %.3g)", j,
                                  1 - std::sqrt(r2) / radius);
                    missed += buf;
                }
            ADD_FAILURE() << "particle " << i << " at (" << p << "): cell list has " << a.size()
                          << " neighbours, all pairs " << b.size() << "; missed:" << missed;
        }
    }
    EXPECT_EQ(mismatches, 0u);
    // the all-pairs reference itself: symmetric, self excluded, sorted, every pair within the radius
    for (std::size_t i = 0; i < c.size(); ++i)
        for (const std::uint32_t* j = all.begin(i); j != all.end(i); ++j) {
            EXPECT_NE(*j, i);
            if (j + 1 != all.end(i))
                EXPECT_LT(*j, *(j + 1));
            double r2 = 0;
            for (int k = 0; k < D; ++k)
                r2 += (c.x[k][i] - c.x[k][*j]) * (c.x[k][i] - c.x[k][*j]);
            EXPECT_LT(r2, radius * radius);
            EXPECT_TRUE(std::binary_search(all.begin(*j), all.end(*j), std::uint32_t(i)));
        }
    return all.totalPairs();
}

// A random cloud over a domain [lo, hi], plus points on cell edges (a coordinate on an exact multiple of the
// cell size from the grid origin, where the cell index flips) with partners across the edge at random
// distances just inside the radius, the last representable point before an edge, and points outside the
// domain on every side (clamped into the edge cells), some far away.
template <int D>
Cloud<D> makeCloud(std::mt19937_64& rng, double radius, const double* lo, const double* hi,
                   std::size_t nRandom) {
    Cloud<D> c;
    std::uniform_real_distribution<double> u(0, 1);
    std::array<double, D> p;
    for (std::size_t n = 0; n < nRandom; ++n) {
        for (int k = 0; k < D; ++k)
            p[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
        c.add(p);
    }
    // cell edges: the grid origin is lo and the cell is the radius (the domain is small enough not to widen
    // it)
    std::uniform_int_distribution<int> cellIdx(0, int((hi[0] - lo[0]) / radius));
    for (int n = 0; n < 300; ++n) {
        const int edgeAxis = n % D;
        for (int k = 0; k < D; ++k)
            p[k] = k == edgeAxis ? lo[k] + cellIdx(rng) * radius : lo[k] + u(rng) * (hi[k] - lo[k]);
        c.add(p);
        // partners across the edge, just inside the radius and at a random distance, along the edge's axis
        auto q = p;
        q[edgeAxis] = p[edgeAxis] + radius * (1 - 1e-6 * u(rng));
        c.add(q);
        q[edgeAxis] = p[edgeAxis] - radius * (1 - 1e-6 * u(rng));
        c.add(q);
        q[edgeAxis] = p[edgeAxis] + radius * u(rng);
        c.add(q);
        // the last representable point of the previous cell
        q[edgeAxis] = std::nextafter(p[edgeAxis], -1e300);
        c.add(q);
    }
    // outside the domain: beyond each face (clamped into the edge cells), including far away
    for (int n = 0; n < 200; ++n) {
        for (int k = 0; k < D; ++k)
            p[k] = lo[k] + u(rng) * (hi[k] - lo[k]);
        const int axis = int(u(rng) * D);
        const double depth = (n % 4 == 0) ? 50 * radius * u(rng) : 1.5 * radius * u(rng);
        p[axis] = (n % 2) ? hi[axis] + depth : lo[axis] - depth;
        c.add(p);
        auto q = p; // a companion close by, also outside, and one inside across the domain face
        q[axis] += (n % 2 ? 0.4 : -0.4) * radius;
        c.add(q);
        q = p;
        q[axis] = (n % 2) ? hi[axis] - 0.3 * radius * u(rng) : lo[axis] + 0.3 * radius * u(rng);
        c.add(q);
    }
    // a tight cluster outside a corner: all of it lands in the corner cell
    for (int n = 0; n < 30; ++n) {
        for (int k = 0; k < D; ++k)
            p[k] = hi[k] + 0.3 * radius + 0.5 * radius * u(rng);
        c.add(p);
    }
    return c;
}

template <int D> void checkClouds(unsigned seed) {
    std::mt19937_64 rng(seed);
    const double lo2[3] = {-1.0, 0.0, -0.5}, hi2[3] = {2.0, 1.5, 0.75};
    for (double radius : {0.1, 0.1625, 0.25, 0.4875, 0.73}) {
        SCOPED_TRACE("D=" + std::to_string(D) + " radius=" + std::to_string(radius));
        const std::size_t n = D == 2 ? 1500 : 2500;
        auto c = makeCloud<D>(rng, radius, lo2, hi2, n);
        const std::size_t pairs = expectSameLists<D>(c, radius, lo2, hi2);
        EXPECT_GT(pairs, c.size()); // a real test: on average more than one neighbour
    }
}

} // namespace

TEST(NeighbourList, CellListEqualsAllPairs2D) {
    checkClouds<2>(2024);
}
TEST(NeighbourList, CellListEqualsAllPairs3D) {
    checkClouds<3>(4048);
}

// A regular lattice at spacing exactly equal to the radius times 1, 1/2 and 1/3: neighbours at exactly the
// radius are excluded, diagonal ones are counted by hand.
TEST(NeighbourList, LatticeCountsByHand2D) {
    const double radius = 0.25;
    Cloud<2> c;
    const int n = 12;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            c.add({i * radius / 2, j * radius / 2});
    const double lo[2] = {0, 0}, hi[2] = {(n - 1) * radius / 2, (n - 1) * radius / 2};
    expectSameLists<2>(c, radius, lo, hi);
    NeighbourList<2> nl;
    nl.buildCellList(c.ptrs(), c.size(), radius, lo, hi);
    // an interior point at spacing radius/2: offsets (+-1,0),(0,+-1),(+-1,+-1) are closer than the radius,
    // (+-2,0) is exactly at it (excluded), (+-2,+-1) is beyond
    EXPECT_EQ(nl.numNeighbours(5 * n + 5), 8);
    // the corner: (1,0),(0,1),(1,1)
    EXPECT_EQ(nl.numNeighbours(0), 3);
}

TEST(NeighbourList, EmptyAndSingle) {
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    Cloud<3> c;
    NeighbourList<3> nl;
    nl.buildCellList(c.ptrs(), 0, 0.1, lo, hi);
    EXPECT_EQ(nl.size(), 0u);
    c.add({0.5, 0.5, 0.5});
    nl.buildCellList(c.ptrs(), 1, 0.1, lo, hi);
    ASSERT_EQ(nl.size(), 1u);
    EXPECT_EQ(nl.numNeighbours(0), 0);
    // two coincident points are neighbours of each other
    c.add({0.5, 0.5, 0.5});
    nl.buildCellList(c.ptrs(), 2, 0.1, lo, hi);
    EXPECT_EQ(nl.numNeighbours(0), 1);
    EXPECT_EQ(nl.neighbour(1, 0), 0u);
}

// Particles exactly on cell edges, on a lattice of spacing equal to the radius (every coordinate an exact
// multiple of the cell size from the grid origin), and pairs whose distance is one rounding short of the
// radius straddling two consecutive cell edges. The all-pairs search counts such a pair (r < radius in
// floating point); the cell list must too. With the cell width exactly the radius, floor((x - origin) / cell)
// of the two ends can differ by two after rounding, and the pair is lost: this fails as long as
// NeighbourList::buildCellList sizes the cells with the radius itself (makeCellGrid(lo, hi, radius)); a cell
// a relative 1e-9 wider than the radius (far above the ~1e-16 * cell-index rounding of the index) fixes it
// and changes nothing else, since the pair cut stays r2 < radius^2.
template <int D> void checkLatticeOnCellEdges(double radius) {
    const double lo[3] = {-1.0, 0.11, -0.37}, hi[3] = {2.0, 1.5, 0.75};
    Cloud<D> c;
    int n[3];
    for (int k = 0; k < D; ++k)
        n[k] = int((hi[k] - lo[k]) / radius);
    const int nz = D == 3 ? n[2] : 0;
    for (int iz = 0; iz <= nz; ++iz)
        for (int iy = 0; iy <= n[1]; ++iy)
            for (int ix = 0; ix <= n[0]; ++ix) {
                std::array<double, D> p;
                p[0] = lo[0] + ix * radius;
                p[1] = lo[1] + iy * radius;
                if constexpr (D == 3)
                    p[2] = lo[2] + iz * radius;
                c.add(p);
            }
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0, 1);
    for (int m = 0; m < 200; ++m) {
        const int k = 1 + int(u(rng) * (n[0] - 2));
        std::array<double, D> a, b;
        for (int d = 1; d < D; ++d)
            a[d] = b[d] = lo[d] + u(rng) * (hi[d] - lo[d]);
        a[0] = std::nextafter(lo[0] + k * radius, -1e300);
        // the farthest b (to a few roundings) with (b - a)^2 < radius^2 as the pair loops compute it
        for (int j = 0; j < 64; ++j) {
            b[0] = a[0] + radius * (1 - j * 1.1102230246251565e-16);
            if ((b[0] - a[0]) * (b[0] - a[0]) < radius * radius)
                break;
        }
        ASSERT_LT((b[0] - a[0]) * (b[0] - a[0]), radius * radius);
        c.add(a);
        c.add(b);
    }
    expectSameLists<D>(c, radius, lo, hi);
}

TEST(NeighbourList, PairsOneRoundingInsideTheRadiusOnCellEdges) {
    for (double radius : {0.1, 0.1625, 0.3, 0.4875, 0.13, 0.07}) {
        SCOPED_TRACE("radius=" + std::to_string(radius));
        checkLatticeOnCellEdges<2>(radius);
        checkLatticeOnCellEdges<3>(radius);
    }
}

// The CUDA engine's grid splits its cells along x (makeCellGrid's splitX, CellTraversal.cuh): the x axis then
// has splitX times the cells of width minCell / splitX, the other axes keep minCell, and the cells of one row
// along x stay contiguous in the linear index.
TEST(CellGrid, SplitAlongXHalvesOnlyTheXCells) {
    const double lo[3] = {0.0, -1.0, 2.0}, hi[3] = {1.0, 1.0, 2.5};
    const CellGrid<3, double> plain = makeCellGrid<3, double>(lo, hi, 0.125);
    const CellGrid<3, double> split = makeCellGrid<3, double>(lo, hi, 0.125, 1ll << 28, 2);
    EXPECT_EQ(plain.dims[0], 9);
    EXPECT_EQ(split.dims[0], 17);
    EXPECT_EQ(split.dims[1], plain.dims[1]);
    EXPECT_EQ(split.dims[2], plain.dims[2]);
    EXPECT_EQ(plain.invCellX, plain.invCell);
    const Vec<3, double> p{{0.26, 0.05, 2.33}};
    EXPECT_EQ(plain.coord(p[0], 0), 2);
    EXPECT_EQ(split.coord(p[0], 0), 4);
    EXPECT_EQ(split.coord(p[1], 1), plain.coord(p[1], 1));
    EXPECT_EQ(split.coord(p[2], 2), plain.coord(p[2], 2));
    const Vec<3, double> q{{0.3225, 0.05, 2.33}}; // the next x cell of the same row
    EXPECT_EQ(split.cellOf(q), split.cellOf(p) + 1);
    // the cap on the cell count widens the cells of every axis alike
    const CellGrid<3, double> capped = makeCellGrid<3, double>(lo, hi, 0.125, 1000, 2);
    EXPECT_LE(capped.numCells(), 1000);
    EXPECT_DOUBLE_EQ(capped.invCellX, 2 * capped.invCell);
}
