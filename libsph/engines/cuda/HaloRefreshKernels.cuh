#pragma once
// The kernels of the CUDA engine's halo refresh as one rank of sphFoam -parallel (CudaHaloRefresh.cu, the
// only translation unit that includes this header): the owned entries back in setState order, the extent and
// band tests of the exchange, the gathers of the halo candidates and the scatter of the halo values into
// their sorted entries.
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/DeviceView.cuh"
#include "engines/cuda/StepControl.hpp"

#include <cstdint>
#include <cstring>

namespace sph::cuda {

namespace {

// dst[setState index] = src[entry] for the owned entries (halo entries are dropped).
template <class T> __global__ void kToSetStateOrder(int n, const std::uint32_t* slot, const T* src, T* dst) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    const std::uint32_t s = slot[k];
    if (!(s & kHaloBit))
        dst[s & kSlotIndexMask] = src[k];
}

constexpr int kMaxHaloBands = 4096; // other ranks

// Floats as unsigned integers of the same order (for atomicMin/atomicMax of the extent).
__device__ __forceinline__ unsigned orderedBits(float f) {
    const unsigned b = __float_as_uint(f);
    return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
float fromOrderedBits(unsigned u) {
    const unsigned b = (u & 0x80000000u) ? (u & 0x7fffffffu) : ~u;
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
}

__global__ void kAxisExtent(int n, const float4* A, int axis, unsigned* extent) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    unsigned lo = 0xffffffffu, hi = 0u; // identities; threads past n keep them
    if (k < n) {
        const float4 a = A[k];
        lo = hi = orderedBits(axis == 0 ? a.x : axis == 1 ? a.y : a.z);
    }
    // a warp's min and max first: one pair of atomics per warp on the two shared addresses, not per particle
    lo = __reduce_min_sync(0xffffffffu, lo);
    hi = __reduce_max_sync(0xffffffffu, hi);
    if ((threadIdx.x & 31) == 0) {
        atomicMin(&extent[0], lo);
        atomicMax(&extent[1], hi);
    }
}

// The band test of DomainExchange::exchange, in double on the float coordinates widened (as the host sees
// them), so a particle is selected here exactly when the exchange would send it.
__global__ void kFlagBands(int n, const float4* A, int axis, const HaloBand* bands, int nb,
                           std::uint32_t* index, std::uint8_t* flag) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    const float4 a = A[k];
    const double x = axis == 0 ? a.x : axis == 1 ? a.y : a.z;
    std::uint8_t in = 0;
    for (int b = 0; b < nb; ++b)
        in |= (x >= bands[b].lo && x <= bands[b].hi) ? 1 : 0;
    index[k] = std::uint32_t(k);
    flag[k] = in;
}

__global__ void kGatherSelected(const unsigned* count, const std::uint32_t* selected, const float4* A,
                                const float4* B, const float* e, float4* outA, float4* outB, float* outE) {
    const unsigned j = blockIdx.x * blockDim.x + threadIdx.x;
    if (j >= *count)
        return;
    const std::uint32_t k = selected[j];
    outA[j] = A[k];
    outB[j] = B[k];
    outE[j] = e[k];
}

// P/rho^2 of the halo entries, on the device as their owners compute it (storeState), so that a halo copy
// carries the same bits as the original. (The density deviation travels through the host as the double
// rho0 + drho, which holds every float drho exactly except those below 2^-20 kg/m^3 in magnitude, rounded
// there to 2^-44 kg/m^3: a pressure difference of ~1e-10 Pa.)
template <int D> __global__ void kHaloPressure(DeviceView<D> v, int from) {
    const int k = from + blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= v.n)
        return;
    v.B[k].w = pressureOverRho2OfDeviation(v.prm.eos, v.A[k].w);
}

// After a sort: where each owned setState index and each halo particle now is.
__global__ void kEntryPositions(int n, int nOwned, const std::uint32_t* slot, std::uint32_t* ownedPos,
                                std::uint32_t* haloPos) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    const std::uint32_t s = slot[k], i = s & kSlotIndexMask;
    if (s & kHaloBit)
        haloPos[i - std::uint32_t(nOwned)] = std::uint32_t(k);
    else
        ownedPos[i] = std::uint32_t(k);
}

// The state rows of a set of entries: the engine's (cell order) or a gathered copy.
struct StateRows {
    float4* A;
    float4* B;
    float* e;
};

// The current state of the halo candidates (setState indices `sent`), in their order.
__global__ void kGatherSent(int count, const std::uint32_t* sent, const std::uint32_t* ownedPos, StateRows in,
                            StateRows out) {
    const int j = blockIdx.x * blockDim.x + threadIdx.x;
    if (j >= count)
        return;
    const std::uint32_t k = ownedPos[sent[j]];
    out.A[j] = in.A[k];
    out.B[j] = in.B[k];
    out.e[j] = in.e[k];
}

// The halo particles' new values to their sorted entries, with P/rho^2 as their owners compute it.
template <int D>
__global__ void kScatterHalo(DeviceView<D> v, int count, const std::uint32_t* haloPos, const float4* inA,
                             const float4* inB, const float* inE) {
    const int h = blockIdx.x * blockDim.x + threadIdx.x;
    if (h >= count)
        return;
    const std::uint32_t k = haloPos[h];
    const float4 a = inA[h];
    float4 b = inB[h];
    b.w = pressureOverRho2OfDeviation(v.prm.eos, a.w);
    v.A[k] = a;
    v.B[k] = b;
    v.e[k] = inE[h];
}

__global__ void kRequestSort(Control* c) {
    c->needSort = 1;
}
} // namespace

} // namespace sph::cuda
