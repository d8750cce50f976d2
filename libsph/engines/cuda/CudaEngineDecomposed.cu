// The CUDA engine as one rank of sphFoam -parallel (libsph/parallel): it integrates this rank's particles
// (those of setState) and, before every rate evaluation, reads current copies of the other ranks' particles
// within reach (the halo), which the HaloExchange brings through MPI.
//
// The exchange is staged through pinned host memory, in the two phases of HaloExchange: the owned entries
// are put back in setState order on the device; their extent along the slab axis goes to the other ranks,
// which answer with the bands they need; the owned entries inside a band are selected on the device (in
// order), and only those are downloaded and handed to the exchange, which returns the halo; the halo is
// uploaded behind the owned entries, marked with kHaloBit in its slot, and every entry is sorted by cell
// again. The kernels read halo entries as neighbours and skip them otherwise (StepKernels.cuh), so the
// physics is the serial engine's. The step loop is launched from the host a step at a time, with the CPU
// engine's collective calls in the same order (a refresh per evaluation, the global step size, the fault
// vote), so CPU and CUDA ranks follow the same protocol.
//
// Verlet skin for the halo as for the cell list: the bands are widened by two skins, and the list and the
// sort are kept until some rank has used up half the skin (kSkinCheck, then a vote). In between, a refresh
// sends only the current values of the same particles (exchangeAgain) and scatters those it receives to
// their sorted entries. A pair within the radius now was within radius + skin at the last full refresh, when
// both particles were where the bands were tested, so no neighbour is missed; the second skin covers a step
// that moves farther than the skin rule's estimate (CudaHaloRefresh.cu). With no skin (verletSkin 0) every
// evaluation makes a new halo. With SPHFOAM_HALO_OVERLAP=1 the values-only refresh overlaps the interior
// entries' forces (CudaHaloOverlap.cu); otherwise the host round trip of the band's particles is paid
// between the predictor and the force kernel at every evaluation (bench/NOTES.md).
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <limits>

namespace sph::cuda {

namespace {

__global__ void kBeginDecomposedAdvance(Control* c, double tTarget, int maxSteps, double tStop) {
    c->tTarget = tTarget;
    c->tStop = tStop;
    c->maxSteps = maxSteps;
    c->stepsThisCall = 0;
    c->done = 0;
}

// A step that evaluates no rates first (leapfrog with rates kept) sorts nothing before its step size, which
// a pending sort request (setState's) would halt; the refresh before its next evaluation asks again.
__global__ void kDropSortRequest(Control* c) {
    c->needSort = 0;
}

__global__ void kSetDtMin(Control* c, float dtMin) {
    c->dtMinBits = __float_as_uint(dtMin);
}
} // namespace

// mDBC: the solver widens the halo by the largest ghost offset; before each evaluation the rank sets its own
// wall particles' densities from the fluid at their ghosts (owned and halo entries), and a second values-only
// exchange hands them to the other ranks' halo copies (no overlap then).
template <int D> void CudaEngine<D>::setHaloExchange(HaloExchange<D>* h) {
    halo_ = h;
    haloOverlap_ = h && haloOverlapWanted(h->ranks()) && s_.params.boundary != BoundaryType::mdbc;
    fullRefreshDue_ = true; // the next evaluation makes the halo (and the overlap's edge marks) anew
}

template <int D> AdvanceResult CudaEngine<D>::advanceDecomposed(double tTarget, long maxSteps, double tStop) {
    AdvanceResult res;
    const int limit = int(std::min<long>(maxSteps, 1 << 30));
    kBeginDecomposedAdvance<<<1, 1, 0, stream_>>>(v_.ctrl, tTarget, limit, tStop);
    SPH_CUDA_LAUNCH("begin advance");
    Control c = readControl();
    const long long startStep = c.step;
    const bool leapfrog = s_.integrator == IntegratorType::leapfrog;
    const double tiny = 1e-12 * std::max(1.0, std::abs(tTarget));
    bool first = true;
    const double stopTiny = 1e-12 * std::max(1.0, std::abs(tStop));
    while (c.stepsThisCall < limit && c.t < tTarget - tiny && c.t < tStop - stopTiny) {
        // As CpuEngine::ratesToEvaluate: leapfrog keeps its rates, but after setState the ranks decide
        // together whether to evaluate (a rank that owns nothing votes no).
        const bool evaluate = !leapfrog ? true
                              : first   ? halo_->anyRank(!c.ratesValid && nOwned_ > 0)
                                        : !c.ratesValid;
        if (evaluate) {
            evaluateWithHalo(leapfrog, 1); // leapfrog: into its stored rates
        }
        if (s_.adjustTimeStep) { // the smallest stable step of every rank's particles
            c = readControl();
            float local = 0;
            std::memcpy(&local, &c.dtMinBits, sizeof(float));
            const double global = halo_->globalMinDeltaT(local);
            kSetDtMin<<<1, 1, 0, stream_>>>(v_.ctrl, float(global));
        }
        if (!evaluate)
            kDropSortRequest<<<1, 1, 0, stream_>>>(v_.ctrl);
        kComputeDt<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step);
        SPH_CUDA_LAUNCH("time step");
        c = readControl();
        if (c.fault || c.done)
            break; // a step below the floor: the same on every rank (the same global step)
        if (leapfrog)
            kDriftLeapfrog<D><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_);
        else
            kPredictPC<D><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_);
        SPH_CUDA_LAUNCH("predictor");
        evaluateWithHalo(false, leapfrog ? 1 : 0); // leapfrog: its step limit serves the next step
        if (leapfrog)
            kCorrectLeapfrog<D><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_);
        else
            kCorrectPC<D><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_);
        kSkinCheck<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step.skinHalf);
        SPH_CUDA_LAUNCH("corrector");
        c = readControl();
        // One vote per step for both: a fault anywhere (every rank stops at the same step), and some rank
        // having used up its skin (every rank makes a new halo list and sorts before its next evaluation; a
        // rank that did not keeps its needSort clear until then, its kernels run on).
        const bool ok = !c.fault;
        constexpr unsigned kFaultVote = 1u, kSortVote = 2u;
        const unsigned votes =
            halo_->anyRankEach((ok ? 0u : kFaultVote) | (c.needSort != 0 ? kSortVote : 0u));
        if ((votes & kFaultVote) && ok) {
            res.fault = true;
            res.faultMessage = kFaultOnAnotherRank;
            break;
        }
        if (!ok)
            break;
        if (votes & kSortVote)
            fullRefreshDue_ = true;
        first = false;
    }
    hostStep_ = c.step;
    if (c.stepsThisCall > 0)
        lastDt_ = std::max(1e-30, double(c.dt));
    res.steps = long(c.step - startStep);
    res.time = c.t;
    if (!res.fault)
        faultResult(c, res);
    return res;
}

template void CudaEngine<2>::setHaloExchange(HaloExchange<2>*);
template void CudaEngine<3>::setHaloExchange(HaloExchange<3>*);
template AdvanceResult CudaEngine<2>::advanceDecomposed(double, long, double);
template AdvanceResult CudaEngine<3>::advanceDecomposed(double, long, double);

} // namespace sph::cuda
