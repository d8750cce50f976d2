// The CUDA engine's cell sort (counting sort by cell, CellSortKernels.cuh): the particle data reordered into
// cell order so that neighbour reads are coalesced. Captured at the head of every step graph, where it does
// nothing unless the Verlet-skin rule asked for it (bench/NOTES.md v2, v5). Kept apart from CudaEngine.cu,
// which holds the step loop.
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <algorithm>

namespace sph::cuda {

template <int D> void CudaEngine<D>::enqueueSort() {
    const int n = n_, C = numCells_;
    char* scratch = (char*)v_.Ra; // rates are dead at the start of a step: reuse them as sort scratch
    auto* cellOf = (std::uint32_t*)scratch;
    auto* rank = cellOf + n;
    auto* perm = rank + n;
    auto* tmp1 = perm + n;
    auto* tmp4 = (float4*)(scratch + 16 * std::size_t(n));
    const int tiles = scanTiles((long long)C + 1);
    const long long words = cellTableWords();
    kSortClear<<<std::min(rankBlocks(words), 4096), kRankBlock, 0, stream_>>>(
        v_.ctrl, reinterpret_cast<std::uint32_t*>(v_.cellOffset), words);
    kSortAssign<D><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_, cellOf, rank);
    kScanTilesInPlace<<<tiles, kScanThreads, 0, stream_>>>(v_.ctrl, v_.cellOffset, (long long)C + 1,
                                                           v_.cellTileStart);
    kScanTileSums<<<1, kSumThreads, 0, stream_>>>(v_.ctrl, v_.cellTileStart, tiles);
    kSortScatter<D><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_, cellOf, rank, perm);
    kSortWithinCells<D><<<rankBlocks(C), kRankBlock, 0, stream_>>>(v_, perm, C);
    auto permute4 = [&](float4* a, float4* also) {
        kGather<float4><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, perm, a, tmp4);
        kCopyBack<float4><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, tmp4, a, also);
    };
    auto permute1 = [&](std::uint32_t* a) {
        kGather<std::uint32_t><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, perm, a, tmp1);
        kCopyBack<std::uint32_t><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, tmp1, a, nullptr);
    };
    permute4(v_.A, nullptr);
    permute4(v_.B, nullptr);
    if (v_.xlo) {
        auto* tmpLo = (PosLo<D>*)tmp4;
        kGather<PosLo<D>><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, perm, v_.xlo, tmpLo);
        kCopyBack<PosLo<D>><<<rankBlocks(n), kRankBlock, 0, stream_>>>(v_.ctrl, n, tmpLo, v_.xlo, nullptr);
    }
    permute1((std::uint32_t*)v_.e);
    permute1(v_.slot);
    if (v_.RaOld) {
        permute4(v_.RaOld, nullptr);
        permute4(v_.RbOld, nullptr);
    }
    if (halo_ && v_.A0) { // -parallel sorts between the predictor and the corrector too
        permute4(v_.A0, nullptr);
        permute4(v_.V0, nullptr);
    }
    enqueueNeighbourList(); // in the new order, before kSortDone ends the sort
    kSortDone<<<1, 1, 0, stream_>>>(v_.ctrl);
    SPH_CUDA_LAUNCH("cell sort");
}

template void CudaEngine<2>::enqueueSort();
template void CudaEngine<3>::enqueueSort();

} // namespace sph::cuda
