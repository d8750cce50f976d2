#pragma once
// Device helpers shared by the CUDA engine's kernels (StepKernels.cuh, CudaMdbc.cu): float4 packing, the
// halt test of the captured step loop, and the traversal of the cells around a point.
#include "engines/cuda/DeviceView.cuh"

namespace sph::cuda {

// The first D components of a float4 row, or of a float2 in 2D (PosLo<2>).
template <int D, class F> __device__ __forceinline__ Vec<D, float> xyz(F a) { // by value: one vector load
    Vec<D, float> r;
    r[0] = a.x;
    r[1] = a.y;
    if constexpr (D == 3)
        r[2] = a.z;
    return r;
}
template <int D> __device__ __forceinline__ float4 pack(const Vec<D, float>& v, float w) {
    return make_float4(v[0], v[1], D == 3 ? v[2] : 0.f, w);
}

// The low parts of the positions (PosLo<D>) back from a vector; xyz<D> reads them.
template <int D> __device__ __forceinline__ PosLo<D> packLo(const Vec<D, float>& v) {
    if constexpr (D == 3)
        return make_float4(v[0], v[1], v[2], 0.f);
    else
        return make_float2(v[0], v[1]);
}

// Float rounding of the cell bounds and of x +- w, ~16 ulp of the coordinates involved: taken off every gap
// and added to every chord, so the clipping never drops a cell the exact arithmetic would keep (also with no
// skin).
template <int D>
__device__ __forceinline__ float clipPad(const CellGrid<D, float>& g, int k, float x, float rho) {
    return 1e-6f * (fabsf(x) + fabsf(g.origin[k]) + rho);
}

// Distance from a coordinate to the extent of cell row c along one axis, less the rounding pad; the edge rows
// reach to infinity, since coordinates outside the grid are clamped into them.
template <int D>
__device__ __forceinline__ float rowGap(const CellGrid<D, float>& g, float cell, int k, int c, float x,
                                        float rho) {
    const float lo = c == 0 ? -1e30f : g.origin[k] + float(c) * cell;
    const float hi = c == g.dims[k] - 1 ? 1e30f : g.origin[k] + float(c + 1) * cell;
    return fmaxf(0.f, fmaxf(lo - x, x - hi) - clipPad<D>(g, k, x, rho));
}

// The first entry of cell c in the sorted arrays (c = numCells: n). The table is two-level
// (CellSortKernels.cuh): a 16-bit offset per cell from the first entry of its tile of kCellTile cells, and a
// 32-bit start per tile.
__device__ __forceinline__ std::uint32_t cellBegin(const std::uint32_t* tileStart,
                                                   const std::uint16_t* offset, int c) {
    return __ldg(&tileStart[c >> kCellTileShift]) + __ldg(&offset[c]);
}

// Visits the cell rows around x that can hold a neighbour. Cells are rho / R wide along y and z and rho / Rx
// along x (R = cellsPerReach, 1 to 3; Rx = R x splitX), rho = reach plus the skin (the cell rule of
// CudaEngine.cu): pairs within the reach now had sort-time positions within rho of x. Cells are numbered
// x-fastest, so the cells of a row are one contiguous range [begin, end) of the sorted arrays. Of the stencil
// only the rows that come within rho of x are visited (in 3D the (y, z) corners drop out), each clipped along
// x to the cells within the chord sqrt(rho^2 - gap^2): at R = 3 in 3D that leaves ~55 % of the stencil's
// candidates (bench/NOTES.md v8), and splitting the cells in two along x (Rx = 6) a further ~10 % fewer
// (v20). A particle left out lies beyond rho, so its pair term is exactly zero: sums are bit-identical to the
// full stencil's. DeviceView::clipRows = 0 (SPHFOAM_FULL_STENCIL=1) visits the whole stencil, for the A/B
// test.
template <int D, class F>
__device__ __forceinline__ void forEachCellRow(const DeviceView<D>& v, const Vec<D, float>& x, F&& f) {
    const CellGrid<D, float>& g = v.grid;
    const int R = v.cellsPerReach, Rx = R * v.splitX;
    int c[D];
    for (int k = 0; k < D; ++k)
        c[k] = g.coord(x[k], k);
    const float cell = 1.f / g.invCell, rho = float(R) * cell, rho2 = rho * rho;
    const int x0 = max(c[0] - Rx, 0), x1 = min(c[0] + Rx, g.dims[0] - 1);
    const int y0 = max(c[1] - R, 0), y1 = min(c[1] + R, g.dims[1] - 1);
    int z0 = 0, z1 = 0;
    if constexpr (D == 3) {
        z0 = max(c[2] - R, 0);
        z1 = min(c[2] + R, g.dims[2] - 1);
    }
    for (int z = z0; z <= z1; ++z) {
        float dz2 = 0.f;
        if constexpr (D == 3) {
            const float dz = rowGap<D>(g, cell, 2, z, x[2], rho);
            dz2 = dz * dz;
        }
        for (int y = y0; y <= y1; ++y) {
            const float dy = rowGap<D>(g, cell, 1, y, x[1], rho);
            const float h2 = rho2 - dz2 - dy * dy;
            if (v.clipRows && h2 < 0.f)
                continue;
            const float w = sqrtf(fmaxf(h2, 0.f)) + clipPad<D>(g, 0, x[0], rho);
            const int xa = v.clipRows ? max(g.coord(x[0] - w, 0), x0) : x0;
            const int xb = v.clipRows ? min(g.coord(x[0] + w, 0), x1) : x1;
            const int row = (z * g.dims[1] + y) * g.dims[0];
            f(cellBegin(v.cellTileStart, v.cellOffset, row + xa),
              cellBegin(v.cellTileStart, v.cellOffset, row + xb + 1));
        }
    }
}

template <int D, class F>
__device__ __forceinline__ void forEachCandidate(const DeviceView<D>& v, const Vec<D, float>& x, F&& f) {
    forEachCellRow<D>(v, x, [&](std::uint32_t b, std::uint32_t e) {
        for (std::uint32_t j = b; j < e; ++j)
            f(j);
    });
}

// The candidates of particle i in the one-thread force kernel: its neighbour list where the engine built one
// and it fits (CudaNeighbourList.cu), else the cells around x. Either way the entries within reach come in
// increasing order, so the sums are the same bit for bit.
template <int D, class F>
__device__ __forceinline__ void forEachForceCandidate(const DeviceView<D>& v, int i, const Vec<D, float>& x,
                                                      F&& f) {
    if (v.list.entries) {
        const std::uint32_t count = __ldg(&v.list.count[i]);
        if (count <= v.list.capacity) {
            const std::uint32_t* e = v.list.entries + i;
            for (std::uint32_t k = 0; k < count; ++k)
                f(__ldg(e + std::size_t(k) * v.list.stride));
            return;
        }
    }
    forEachCandidate<D>(v, x, f);
}

} // namespace sph::cuda
