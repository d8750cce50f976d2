#pragma once
// Sorting particles by cell on the device (a counting sort: count, scan, scatter), then reordering every
// per-particle array with the same permutation so neighbour reads of one cell row are contiguous.
// All kernels return at once unless ctrl->needSort is set. The sort opens every captured graph; a step that
// uses up the skin sets needSort, which halts the graph's remaining steps until the next graph sorts. Within
// a cell, particles are ordered by slot, which makes the order - and so every summation order - independent
// of atomic timing: runs are reproducible. Kernels without template parameters are static: each translation
// unit that includes this header (CudaEngine.cu, CudaEngineDecomposed.cu) has its own copy.
#include "engines/cuda/DeviceView.cuh"
#include "engines/cuda/StepKernels.cuh"
#include <algorithm>
#include <cub/block/block_load.cuh>
#include <cub/block/block_scan.cuh>
#include <cub/block/block_store.cuh>

namespace sph::cuda {

__device__ __forceinline__ bool sortSkipped(const Control* c) {
    return !c->needSort || c->done || c->fault;
}

// The cell table (DeviceView.cuh: 16-bit offsets within tiles of kCellTile cells, a 32-bit start per tile) is
// counted, scanned and published in place: kSortClear zeroes it, kSortAssign counts each cell's particles
// into it, kScanTilesInPlace turns each tile's counts into offsets from the tile's first entry and
// kScanTileSums the tile totals into the tiles' first entries (the last entry, numCells, becomes n). Every
// kernel returns at once when no sort is due, so the table of the last sort stays valid between sorts; CUB's
// device scan cannot be skipped that way inside a captured graph, which is why the scan is written here (with
// CUB's block primitives). One table instead of separate count, scan and published arrays saves 8 B per cell
// (bench/NOTES.md v8), the 16-bit offsets another 2 B (v20).
constexpr int kScanThreads = 256, kScanItems = kCellTile / kScanThreads;
constexpr int kScanTile = kScanThreads * kScanItems; // entries per block: one tile of the cell table
static_assert(kScanTile == kCellTile, "one scan block per cell tile");
inline int scanTiles(long long count) {
    return int((count + kScanTile - 1) / kScanTile);
}

// Flags the table's overflow (kFaultCellOverflow) once; the sort's later kernels then return (sortSkipped).
__device__ __forceinline__ void flagCellOverflow(Control* ctrl, unsigned count) {
    if (atomicCAS(&ctrl->fault, 0, kFaultCellOverflow) == 0) {
        ctrl->faultSlot = -1;
        ctrl->faultValue = float(count);
    }
}

// words: the 16-bit table as 32-bit words
static __global__ void kSortClear(const Control* ctrl, std::uint32_t* words, long long count) {
    if (sortSkipped(ctrl))
        return;
    for (long long i = blockIdx.x * (long long)blockDim.x + threadIdx.x; i < count;
         i += (long long)gridDim.x * blockDim.x)
        words[i] = 0;
}

// Each particle's cell, and its rank among the cell's particles, counted in the 16-bit half of a 32-bit word
// (little-endian: entry c is the low half of word c / 2 when c is even). A rank of 65535 would carry into the
// neighbouring cell's count: flagged instead.
template <int D> __global__ void kSortAssign(DeviceView<D> v, std::uint32_t* cellOf, std::uint32_t* rank) {
    if (sortSkipped(v.ctrl))
        return;
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n)
        return;
    std::uint32_t c = std::uint32_t(v.grid.cellOf(xyz<D>(v.A[i])));
    cellOf[i] = c;
    const unsigned shift = (c & 1u) * 16u;
    const unsigned old = atomicAdd(reinterpret_cast<unsigned*>(v.cellOffset) + (c >> 1), 1u << shift);
    const unsigned r = (old >> shift) & 0xffffu;
    rank[i] = r;
    if (r == 0xffffu)
        flagCellOverflow(v.ctrl, r + 1u);
}

// Exclusive scan of each tile's counts, in place (offsets from the tile's first entry); the tile's total to
// tileSum[tile], flagged when it does not fit 16 bits (the offsets of the tile's later cells would wrap).
static __global__ void __launch_bounds__(kScanThreads)
    kScanTilesInPlace(Control* ctrl, std::uint16_t* data, long long count, std::uint32_t* tileSum) {
    if (sortSkipped(ctrl))
        return;
    using Load = cub::BlockLoad<std::uint32_t, kScanThreads, kScanItems, cub::BLOCK_LOAD_WARP_TRANSPOSE>;
    using Store = cub::BlockStore<std::uint32_t, kScanThreads, kScanItems, cub::BLOCK_STORE_WARP_TRANSPOSE>;
    using Scan = cub::BlockScan<std::uint32_t, kScanThreads>;
    __shared__ union {
        typename Load::TempStorage load;
        typename Store::TempStorage store;
        typename Scan::TempStorage scan;
    } tmp;
    const long long base = (long long)blockIdx.x * kScanTile;
    const int valid = int(std::min<long long>(kScanTile, count - base));
    std::uint32_t items[kScanItems];
    Load(tmp.load).Load(data + base, items, valid, 0u);
    __syncthreads();
    std::uint32_t total = 0;
    Scan(tmp.scan).ExclusiveSum(items, items, total);
    __syncthreads();
    if (total > 0xffffu) {
        if (threadIdx.x == 0)
            flagCellOverflow(ctrl, total);
        return; // uniform: every thread sees the block's total
    }
    Store(tmp.store).Store(data + base, items, valid);
    if (threadIdx.x == 0)
        tileSum[blockIdx.x] = total;
}

// Exclusive scan of the tile totals by one block, kSumThreads x kSumItems totals a pass with a running carry:
// each tile's first entry. The 2^30 cells of the largest grid are 2^20 tiles, 128 passes.
constexpr int kSumThreads = 1024, kSumItems = 8;
static __global__ void __launch_bounds__(kSumThreads)
    kScanTileSums(const Control* ctrl, std::uint32_t* tileSum, int tiles) {
    if (sortSkipped(ctrl))
        return;
    using Scan = cub::BlockScan<std::uint32_t, kSumThreads>;
    __shared__ typename Scan::TempStorage tmp;
    std::uint32_t carry = 0;
    for (long long base = 0; base < tiles; base += kSumThreads * kSumItems) {
        const long long first = base + (long long)threadIdx.x * kSumItems;
        std::uint32_t items[kSumItems], sum = 0;
        for (int k = 0; k < kSumItems; ++k) {
            items[k] = first + k < tiles ? tileSum[first + k] : 0u;
            sum += items[k];
        }
        std::uint32_t offset = 0, total = 0;
        Scan(tmp).ExclusiveSum(sum, offset, total);
        __syncthreads(); // tmp is reused by the next pass
        std::uint32_t run = carry + offset;
        for (int k = 0; k < kSumItems; ++k) {
            if (first + k < tiles)
                tileSum[first + k] = run;
            run += items[k];
        }
        carry += total;
    }
}

// Places each particle at its cell's first entry plus its rank.
template <int D>
__global__ void kSortScatter(DeviceView<D> v, const std::uint32_t* cellOf, const std::uint32_t* rank,
                             std::uint32_t* perm) {
    if (sortSkipped(v.ctrl))
        return;
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < v.n)
        perm[cellBegin(v.cellTileStart, v.cellOffset, int(cellOf[i])) + rank[i]] = std::uint32_t(i);
}

// Insertion sort of each cell's entries by slot: cells hold a few tens of particles. The key keeps the halo
// bit, so a cell lists this rank's particles before the halo copies (-parallel).
template <int D> __global__ void kSortWithinCells(DeviceView<D> v, std::uint32_t* perm, int numCells) {
    if (sortSkipped(v.ctrl))
        return;
    int c = blockIdx.x * blockDim.x + threadIdx.x;
    if (c >= numCells)
        return;
    const std::uint32_t b = cellBegin(v.cellTileStart, v.cellOffset, c),
                        e = cellBegin(v.cellTileStart, v.cellOffset, c + 1);
    for (std::uint32_t k = b + 1; k < e; ++k) {
        std::uint32_t p = perm[k], key = v.slot[p] & ~kBoundaryBit;
        std::uint32_t m = k;
        while (m > b && (v.slot[perm[m - 1]] & ~kBoundaryBit) > key) {
            perm[m] = perm[m - 1];
            --m;
        }
        perm[m] = p;
    }
}

static __global__ void kSortDone(Control* c) {
    if (!c->needSort || c->done || c->fault)
        return;
    c->needSort = 0;
    c->sinceSort = 0.f;
}

template <class T>
__global__ void kGather(const Control* ctrl, int n, const std::uint32_t* perm, const T* src, T* tmp) {
    if (sortSkipped(ctrl))
        return;
    int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k < n)
        tmp[k] = src[perm[k]];
}

template <class T> __global__ void kCopyBack(const Control* ctrl, int n, const T* tmp, T* dst, T* alsoTo) {
    if (sortSkipped(ctrl))
        return;
    int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    dst[k] = tmp[k];
    if (alsoTo)
        alsoTo[k] = tmp[k];
}

// Test hook: every candidate within radius, as slots, for comparing against the CPU neighbour list.
template <int D>
__global__ void kNeighbourCounts(DeviceView<D> v, float radius2, std::uint32_t* count, std::uint32_t* offsets,
                                 std::uint32_t* out) {
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n)
        return;
    Vec<D, float> xi = xyz<D>(v.A[i]);
    std::uint32_t c = 0, base = offsets ? offsets[i] : 0;
    forEachCandidate<D>(v, xi, [&](std::uint32_t j) {
        if (j == std::uint32_t(i) || norm2(xi - xyz<D>(v.A[j])) >= radius2)
            return;
        if (out)
            out[base + c] = v.slot[j] & kSlotIndexMask;
        ++c;
    });
    if (count)
        count[i] = c;
}

} // namespace sph::cuda
