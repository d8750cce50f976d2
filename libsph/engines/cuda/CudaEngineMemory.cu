// The device memory of the CUDA engine: the per-particle arrays and the cell table (allocate, reused in place
// by reuseAllocation), the pinned staging buffers, and their release. Every allocation goes through
// deviceAlloc, so release() frees them all; a refresh of -parallel that grows the arrays (ensureCapacity,
// CudaHaloRefresh.cu) therefore leaves every earlier device pointer dangling, which is why callers take
// pointers into v_ only after it (CudaHaloOverlap.cu, evaluateWithHalo).
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>

namespace sph::cuda {

// The float positions with their low parts (v16, bench/NOTES.md) where the case asks for them
// (`gpu.positions: compensated`) or SPHFOAM_COMPENSATED_POSITIONS=1; the plain float update where it does not
// or SPHFOAM_COMPENSATED_POSITIONS=0 (the variable, for A/B runs, overrides the case). Read at each
// allocation.
bool compensatedPositions(bool caseWants) {
    const char* env = std::getenv("SPHFOAM_COMPENSATED_POSITIONS");
    if (env && (std::strcmp(env, "0") == 0 || std::strcmp(env, "1") == 0))
        return env[0] == '1';
    return caseWants; // unset, or not 0 or 1
}

template <int D> void CudaEngine<D>::release() {
    if (graph_)
        cudaGraphExecDestroy(graph_);
    graph_ = nullptr;
    capturePool_.clear(); // a capture in flight keeps its own buffers
    for (void* p : allocations_)
        cudaFree(p);
    allocations_.clear();
    for (void* p : {(void*)pinA_, (void*)pinB_, (void*)pinE_, (void*)pinSlot_, (void*)pinLo_})
        if (p)
            cudaFreeHost(p);
    pinA_ = pinB_ = nullptr;
    pinLo_ = nullptr;
    pinE_ = nullptr;
    pinSlot_ = nullptr;
    outsideCount_ = nullptr;
    hs_ = HaloScratch{};
    v_.list = NeighbourListView{};
    v_.ghost = nullptr; // freed with allocations_
    ghostCapacity_ = 0;
    deviceBytes_ = 0;
}

// Device memory owned by the engine until release().
template <int D> void* CudaEngine<D>::deviceAlloc(std::size_t bytes) {
    void* p = nullptr;
    SPH_CUDA(cudaMalloc(&p, bytes));
    allocations_.push_back(p);
    deviceBytes_ += bytes;
    return p;
}

template <int D> void CudaEngine<D>::allocate(int n, int capacity) {
    release();
    n_ = n;
    capacity_ = capacity;
    const bool leapfrog = s_.integrator == IntegratorType::leapfrog;
    const std::size_t N = std::size_t(capacity), C = std::size_t(numCells_) + 1;
    const std::size_t tiles = std::size_t(scanTiles((long long)C));
    // Per particle: A, B (32 B), e, slot (8 B), rates Ra|Rb (32 B, doubling as sort scratch), either the
    // start-of-step state A0, V0 (predictor-corrector) or the stored rates (leapfrog), and the positions' low
    // parts (8 B in 2D, 16 B in 3D): 112 or 120 B, plus the cell table (2 B per cell, 4 B per tile).
    const std::size_t loBytes = compensatedPositions(s_.compensatedPositions) ? sizeof(PosLo<D>) : 0;
    const std::size_t tableBytes = std::size_t(cellTableWords()) * 4;
    std::size_t need = N * (16 + 16 + 4 + 4 + 32 + 32 + loBytes) + tableBytes + tiles * 4 + sizeof(Control);
    std::size_t freeB = 0, totalB = 0;
    SPH_CUDA(cudaMemGetInfo(&freeB, &totalB));
    if (need > freeB)
        throw Error(fmt::format(
            fmt::runtime("the case needs {:.2f} GiB of GPU memory for {} particles ({:.0f} B each) but the "
                         "card has {:.2f} GiB free of {:.2f} GiB"),
            need / 1073741824.0, capacity, double(need) / double(std::max(capacity, 1)), freeB / 1073741824.0,
            totalB / 1073741824.0));
    auto alloc = [&](std::size_t bytes) { return deviceAlloc(bytes); };
    v_.n = n;
    v_.A = (float4*)alloc(N * 16);
    v_.B = (float4*)alloc(N * 16);
    v_.e = (float*)alloc(N * 4);
    v_.xlo = loBytes ? (PosLo<D>*)alloc(N * loBytes) : nullptr;
    v_.slot = (std::uint32_t*)alloc(N * 4);
    v_.Ra = (float4*)alloc(N * 32);
    v_.Rb = v_.Ra + N;
    float4* extra = (float4*)alloc(N * 32);
    v_.A0 = leapfrog ? nullptr : extra;
    v_.V0 = leapfrog ? nullptr : extra + N;
    v_.RaOld = leapfrog ? extra : nullptr;
    v_.RbOld = leapfrog ? extra + N : nullptr;
    // The cell sort permutes RaOld/RbOld before the first evaluation writes them (leapfrog); zeroing them
    // keeps that gather from reading uninitialised memory (compute-sanitizer initcheck).
    SPH_CUDA(cudaMemsetAsync(extra, 0, N * 32, stream_)); // stream_ does not wait for the legacy stream
    v_.cellOffset = (std::uint16_t*)alloc(tableBytes);
    v_.cellTileStart = (std::uint32_t*)alloc(std::max<std::size_t>(tiles, 1) * 4);
    v_.ctrl = (Control*)alloc(sizeof(Control));
    outsideCount_ = (unsigned*)alloc(sizeof(unsigned));
    SPH_CUDA(cudaMemsetAsync(v_.cellOffset, 0, tableBytes, stream_));
    SPH_CUDA(cudaMallocHost(&pinA_, N * 16));
    SPH_CUDA(cudaMallocHost(&pinB_, N * 16));
    SPH_CUDA(cudaMallocHost(&pinE_, N * 4));
    SPH_CUDA(cudaMallocHost(&pinSlot_, N * 4));
    if (v_.xlo) {
        SPH_CUDA(cudaMemsetAsync(v_.xlo, 0, N * loBytes, stream_)); // the halo entries' are never written
        SPH_CUDA(cudaMallocHost(&pinLo_, N * loBytes));
    }
    if (halo_)
        allocateHaloScratch();
}

// allocate() without the allocations: n entries in the arrays that are there, cleared as allocate() clears.
template <int D> void CudaEngine<D>::reuseAllocation(int n) {
    n_ = v_.n = n;
    float4* extra = v_.A0 ? v_.A0 : v_.RaOld;
    SPH_CUDA(cudaMemsetAsync(extra, 0, std::size_t(capacity_) * 32, stream_));
    SPH_CUDA(cudaMemsetAsync(v_.cellOffset, 0, std::size_t(cellTableWords()) * 4, stream_));
}

template void CudaEngine<2>::release();
template void CudaEngine<3>::release();
template void* CudaEngine<2>::deviceAlloc(std::size_t);
template void* CudaEngine<3>::deviceAlloc(std::size_t);
template void CudaEngine<2>::allocate(int, int);
template void CudaEngine<3>::allocate(int, int);
template void CudaEngine<2>::reuseAllocation(int);
template void CudaEngine<3>::reuseAllocation(int);

} // namespace sph::cuda
