// The neighbour list of the one-thread force kernel (bench/NOTES.md v14). The cell traversal of the force
// kernel visits ~380 candidates per particle in 3D (the stencil rows within reach plus skin) of which ~40 %
// are neighbours; the lanes of a warp walk their own candidates in step, so the pair branch runs at nearly
// every candidate for some lane and the warp pays it ~380 times (the session-7 profile: 19.5 of 32 lanes
// busy). A list of the entries within reach plus skin at the last sort (~230 in 3D) is walked in fewer steps
// with more lanes busy, and it is built once per sort (every 10-50 steps), by the same traversal.
//
// Same sums, bit for bit: a pair within reach now was within reach + skin at the sort (the skin rule of
// kSkinCheck keeps every particle within half the skin of its sorted position), so it is in the list; and
// both the traversal and the list visit entries in increasing order (the rows of the traversal are disjoint,
// increasing ranges of the sorted arrays), so the neighbours within reach are summed in the same order either
// way. CudaStencil.NeighbourListEqualsTheCellWalk checks it, with a capacity small enough to overflow too.
// The list relies on the skin rule with no slack: it needs both particles of a pair within half the skin of
// their sorted positions, while the cell walk (rows around the current position) tolerates one particle
// moving a whole skin. kSkinCheck's estimate (the sum so far plus two steps of the current largest move) can
// be beaten by a step size that grows faster than that; the -parallel halo shares that exposure
// (CudaHaloRefresh.cu). setState now sorts before the first step (to size the list), so importCarried maps
// the rates through the slots.
//
// Cost: 4 B per entry per particle (~1 KB per particle in 3D), allocated only where the card has room for it
// beside the rest; otherwise every particle walks its cells, as without the list.
// SPHFOAM_NEIGHBOUR_LIST=1 turns it on (unset or 0: off, since v20); SPHFOAM_NEIGHBOUR_LIST_CAPACITY=k fixes
// the capacity (for the tests).
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CellTraversal.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <algorithm>
#include <cstdlib>
#include <vector>

namespace sph::cuda {

namespace {
constexpr int kListBlock = 128;

// The particles whose rates the force kernel computes (StepKernels.cuh: owned fluid, and DBC boundary
// particles for their density); the others get no list.
template <int D> __device__ __forceinline__ bool listed(const DeviceView<D>& v, std::uint32_t slot) {
    return !(slot & kHaloBit) && (!(slot & kBoundaryBit) || v.prm.boundary == BoundaryType::dynamic);
}

// The radius the traversal covers, formed as forEachCellRow forms it: reach plus skin (CudaEngine.cu's cell
// rule), with the float-rounding margin of the cell size.
template <int D> __device__ __forceinline__ float listRadius2(const DeviceView<D>& v) {
    const float cell = 1.f / v.grid.invCell, rho = float(v.cellsPerReach) * cell;
    return rho * rho;
}

// Entries within the list radius of each listed particle, itself included, in traversal order; out == null
// counts only. Runs inside the sort (it returns unless a sort is due, like every sort kernel).
template <int D> __global__ void kBuildNeighbourList(DeviceView<D> v, std::uint32_t* countOut, int build) {
    if (build && sortSkipped(v.ctrl))
        return;
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n)
        return;
    if (!listed(v, v.slot[i])) {
        countOut[i] = 0;
        return;
    }
    const Vec<D, float> x = xyz<D>(v.A[i]);
    const float r2 = listRadius2(v);
    const std::uint32_t capacity = v.list.capacity, stride = v.list.stride;
    std::uint32_t* out = build ? v.list.entries + i : nullptr;
    std::uint32_t c = 0;
    forEachCandidate<D>(v, x, [&](std::uint32_t j) {
        if (norm2(x - xyz<D>(__ldg(&v.A[j]))) < r2) {
            if (out && c < capacity)
                out[std::size_t(c) * stride] = j;
            ++c;
        }
    });
    countOut[i] = c;
}

// Unset: off. The list takes ~1.1 KB a particle in 3D, against issue 3's 128 B, and since v20 (cells split
// along x, bench/NOTES.md) the cell walk meets the 3D targets within that: on an H200 the list ran only
// +6.3 % (1.44M) and +6.6 % (3.30M) more particle-steps/s in 3D than the walk, and in 2D it was slower
// (-2.6 % and -1.3 % on an H100, v14). SPHFOAM_NEIGHBOUR_LIST=1 builds it where the card has room. A hit
// queue meant to remove the walk's divergence without it was measured slower (v19) and removed.
bool listWanted() {
    const char* env = std::getenv("SPHFOAM_NEIGHBOUR_LIST");
    return env && std::atoi(env) == 1;
}
} // namespace

// After setState's upload, for the one-thread force kernel of the serial engine: sort once now to count the
// entries each particle's list needs (the graph's first sort finds this order and keeps it: within a cell the
// order is by slot), then room for the largest count plus 15 % and 8 (compression and disorder during the
// run; a particle that outgrows it walks its cells).
template <int D> void CudaEngine<D>::setupNeighbourList() {
    v_.list = NeighbourListView{};
    // No skin, no list: the list's radius would then be the reach itself, and a predictor-stage evaluation
    // could miss a pair that the cell walk (centred on the current position) still finds.
    if (halo_ || threadsPerParticle_ != 1 || n_ == 0 || v_.step.skinHalf <= 0.f || !listWanted())
        return;
    enqueueSort();
    auto* count = reinterpret_cast<std::uint32_t*>(v_.Ra); // rates are dead until the first evaluation
    const int grid = (n_ + kListBlock - 1) / kListBlock;
    kBuildNeighbourList<D><<<grid, kListBlock, 0, stream_>>>(v_, count, 0);
    SPH_CUDA_LAUNCH("neighbour list count");
    std::vector<std::uint32_t> host(static_cast<std::size_t>(n_));
    SPH_CUDA(cudaMemcpyAsync(host.data(), count, host.size() * 4, cudaMemcpyDeviceToHost, stream_));
    const int one = 1; // the graph's first sort then builds the list
    SPH_CUDA(cudaMemcpyAsync(&v_.ctrl->needSort, &one, sizeof(int), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    const std::uint32_t most = *std::max_element(host.begin(), host.end());
    std::size_t capacity = std::size_t(most) + most * 15 / 100 + 8;
    if (const char* env = std::getenv("SPHFOAM_NEIGHBOUR_LIST_CAPACITY"))
        capacity = std::size_t(std::max(0, std::atoi(env)));
    const std::size_t N = std::size_t(capacity_), bytes = (capacity + 1) * N * 4;
    std::size_t freeB = 0, totalB = 0;
    SPH_CUDA(cudaMemGetInfo(&freeB, &totalB));
    // Room left for the state captures of the output (CudaStateCapture.cu) and the driver.
    const std::size_t reserve = std::max<std::size_t>(std::size_t(1) << 30, totalB / 10) + N * 64;
    if (bytes + reserve > freeB)
        return; // no room: the cell traversal, as without the list
    v_.list.count = static_cast<std::uint32_t*>(deviceAlloc(N * 4));
    v_.list.entries = static_cast<std::uint32_t*>(deviceAlloc(std::max<std::size_t>(capacity * N * 4, 4)));
    v_.list.capacity = std::uint32_t(capacity);
    v_.list.stride = std::uint32_t(N);
}

// The last kernel of every sort (before kSortDone), in the sorted order.
template <int D> void CudaEngine<D>::enqueueNeighbourList() {
    if (!v_.list.entries)
        return;
    kBuildNeighbourList<D>
        <<<(n_ + kListBlock - 1) / kListBlock, kListBlock, 0, stream_>>>(v_, v_.list.count, 1);
}

template void CudaEngine<2>::setupNeighbourList();
template void CudaEngine<3>::setupNeighbourList();
template void CudaEngine<2>::enqueueNeighbourList();
template void CudaEngine<3>::enqueueNeighbourList();

} // namespace sph::cuda
