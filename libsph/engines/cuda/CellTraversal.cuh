#pragma once
// Device helpers shared by the CUDA engine's kernels (StepKernels.cuh, CudaMdbc.cu): float4 packing, the
// halt test of the captured step loop, and the traversal of the cells around a point.
#include "engines/cuda/DeviceView.cuh"

namespace sph::cuda {

template <int D> __device__ __forceinline__ Vec<D, float> xyz(float4 a) {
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

// A step stops when the advance is done or faulted, and also when the skin is used up: the rest of the
// graph's steps are skipped until the next graph launch, which starts with the sort.
__device__ __forceinline__ bool halted(const Control* c) {
    return c->done | c->fault | c->needSort;
}

// Visits the rows of the (2R+1)^D cells around x, R = cells per interaction reach (1 or 2). Cells are
// numbered x-fastest, so the cells of a row are one contiguous range [begin, end) of the sorted arrays.
// Smaller cells (R = 2) test fewer candidates: in 3D 5^3 cells of reach/2 hold ~58 % of the particles of 3^3
// cells of reach.
template <int D, class F>
__device__ __forceinline__ void forEachCellRow(const CellGrid<D, float>& g, int R,
                                               const std::uint32_t* cellStart, const Vec<D, float>& x,
                                               F&& f) {
    int c[D];
    for (int k = 0; k < D; ++k)
        c[k] = g.coord(x[k], k);
    const int x0 = max(c[0] - R, 0), x1 = min(c[0] + R, g.dims[0] - 1);
    const int y0 = max(c[1] - R, 0), y1 = min(c[1] + R, g.dims[1] - 1);
    int z0 = 0, z1 = 0;
    if constexpr (D == 3) {
        z0 = max(c[2] - R, 0);
        z1 = min(c[2] + R, g.dims[2] - 1);
    }
    for (int z = z0; z <= z1; ++z)
        for (int y = y0; y <= y1; ++y) {
            int row = (z * g.dims[1] + y) * g.dims[0];
            f(cellStart[row + x0], cellStart[row + x1 + 1]);
        }
}

template <int D, class F>
__device__ __forceinline__ void forEachCandidate(const CellGrid<D, float>& g, int R,
                                                 const std::uint32_t* cellStart, const Vec<D, float>& x,
                                                 F&& f) {
    forEachCellRow<D>(g, R, cellStart, x, [&](std::uint32_t b, std::uint32_t e) {
        for (std::uint32_t j = b; j < e; ++j)
            f(j);
    });
}

} // namespace sph::cuda
