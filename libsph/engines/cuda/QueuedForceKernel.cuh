#pragma once
// The one-thread force kernel with a warp-synchronous hit queue (bench/NOTES.md v19), for the cell walk in 3D
// without the neighbour list (issue 3's 128 bytes per particle).
//
// Why: in kForceThread the 32 particles of a warp test their candidates in lockstep and run the pair branch
// whenever any lane hits, which at a ~45 % hit rate is nearly every candidate: the warp pays ~125 pair
// instructions per candidate, not per neighbour (v14's profile). Here each lane only tests its candidates and
// queues the hits (entry indices, in shared memory); whenever some lane's queue is full, every lane takes
// kQueueRound pairs from its own queue, so the pair physics runs with nearly every lane busy. The neighbour
// list (v14) removed the same waste at 4 B per entry of global memory (~1.1 KB per particle in 3D); the queue
// costs 4 B per entry of shared memory per thread and no global bytes.
//
// The loop over the stencil rows is warp-uniform: every lane walks the same relative row (dz, dy) of its own
// stencil, for as many candidates as the longest lane's row has, so that the warp votes (__any_sync) are
// reached by all 32 lanes. Each lane still visits exactly its own rows, clipped as forEachCellRow clips them,
// in increasing row order and increasing entry order within a row: its hits come in increasing entry order,
// as in the plain cell walk and the neighbour list, so the sums are the same bit for bit
// (CudaStencil.QueuedForceEqualsThePlainKernel, passed on an H200 in session 20).
//
// Measured slower than the plain walk (session 20, H200: 3D -5 to -6 %, 2D -15 %), so it runs only with
// SPHFOAM_FORCE_QUEUE=1 (CudaForceLaunch.cu); why the estimate failed is not yet profiled (gpu_run.sh stage
// qprofile compares the two kernels' instructions, active lanes and stalls).
#include "engines/cuda/StepKernels.cuh"

namespace sph::cuda {

constexpr int kQueueDepth = 16; // hits one lane may hold (a power of two): 8 KB of shared memory per block
constexpr int kQueueRound = 8;  // pairs each lane takes when some lane's queue is full
constexpr int kQueueBlock = 128;

// The entries [begin, end) of lane's stencil row (dz, dy) around its cell c, clipped to the chord as
// forEachCellRow does (the same bounds, so the same candidates); empty outside the grid or beyond reach.
template <int D>
__device__ __forceinline__ void stencilRow(const DeviceView<D>& v, const Vec<D, float>& x, const int (&c)[D],
                                           int dz, int dy, std::uint32_t& begin, std::uint32_t& end) {
    begin = end = 0;
    const CellGrid<D, float>& g = v.grid;
    const int R = v.cellsPerReach;
    const float cell = 1.f / g.invCell, rho = float(R) * cell, rho2 = rho * rho;
    int z = 0;
    float dz2 = 0.f;
    if constexpr (D == 3) {
        z = c[2] + dz;
        if (z < 0 || z >= g.dims[2])
            return;
        const float gz = rowGap<D>(g, cell, 2, z, x[2], rho);
        dz2 = gz * gz;
    }
    const int y = c[1] + dy;
    if (y < 0 || y >= g.dims[1])
        return;
    const float gy = rowGap<D>(g, cell, 1, y, x[1], rho);
    const float h2 = rho2 - dz2 - gy * gy;
    if (v.clipRows && h2 < 0.f)
        return;
    const int x0 = max(c[0] - R, 0), x1 = min(c[0] + R, g.dims[0] - 1);
    const float w = sqrtf(fmaxf(h2, 0.f)) + clipPad<D>(g, 0, x[0], rho);
    const int xa = v.clipRows ? max(g.coord(x[0] - w, 0), x0) : x0;
    const int xb = v.clipRows ? min(g.coord(x[0] + w, 0), x1) : x1;
    const int row = (z * g.dims[1] + y) * g.dims[0];
    begin = v.cellStart[row + xa];
    end = v.cellStart[row + xb + 1];
}

template <int D, int MinBlocks = 1, class Scheme = AnyScheme>
__global__ void __launch_bounds__(kQueueBlock, MinBlocks)
    kForceQueued(DeviceView<D> v, float4* Ra, float4* Rb, int reduceDt, int onlyIfRatesInvalid) {
    const Control* ctrl = v.ctrl;
    if (halted(ctrl) || (onlyIfRatesInvalid && ctrl->ratesValid))
        return; // the whole grid: the control block is the same for every thread
    __shared__ std::uint32_t queue[kQueueDepth * kQueueBlock];
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    const std::uint32_t iSlot = i < v.n && inForcePass(v, i) ? v.slot[i] : kHaloBit;
    const bool iBoundary = iSlot & kBoundaryBit;
    const auto& prm = v.prm;
    // As kForceThread: fluid entries, and DBC boundary entries for their density rate; halo copies none.
    const bool active = !(iSlot & kHaloBit) && (!iBoundary || Scheme::boundary(prm) == BoundaryType::dynamic);
    float dtLocal = FLT_MAX;
    if (__any_sync(0xffffffffu, active)) { // warp-uniform: a warp of halo copies skips the walk
        const float4 a = active ? v.A[i] : make_float4(0.f, 0.f, 0.f, 0.f);
        const float4 b = active ? v.B[i] : make_float4(0.f, 0.f, 0.f, 0.f);
        const FluidState<D, float> si = fluidStateFromRow<D, float>(prm, xyz<D>(a), xyz<D>(b), a.w, b.w,
                                                                    iBoundary ? v.massBoundary : v.massFluid);
        ParticleRates<D, float> r = ParticleRates<D, float>::zero();
        const float reach2 = fmaxf(prm.kernel.radius * prm.kernel.radius, prm.lj.r0 * prm.lj.r0);
        std::uint32_t* q = queue + threadIdx.x; // slot k of this lane's ring at q[k * kQueueBlock]
        unsigned head = 0, count = 0;
        auto takeRound = [&]() {
            for (int k = 0; k < kQueueRound; ++k) {
                if (count > 0) {
                    const std::uint32_t j = q[(head & (kQueueDepth - 1)) * kQueueBlock];
                    addNeighbourRates<D, Scheme>(v, si, iBoundary, j, __ldg(&v.A[j]), r);
                    ++head;
                    --count;
                }
            }
        };
        int c[D];
        for (int k = 0; k < D; ++k)
            c[k] = v.grid.coord(si.x[k], k);
        const int R = v.cellsPerReach;
        const int zLo = D == 3 ? -R : 0, zHi = D == 3 ? R : 0;
        for (int dz = zLo; dz <= zHi; ++dz) {
            for (int dy = -R; dy <= R; ++dy) {
                std::uint32_t begin = 0, end = 0;
                if (active)
                    stencilRow<D>(v, si.x, c, dz, dy, begin, end);
                const std::uint32_t len = end - begin;
                const std::uint32_t longest = __reduce_max_sync(0xffffffffu, len);
                for (std::uint32_t k = 0; k < longest; ++k) {
                    if (k < len) {
                        const std::uint32_t j = begin + k;
                        if (norm2(si.x - xyz<D>(__ldg(&v.A[j]))) < reach2) {
                            q[((head + count) & (kQueueDepth - 1)) * kQueueBlock] = j;
                            ++count;
                        }
                    }
                    if (__any_sync(0xffffffffu, count == unsigned(kQueueDepth)))
                        takeRound();
                }
            }
        }
        while (__any_sync(0xffffffffu, count > 0))
            takeRound();
        if (active) {
            if (!iBoundary)
                finishRates(prm, r);
            Ra[i] = pack<D>(r.dvdt, r.drhodt);
            Rb[i] = pack<D>(r.xsph, r.dedt);
            if (!iBoundary)
                dtLocal = particleStableDt(prm, si.c, r.dvdt, r.maxMu);
        }
    }
    if (!reduceDt)
        return;
    for (int off = 16; off > 0; off >>= 1)
        dtLocal = fminf(dtLocal, __shfl_xor_sync(0xffffffffu, dtLocal, off));
    if ((threadIdx.x & 31) == 0)
        atomicMin(&v.ctrl->dtMinBits, __float_as_uint(dtLocal));
}

} // namespace sph::cuda
