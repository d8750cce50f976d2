// The CUDA engine as one rank of sphFoam -parallel (libsph/parallel): it integrates this rank's particles
// (those of setState) and, before every rate evaluation, reads current copies of the other ranks' particles
// within reach (the halo), which the HaloExchange brings through MPI.
//
// The exchange is staged through pinned host memory: the owned entries are put back in setState order on
// the device, downloaded, handed to the exchange (which sends the ones other ranks need and returns the
// halo), and the halo is uploaded behind them, marked with kHaloBit in its slot; then every entry is sorted
// by cell again. The kernels read halo entries as neighbours and skip them otherwise (StepKernels.cuh), so
// the physics is the serial engine's. The step loop is launched from the host a step at a time, with the CPU
// engine's collective calls in the same order (a refresh per evaluation, the global step size, the fault
// vote), so CPU and CUDA ranks follow the same protocol. Not overlapped with the interior computation, and a
// host round trip per evaluation: correct first; bench/NOTES.md records what it costs.
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace sph::cuda {

namespace {
constexpr int kBlockD = 128;
int blocksD(long long n) {
    return int((n + kBlockD - 1) / kBlockD);
}

// dst[setState index] = src[entry] for the owned entries (halo entries are dropped).
template <class T> __global__ void kToSetStateOrder(int n, const std::uint32_t* slot, const T* src, T* dst) {
    const int k = blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= n)
        return;
    const std::uint32_t s = slot[k];
    if (!(s & kHaloBit))
        dst[s & kSlotIndexMask] = src[k];
}

__global__ void kBeginDecomposedAdvance(Control* c, double tTarget, int maxSteps) {
    c->tTarget = tTarget;
    c->maxSteps = maxSteps;
    c->stepsThisCall = 0;
    c->done = 0;
}

__global__ void kRequestSort(Control* c) {
    c->needSort = 1;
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

template <int D> void CudaEngine<D>::setHaloExchange(HaloExchange<D>* h) {
    if (h && s_.params.boundary == BoundaryType::mdbc)
        throw Error("boundaryForce type mdbc does not run with -parallel yet (run without -parallel, or use "
                    "type dynamic)");
    halo_ = h;
}

// Grows the per-particle arrays to hold `entries`, keeping the owned entries (in setState order, which
// refreshHalo has restored before calling) and the control block.
template <int D> void CudaEngine<D>::ensureCapacity(int entries) {
    if (entries <= capacity_)
        return;
    const std::size_t No = std::size_t(nOwned_);
    const Control c = readControl();
    std::vector<float4> a(No), b(No), extra0(No), extra1(No);
    std::vector<float> e(No);
    std::vector<std::uint32_t> slot(No);
    float4* x0 = v_.A0 ? v_.A0 : v_.RaOld; // the start-of-step state, or leapfrog's stored rates
    float4* x1 = v_.V0 ? v_.V0 : v_.RbOld;
    auto down = [&](void* dst, const void* src, std::size_t bytes) {
        if (bytes)
            SPH_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDeviceToHost, stream_));
    };
    down(a.data(), v_.A, No * 16);
    down(b.data(), v_.B, No * 16);
    down(e.data(), v_.e, No * 4);
    down(slot.data(), v_.slot, No * 4);
    down(extra0.data(), x0, No * 16);
    down(extra1.data(), x1, No * 16);
    SPH_CUDA(cudaStreamSynchronize(stream_));
    const long long room = (long long)entries * 5 / 4 + 4096;
    allocate(nOwned_, int(std::min<long long>(room, (1ll << 30) - 1)));
    x0 = v_.A0 ? v_.A0 : v_.RaOld;
    x1 = v_.V0 ? v_.V0 : v_.RbOld;
    auto up = [&](void* dst, const void* src, std::size_t bytes) {
        if (bytes)
            SPH_CUDA(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyHostToDevice, stream_));
    };
    up(v_.A, a.data(), No * 16);
    up(v_.B, b.data(), No * 16);
    up(v_.e, e.data(), No * 4);
    up(v_.slot, slot.data(), No * 4);
    up(x0, extra0.data(), No * 16);
    up(x1, extra1.data(), No * 16);
    *hostCtrl_ = c;
    SPH_CUDA(cudaMemcpyAsync(v_.ctrl, hostCtrl_, sizeof(Control), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the host vectors go out of scope
}

// The owned entries back in setState order, downloaded; the exchange; the halo uploaded behind them, and a
// sort requested. Collective (the exchange).
template <int D> void CudaEngine<D>::refreshHalo() {
    const std::size_t No = std::size_t(nOwned_);
    if (!inSetStateOrder_ && n_ > 0) {
        // Rates are dead at a refresh (the evaluation that follows writes them): their buffer is the scratch.
        auto unsort4 = [&](float4* a) {
            auto* tmp = v_.Ra;
            kToSetStateOrder<float4><<<blocksD(n_), kBlockD, 0, stream_>>>(n_, v_.slot, a, tmp);
            SPH_CUDA(cudaMemcpyAsync(a, tmp, No * 16, cudaMemcpyDeviceToDevice, stream_));
        };
        auto unsort1 = [&](std::uint32_t* a) {
            auto* tmp = (std::uint32_t*)v_.Ra;
            kToSetStateOrder<std::uint32_t><<<blocksD(n_), kBlockD, 0, stream_>>>(n_, v_.slot, a, tmp);
            SPH_CUDA(cudaMemcpyAsync(a, tmp, No * 4, cudaMemcpyDeviceToDevice, stream_));
        };
        unsort4(v_.A);
        unsort4(v_.B);
        unsort1((std::uint32_t*)v_.e);
        float4* carried[4] = {v_.A0, v_.V0, v_.RaOld, v_.RbOld};
        for (float4* a : carried)
            if (a)
                unsort4(a);
        unsort1(v_.slot); // last: the others are placed by it
        SPH_CUDA_LAUNCH("halo refresh: back to setState order");
        inSetStateOrder_ = true;
    }
    n_ = v_.n = nOwned_;
    if (No) {
        SPH_CUDA(cudaMemcpyAsync(pinA_, v_.A, No * 16, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaMemcpyAsync(pinB_, v_.B, No * 16, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaMemcpyAsync(pinE_, v_.e, No * 4, cudaMemcpyDeviceToHost, stream_));
    }
    SPH_CUDA(cudaStreamSynchronize(stream_));
    unpackDeviceStateOwned();
    haloSet_ = host_;
    halo_->refresh(haloSet_); // collective
    const std::size_t total = haloSet_.size(), H = total - No;
    ensureCapacity(int(total));
    for (std::size_t k = No; k < total; ++k) {
        const bool boundary = haloSet_.kind[k] == ParticleKind::boundary;
        // One mass per kind on the device: a rank that owns none of a kind takes it from the halo.
        float& m = boundary ? v_.massBoundary : v_.massFluid;
        if (m == 0)
            m = float(haloSet_.m[k]);
        else if (std::abs(m - haloSet_.m[k]) > 1e-6 * std::abs(haloSet_.m[k]))
            throw Error("the CUDA engine needs one mass per particle kind; halo particle " +
                        std::to_string(haloSet_.id[k]) + " differs");
        float x[3] = {0, 0, 0}, u[3] = {0, 0, 0};
        for (int d = 0; d < D; ++d) {
            x[d] = float(haloSet_.x[d][k]);
            u[d] = float(haloSet_.v[d][k]);
        }
        const float rho = float(haloSet_.rho[k]);
        pinA_[k] = make_float4(x[0], x[1], x[2], rho);
        pinB_[k] = make_float4(u[0], u[1], u[2], pressureOverRho2(v_.prm.eos, rho));
        pinE_[k] = float(haloSet_.e[k]);
        pinSlot_[k] = std::uint32_t(k) | kHaloBit | (boundary ? kBoundaryBit : 0u);
    }
    if (H) {
        SPH_CUDA(cudaMemcpyAsync(v_.A + No, pinA_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.B + No, pinB_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.e + No, pinE_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.slot + No, pinSlot_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
    }
    n_ = v_.n = int(total);
    kRequestSort<<<1, 1, 0, stream_>>>(v_.ctrl);
    SPH_CUDA_LAUNCH("halo refresh");
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the pinned buffers are written again by the next refresh
    inSetStateOrder_ = false;                 // the sort that follows reorders every entry
}

// The owned entries, downloaded in setState order into pinA_.. by refreshHalo, into host_.
template <int D> void CudaEngine<D>::unpackDeviceStateOwned() {
    for (int i = 0; i < nOwned_; ++i) {
        const float4 a = pinA_[i], b = pinB_[i];
        const float xa[3] = {a.x, a.y, a.z}, va[3] = {b.x, b.y, b.z};
        for (int d = 0; d < D; ++d) {
            host_.x[d][i] = xa[d];
            host_.v[d][i] = va[d];
        }
        host_.rho[i] = a.w;
        host_.e[i] = pinE_[i];
    }
}

template <int D> AdvanceResult CudaEngine<D>::advanceDecomposed(double tTarget, long maxSteps) {
    AdvanceResult res;
    const int limit = int(std::min<long>(maxSteps, 1 << 30));
    kBeginDecomposedAdvance<<<1, 1, 0, stream_>>>(v_.ctrl, tTarget, limit);
    SPH_CUDA_LAUNCH("begin advance");
    Control c = readControl();
    const long long startStep = c.step;
    const bool leapfrog = s_.integrator == IntegratorType::leapfrog;
    const double tiny = 1e-12 * std::max(1.0, std::abs(tTarget));
    bool first = true;
    while (c.stepsThisCall < limit && c.t < tTarget - tiny) {
        // As CpuEngine::ratesToEvaluate: leapfrog keeps its rates, but after setState the ranks decide
        // together whether to evaluate (a rank that owns nothing votes no).
        const bool evaluate = !leapfrog ? true
                              : first   ? halo_->anyRank(!c.ratesValid && nOwned_ > 0)
                                        : !c.ratesValid;
        if (evaluate) {
            refreshHalo();
            enqueueSort();
            if (leapfrog)
                enqueueForce(v_.RaOld, v_.RbOld, 1, 0);
            else
                enqueueForce(v_.Ra, v_.Rb, 1, 0);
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
            kDriftLeapfrog<D><<<blocksD(n_), kBlockD, 0, stream_>>>(v_);
        else
            kPredictPC<D><<<blocksD(n_), kBlockD, 0, stream_>>>(v_);
        SPH_CUDA_LAUNCH("predictor");
        refreshHalo();
        enqueueSort();
        enqueueForce(v_.Ra, v_.Rb, leapfrog ? 1 : 0, 0); // leapfrog: its step limit serves the next step
        if (leapfrog)
            kCorrectLeapfrog<D><<<blocksD(n_), kBlockD, 0, stream_>>>(v_);
        else
            kCorrectPC<D><<<blocksD(n_), kBlockD, 0, stream_>>>(v_);
        SPH_CUDA_LAUNCH("corrector");
        c = readControl();
        const bool ok = !c.fault;
        if (halo_->anyRank(!ok) && ok) { // every rank stops at the same step
            res.fault = true;
            res.faultMessage = kFaultOnAnotherRank;
            break;
        }
        if (!ok)
            break;
        first = false;
    }
    hostStep_ = c.step;
    if (c.stepsThisCall > 0)
        lastDt_ = std::max(1e-30, double(c.dt));
    res.steps = long(c.step - startStep);
    if (!res.fault)
        faultResult(c, res);
    return res;
}

template void CudaEngine<2>::setHaloExchange(HaloExchange<2>*);
template void CudaEngine<3>::setHaloExchange(HaloExchange<3>*);
template AdvanceResult CudaEngine<2>::advanceDecomposed(double, long);
template AdvanceResult CudaEngine<3>::advanceDecomposed(double, long);

} // namespace sph::cuda
