#include "neighbours/NeighbourList.hpp"
#include "core/Error.hpp"
#include <algorithm>
#include <omp.h>

namespace sph {

template <int D>
template <class Visit>
void NeighbourList<D>::fill(std::size_t n, Visit&& visitCandidates, const std::array<const double*, D>& x,
                            double radius) {
    const double r2max = radius * radius;
    std::vector<std::uint32_t> count(n, 0);
    // Two passes (count, then fill) so the list is written in place without locks and in a fixed order.
    auto forNeighbours = [&](std::size_t i, auto&& emit) {
        visitCandidates(i, [&](std::uint32_t j) {
            if (j == i) return;
            double r2 = 0;
            for (int k = 0; k < D; ++k) {
                double d = x[k][i] - x[k][j];
                r2 += d * d;
            }
            if (r2 < r2max) emit(j);
        });
    };
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t c = 0;
        forNeighbours(i, [&](std::uint32_t) { ++c; });
        count[i] = c;
    }
    offsets_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + count[i];
    list_.resize(offsets_[n]);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t* out = list_.data() + offsets_[i];
        std::uint32_t c = 0;
        forNeighbours(i, [&](std::uint32_t j) { out[c++] = j; });
        if (key_)
            std::sort(out, out + c, [k = key_](std::uint32_t a, std::uint32_t b) { return k[a] < k[b]; });
        else
            std::sort(out, out + c);
    }
}

template <int D>
void NeighbourList<D>::buildCellList(const std::array<const double*, D>& x, std::size_t n, double radius,
                                     const double* domainMin, const double* domainMax) {
    if (n >= (1ull << 32)) throw Error("neighbour list: more than 2^32 particles");
    // Cells a hair wider than the radius: with cells exactly one radius wide, a pair one rounding inside the
    // radius across two cell edges can bin two cells apart and be lost.
    CellGrid<D, double> grid = makeCellGrid<D, double>(domainMin, domainMax, radius * (1 + 1e-9));
    const std::size_t nc = std::size_t(grid.numCells());
    // Counting sort of particle indices by cell: O(N + cells), stable, so cells list particles in index order.
    cellOfParticle_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        Vec<D, double> p;
        for (int k = 0; k < D; ++k) p[k] = x[k][i];
        cellOfParticle_[i] = std::uint32_t(grid.cellOf(p));
    }
    cellStart_.assign(nc + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cellStart_[cellOfParticle_[i] + 1];
    for (std::size_t c = 0; c < nc; ++c) cellStart_[c + 1] += cellStart_[c];
    sorted_.resize(n);
    {
        std::vector<std::uint32_t> cursor(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) sorted_[cursor[cellOfParticle_[i]]++] = std::uint32_t(i);
    }
    auto visit = [&](std::size_t i, auto&& f) {
        int ci[D];
        for (int k = 0; k < D; ++k) ci[k] = grid.coord(x[k][i], k);
        int lo[D], hi[D];
        for (int k = 0; k < D; ++k) {
            lo[k] = std::max(ci[k] - 1, 0);
            hi[k] = std::min(ci[k] + 1, grid.dims[k] - 1);
        }
        int c[D];
        auto visitCell = [&]() {
            int cell = grid.linear(c);
            for (std::uint32_t s = cellStart_[cell]; s < cellStart_[cell + 1]; ++s) f(sorted_[s]);
        };
        if constexpr (D == 2) {
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) visitCell();
        } else {
            for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
                for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                    for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) visitCell();
        }
    };
    fill(n, visit, x, radius);
}

template <int D>
void NeighbourList<D>::buildAllPairs(const std::array<const double*, D>& x, std::size_t n, double radius) {
    if (n >= (1ull << 32)) throw Error("neighbour list: more than 2^32 particles");
    auto visit = [&](std::size_t, auto&& f) {
        for (std::size_t j = 0; j < n; ++j) f(std::uint32_t(j));
    };
    fill(n, visit, x, radius);
}

template class NeighbourList<2>;
template class NeighbourList<3>;

} // namespace sph
