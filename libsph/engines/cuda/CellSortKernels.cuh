#pragma once
// Sorting particles by cell on the device (a counting sort: count, scan, scatter), then reordering every
// per-particle array with the same permutation so neighbour reads of one cell row are contiguous.
// All kernels return at once unless ctrl->needSort is set. The sort opens every captured graph; a step that
// uses up the skin sets needSort, which halts the graph's remaining steps until the next graph sorts. Within a cell, particles are ordered by slot, which makes the
// order - and so every summation order - independent of atomic timing: runs are reproducible.
#include "engines/cuda/DeviceView.cuh"
#include "engines/cuda/StepKernels.cuh"

namespace sph::cuda {

__device__ __forceinline__ bool sortSkipped(const Control* c) { return !c->needSort || c->done || c->fault; }

template <int D>
__global__ void kSortAssign(DeviceView<D> v, std::uint32_t* cellOf, std::uint32_t* rank) {
    if (sortSkipped(v.ctrl)) return;
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n) return;
    std::uint32_t c = std::uint32_t(v.grid.cellOf(xyz<D>(v.A[i])));
    cellOf[i] = c;
    rank[i] = atomicAdd(&v.cellCount[c], 1u);
}

// After the exclusive scan of cellCount into cellStartNew: place each particle, publish the new cell table
// and clear the counts for the next sort.
template <int D>
__global__ void kSortScatter(DeviceView<D> v, const std::uint32_t* cellOf, const std::uint32_t* rank,
                             std::uint32_t* perm, int numCells) {
    if (sortSkipped(v.ctrl)) return;
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < v.n) perm[v.cellStartNew[cellOf[i]] + rank[i]] = std::uint32_t(i);
    if (i <= numCells) v.cellStart[i] = v.cellStartNew[i];
    if (i < numCells) v.cellCount[i] = 0;
}

// Insertion sort of each cell's entries by slot: cells hold a few tens of particles.
template <int D>
__global__ void kSortWithinCells(DeviceView<D> v, std::uint32_t* perm, int numCells) {
    if (sortSkipped(v.ctrl)) return;
    int c = blockIdx.x * blockDim.x + threadIdx.x;
    if (c >= numCells) return;
    std::uint32_t b = v.cellStart[c], e = v.cellStart[c + 1];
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

__global__ void kSortDone(Control* c) {
    if (!c->needSort || c->done || c->fault) return;
    c->needSort = 0;
    c->sinceSort = 0.f;
}

template <class T>
__global__ void kGather(const Control* ctrl, int n, const std::uint32_t* perm, const T* src, T* tmp) {
    if (sortSkipped(ctrl)) return;
    int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k < n) tmp[k] = src[perm[k]];
}

template <class T> __global__ void kCopyBack(const Control* ctrl, int n, const T* tmp, T* dst, T* alsoTo) {
    if (sortSkipped(ctrl)) return;
    int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n) return;
    dst[k] = tmp[k];
    if (alsoTo) alsoTo[k] = tmp[k];
}

// Test hook: every candidate within radius, as slots, for comparing against the CPU neighbour list.
template <int D>
__global__ void kNeighbourCounts(DeviceView<D> v, float radius2, std::uint32_t* count, std::uint32_t* offsets,
                                 std::uint32_t* out) {
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n) return;
    Vec<D, float> xi = xyz<D>(v.A[i]);
    std::uint32_t c = 0, base = offsets ? offsets[i] : 0;
    forEachCandidate<D>(v.grid, v.cellsPerReach, v.cellStart, xi, [&](std::uint32_t j) {
        if (j == std::uint32_t(i) || norm2(xi - xyz<D>(v.A[j])) >= radius2) return;
        if (out) out[base + c] = v.slot[j] & ~kBoundaryBit;
        ++c;
    });
    if (count) count[i] = c;
}

} // namespace sph::cuda
