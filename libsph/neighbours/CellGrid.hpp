#pragma once
// The uniform cell grid both engines bin particles into. Cells are at least one interaction radius wide, so
// every neighbour of a particle lies in its own or an adjacent cell. Coordinates outside the grid are clamped
// to the edge cells: clamping is 1-Lipschitz in the cell index, so particles closer than one cell still land
// in adjacent cells and no pair is lost; it only adds candidates. The CUDA engine's grid may split the cells
// along x (splitX > 1, CellTraversal.cuh): its stencil then clips rows at a finer x granularity.
#include "core/Vec.hpp"
#include <cmath>

namespace sph {

template <int D, class T> struct CellGrid {
    Vec<D, T> origin;
    T invCell;   // 1 / cell size along y (and z): the cell size of every axis but x
    T invCellX;  // 1 / cell size along x: invCell times splitX
    int dims[D]; // cells per axis

    SPH_HD T inverseCellSize(int k) const { return k == 0 ? invCellX : invCell; }
    SPH_HD int coord(T x, int k) const {
        int c = int(floor((x - origin[k]) * inverseCellSize(k)));
        return c < 0 ? 0 : (c >= dims[k] ? dims[k] - 1 : c);
    }
    // x-fastest linear index, so the cells of one row along x are contiguous.
    SPH_HD int linear(const int (&c)[D]) const {
        int idx = c[D - 1];
        for (int k = D - 2; k >= 0; --k)
            idx = idx * dims[k] + c[k];
        return idx;
    }
    SPH_HD int cellOf(const Vec<D, T>& x) const {
        int c[D];
        for (int k = 0; k < D; ++k)
            c[k] = coord(x[k], k);
        return linear(c);
    }
    SPH_HD long long numCells() const {
        long long n = 1;
        for (int k = 0; k < D; ++k)
            n *= dims[k];
        return n;
    }
};

// A grid over [lo, hi] with cells no smaller than minCell (along x minCell / splitX), capped at maxCells in
// total by widening cells.
template <int D, class T>
CellGrid<D, T> makeCellGrid(const double* lo, const double* hi, double minCell,
                            long long maxCells = 1ll << 28, int splitX = 1) {
    double cell = minCell;
    auto width = [&](int k) { return k == 0 ? cell / splitX : cell; };
    for (;;) {
        long long n = 1;
        for (int k = 0; k < D; ++k)
            n *= (long long)((hi[k] - lo[k]) / width(k)) + 1;
        if (n <= maxCells)
            break;
        cell *= 1.25;
    }
    CellGrid<D, T> g;
    for (int k = 0; k < D; ++k) {
        g.origin[k] = T(lo[k]);
        g.dims[k] = int((hi[k] - lo[k]) / width(k)) + 1;
    }
    g.invCell = T(1.0 / cell);
    g.invCellX = T(double(splitX) / cell);
    return g;
}

} // namespace sph
