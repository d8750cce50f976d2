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
// vote), so CPU and CUDA ranks follow the same protocol. Not overlapped with the interior computation: a host
// round trip of the band's particles per evaluation; bench/NOTES.md records what it costs.
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cub/device/device_select.cuh>
#include <fmt/format.h>
#include <limits>

namespace sph::cuda {

namespace {
constexpr int kBlockD = 128;
int blocksD(long long n) { // at least one block: a rank may hold no particle
    return std::max(1, int((n + kBlockD - 1) / kBlockD));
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
// carries the same bits as the original.
template <int D> __global__ void kHaloPressure(DeviceView<D> v, int from) {
    const int k = from + blockIdx.x * blockDim.x + threadIdx.x;
    if (k >= v.n)
        return;
    v.B[k].w = pressureOverRho2(v.prm.eos, v.A[k].w);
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
    if (entries > (1 << 30) - 1)
        throw Error(
            fmt::format(fmt::runtime("the CUDA engine holds at most 2^30 entries; this rank would hold {} "
                                     "with its halo (use more ranks)"),
                        entries));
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

template <int D> void CudaEngine<D>::allocateHaloScratch() {
    const std::size_t N = std::size_t(std::max(capacity_, 1));
    auto alloc = [&](std::size_t bytes) { return deviceAlloc(bytes); };
    hs_.index = (std::uint32_t*)alloc(N * 4);
    hs_.flag = (std::uint8_t*)alloc(N);
    hs_.selected = (std::uint32_t*)alloc(N * 4);
    hs_.count = (unsigned*)alloc(sizeof(unsigned));
    hs_.A = (float4*)alloc(N * 16);
    hs_.B = (float4*)alloc(N * 16);
    hs_.e = (float*)alloc(N * 4);
    hs_.extent = (unsigned*)alloc(2 * sizeof(unsigned));
    hs_.bands = (HaloBand*)alloc(kMaxHaloBands * sizeof(HaloBand));
    hs_.tempBytes = 0;
    SPH_CUDA(cub::DeviceSelect::Flagged(nullptr, hs_.tempBytes, hs_.index, hs_.flag, hs_.selected, hs_.count,
                                        int(N), stream_));
    hs_.temp = alloc(std::max<std::size_t>(hs_.tempBytes, 1));
}

// Phase 1 and the selection: the owned extent to the other ranks, their bands back, the owned entries inside
// a band selected (in owned order), gathered and downloaded. Collective.
template <int D> ParticleSet<D> CudaEngine<D>::haloCandidates() {
    const int No = nOwned_, axis = halo_->axis();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    if (No > 0) {
        const unsigned init[2] = {0xffffffffu, 0u};
        SPH_CUDA(cudaMemcpyAsync(hs_.extent, init, sizeof init, cudaMemcpyHostToDevice, stream_));
        kAxisExtent<<<blocksD(No), kBlockD, 0, stream_>>>(No, v_.A, axis, hs_.extent);
        SPH_CUDA_LAUNCH("halo: owned extent");
        unsigned got[2];
        SPH_CUDA(cudaMemcpyAsync(got, hs_.extent, sizeof got, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaStreamSynchronize(stream_));
        lo = fromOrderedBits(got[0]);
        hi = fromOrderedBits(got[1]);
    }
    const std::vector<HaloBand> bands = halo_->bands(lo, hi); // collective
    if (bands.size() > std::size_t(kMaxHaloBands))
        throw Error(fmt::format(fmt::runtime("the CUDA engine runs on at most {} ranks with -parallel"),
                                kMaxHaloBands + 1));
    unsigned count = 0;
    if (No > 0 && !bands.empty()) {
        SPH_CUDA(cudaMemcpyAsync(hs_.bands, bands.data(), bands.size() * sizeof(HaloBand),
                                 cudaMemcpyHostToDevice, stream_));
        kFlagBands<<<blocksD(No), kBlockD, 0, stream_>>>(No, v_.A, axis, hs_.bands, int(bands.size()),
                                                         hs_.index, hs_.flag);
        SPH_CUDA(cub::DeviceSelect::Flagged(hs_.temp, hs_.tempBytes, hs_.index, hs_.flag, hs_.selected,
                                            hs_.count, No, stream_));
        kGatherSelected<<<blocksD(No), kBlockD, 0, stream_>>>(hs_.count, hs_.selected, v_.A, v_.B, v_.e,
                                                              hs_.A, hs_.B, hs_.e);
        SPH_CUDA_LAUNCH("halo: selection");
        SPH_CUDA(cudaMemcpyAsync(&count, hs_.count, sizeof count, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaStreamSynchronize(stream_)); // also keeps `bands` alive until its copy is done
    }
    if (count) {
        SPH_CUDA(cudaMemcpyAsync(pinA_, hs_.A, count * 16, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaMemcpyAsync(pinB_, hs_.B, count * 16, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaMemcpyAsync(pinE_, hs_.e, count * 4, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaMemcpyAsync(pinSlot_, hs_.selected, count * 4, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaStreamSynchronize(stream_));
    }
    ParticleSet<D> c;
    c.resize(count);
    for (unsigned j = 0; j < count; ++j) {
        const std::size_t i = pinSlot_[j]; // setState index: masses, kinds and ids are the host's
        const float4 a = pinA_[j], b = pinB_[j];
        const float xa[3] = {a.x, a.y, a.z}, va[3] = {b.x, b.y, b.z};
        for (int d = 0; d < D; ++d) {
            c.x[d][j] = xa[d];
            c.v[d][j] = va[d];
        }
        c.rho[j] = a.w;
        c.e[j] = pinE_[j];
        c.m[j] = host_.m[i];
        c.kind[j] = host_.kind[i];
        c.id[j] = host_.id[i];
    }
    return c;
}

// The owned entries back in setState order; the two-phase exchange; the halo uploaded behind them, and a
// sort requested. Collective.
template <int D> void CudaEngine<D>::refreshHalo() {
    const std::size_t No = std::size_t(nOwned_);
    if (!hs_.index)
        allocateHaloScratch();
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
    const ParticleSet<D> halo = halo_->exchange(haloCandidates()); // collective (both phases)
    const std::size_t H = halo.size(), total = No + H;
    ensureCapacity(int(total));
    for (std::size_t h = 0; h < H; ++h) {
        const std::size_t k = No + h;
        const bool boundary = halo.kind[h] == ParticleKind::boundary;
        // One mass per kind on the device: a rank that owns none of a kind takes it from the halo.
        float& m = boundary ? v_.massBoundary : v_.massFluid;
        if (m == 0)
            m = float(halo.m[h]);
        else if (std::abs(m - halo.m[h]) > 1e-6 * std::abs(halo.m[h]))
            throw Error("the CUDA engine needs one mass per particle kind; halo particle " +
                        std::to_string(halo.id[h]) + " differs");
        float x[3] = {0, 0, 0}, u[3] = {0, 0, 0};
        for (int d = 0; d < D; ++d) {
            x[d] = float(halo.x[d][h]);
            u[d] = float(halo.v[d][h]);
        }
        const float rho = float(halo.rho[h]);
        pinA_[k] = make_float4(x[0], x[1], x[2], rho);
        pinB_[k] = make_float4(u[0], u[1], u[2], 0.f); // P/rho^2: kHaloPressure
        pinE_[k] = float(halo.e[h]);
        pinSlot_[k] = std::uint32_t(k) | kHaloBit | (boundary ? kBoundaryBit : 0u);
    }
    if (H) {
        SPH_CUDA(cudaMemcpyAsync(v_.A + No, pinA_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.B + No, pinB_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.e + No, pinE_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.slot + No, pinSlot_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
    }
    n_ = v_.n = int(total);
    if (H)
        kHaloPressure<D><<<blocksD((long long)H), kBlockD, 0, stream_>>>(v_, int(No));
    kRequestSort<<<1, 1, 0, stream_>>>(v_.ctrl);
    SPH_CUDA_LAUNCH("halo refresh");
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the pinned buffers are written again by the next refresh
    inSetStateOrder_ = false;                 // the sort that follows reorders every entry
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
template void CudaEngine<2>::allocateHaloScratch();
template void CudaEngine<3>::allocateHaloScratch();
template AdvanceResult CudaEngine<3>::advanceDecomposed(double, long);

} // namespace sph::cuda
