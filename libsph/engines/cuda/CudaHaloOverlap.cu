// The halo exchange of a CUDA rank overlapped with its interior computation (issue 6: pinned host staging,
// overlapped with the interior). Between two full refreshes a rate evaluation is, in stream order:
//   the halo candidates' values gathered and copied into the pinned buffers (an event marks their arrival);
//   the force kernel over the interior entries;
//   -- meanwhile the host waits for the event only, and exchanges the values with the other ranks (MPI) --
//   the halo's new values uploaded and scattered to their entries;
//   the force kernel over the edge entries.
// An entry is interior when, at the last full refresh, no halo particle lay within reach plus two skins of it
// along the slab axis (so not in space either). Until the next full refresh each particle moves less than
// half a skin (the vote of the skin rule; the margin takes a whole skin each), so an interior entry has no
// halo particle within reach at any evaluation, whether it reads a halo entry's old or new position while
// rejecting candidates: its sums, and those of the edge entries computed after the upload, are the
// synchronous refresh's bit for bit (ParallelCuda.OverlappedHaloEqualsTheSynchronousHalo). The scatter comes
// after the interior pass in the same stream, so no kernel reads an entry while it is written.
// A full refresh (a new halo list and a sort) stays synchronous; it also marks the entries.
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/CudaEngineFactory.hpp"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

namespace sph {
namespace {
std::atomic<std::size_t> gOverlappedEvaluations{0};
}
std::size_t cudaOverlappedHaloEvaluations() {
    return gOverlappedEvaluations.load();
}
} // namespace sph

namespace sph::cuda {

namespace {

// edge[k] = 1 when some halo coordinate along the axis (haloAxis, sorted) is within width of entry k's;
// halo entries are marked edge (the force kernels skip them in both passes anyway).
__global__ void kMarkEdge(int n, const float4* A, const std::uint32_t* slot, int axis, const double* haloAxis,
                          int H, double width, std::uint8_t* edge) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    if (slot[k] & kHaloBit) {
        edge[k] = 1;
        return;
    }
    const float4 a = A[k];
    const double x = axis == 0 ? a.x : axis == 1 ? a.y : a.z;
    int lo = 0, hi = H; // the first halo coordinate >= x
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (haloAxis[mid] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    double gap = INFINITY;
    if (lo < H)
        gap = haloAxis[lo] - x;
    if (lo > 0)
        gap = fmin(gap, x - haloAxis[lo - 1]);
    edge[k] = gap <= width ? 1 : 0;
}
} // namespace

// SPHFOAM_HALO_OVERLAP=1 turns the overlap on, 0 off; unset: on with two ranks or more. Measured in session
// 10 on one H100 (bench/NOTES.md v15), between the writes: +9 % on 2 ranks sharing the card, -1.7 % on 1
// rank, which has no halo to wait for and only pays for the split force pass.
bool haloOverlapWanted(int ranks) {
    const char* env = std::getenv("SPHFOAM_HALO_OVERLAP");
    return env ? std::atoi(env) == 1 : ranks > 1;
}

template <int D> void CudaEngine<D>::enqueueEdgeMarks(const ParticleSet<D>& halo) {
    const int axis = halo_->axis();
    const std::size_t H = halo.size();
    haloAxisHost_.assign(halo.x[axis].begin(), halo.x[axis].end());
    std::sort(haloAxisHost_.begin(), haloAxisHost_.end());
    if (H)
        SPH_CUDA(cudaMemcpyAsync(hs_.haloAxis, haloAxisHost_.data(), H * sizeof(double),
                                 cudaMemcpyHostToDevice, stream_));
    const double reach = std::max(s_.params.kernel.radius, s_.params.lj.r0);
    // reach (with the bands' float-rounding margin) plus two skins: 4 skinHalf
    const double width = reach * (1 + 1e-5) + 4.0 * double(v_.step.skinHalf);
    kMarkEdge<<<rankBlocks(n_), kRankBlock, 0, stream_>>>(n_, v_.A, v_.slot, axis, hs_.haloAxis, int(H),
                                                          width, hs_.edge);
    SPH_CUDA_LAUNCH("halo overlap: edge marks");
}

template <int D> void CudaEngine<D>::evaluateWithHalo(bool storedRates, int reduceDt) {
    const bool valuesOnly = !fullRefreshDue_ && v_.step.skinHalf > 0; // refreshHalo's own test
    // Taken after any refresh, never before: a full refresh may grow the arrays, and a rate pointer taken
    // before it would point into freed memory, which the new arrays (B among them) may reuse. Until
    // session 22 they were taken before, and the force kernel wrote rates into wall velocities of the grown
    // arrays (the mDBC difference on CUDA ranks, bench/NOTES.md).
    auto rates = [&] { return storedRates ? std::pair{v_.RaOld, v_.RbOld} : std::pair{v_.Ra, v_.Rb}; };
    if (!haloOverlap_ || !valuesOnly) {
        refreshHalo();
        // mDBC: the owned walls' densities, then to the halo copies (CudaEngineDecomposed.cu); on the
        // boundary type, not on v_.ghost, which a rank that owns nothing lacks: every rank makes the same
        // exchanges
        if (s_.params.boundary == BoundaryType::mdbc) {
            enqueueMdbc();
            refreshHaloValues();
        }
        const auto [a, b] = rates();
        enqueueForce(a, b, reduceDt, 0);
        return;
    }
    const auto [a, b] = rates(); // a values-only refresh keeps the arrays
    if (!candidatesDown_)
        SPH_CUDA(cudaEventCreateWithFlags(&candidatesDown_, cudaEventDisableTiming));
    enqueueHaloCandidatesDown();
    SPH_CUDA(cudaEventRecord(candidatesDown_, stream_));
    enqueueForce(a, b, reduceDt, 0, 0); // the interior entries, while the host exchanges
    SPH_CUDA(cudaEventSynchronize(candidatesDown_));
    // collective; the pinned buffers are next written by the host after the next evaluation's event, which
    // the stream passes only after this upload has read them
    enqueueHaloValuesUp(halo_->exchangeAgain(candidatesFromPinned(haloSent_.size())));
    enqueueForce(a, b, reduceDt, 0, 1); // the edge entries, with the halo's current values
    ++gOverlappedEvaluations;
}

template void CudaEngine<2>::enqueueEdgeMarks(const ParticleSet<2>&);
template void CudaEngine<3>::enqueueEdgeMarks(const ParticleSet<3>&);
template void CudaEngine<2>::evaluateWithHalo(bool, int);
template void CudaEngine<3>::evaluateWithHalo(bool, int);

} // namespace sph::cuda
