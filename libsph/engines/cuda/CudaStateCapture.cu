// Output overlapped with the steps (issue 3): at a write time the CUDA engine copies its state on the device
// (ordered after the last step on the engine stream, ~40 B per particle at device bandwidth), and a second
// stream copies that snapshot to pinned host memory while the engine stream goes on with the next steps. The
// writer thread waits for the copy and unpacks it (StateUnpack.cuh) off the solver thread.
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/StateUnpack.cuh"
#include <algorithm>
#include <utility>

namespace sph::cuda {

// Owned jointly by the engine (which reuses it while no capture holds it) and the capture in flight, so a
// capture stays valid when the engine re-allocates (particles removed) or is destroyed before collection.
struct CaptureBuffers {
    std::size_t n = 0;
    float4 *dA = nullptr, *dB = nullptr; // device snapshot
    float* dE = nullptr;
    std::uint32_t* dSlot = nullptr;
    void* dLo = nullptr;                 // the positions' low parts (loBytes each; none when 0)
    float4 *hA = nullptr, *hB = nullptr; // pinned host copy
    float* hE = nullptr;
    std::uint32_t* hSlot = nullptr;
    void* hLo = nullptr;
    std::size_t loBytes = 0;
    cudaStream_t copyStream = nullptr;
    cudaEvent_t taken = nullptr, copied = nullptr;
    long long hostStep_ = -1; // for SPH_CUDA's messages

    CaptureBuffers(std::size_t count, std::size_t lowPartBytes, long long step)
        : n(count), loBytes(lowPartBytes), hostStep_(step) {
        try {
            SPH_CUDA(cudaStreamCreateWithFlags(&copyStream, cudaStreamNonBlocking));
            SPH_CUDA(cudaEventCreateWithFlags(&taken, cudaEventDisableTiming));
            SPH_CUDA(cudaEventCreateWithFlags(&copied, cudaEventDisableTiming));
            SPH_CUDA(cudaMalloc(&dA, n * 16));
            SPH_CUDA(cudaMalloc(&dB, n * 16));
            SPH_CUDA(cudaMalloc(&dE, n * 4));
            SPH_CUDA(cudaMalloc(&dSlot, n * 4));
            SPH_CUDA(cudaMallocHost(&hA, n * 16));
            SPH_CUDA(cudaMallocHost(&hB, n * 16));
            SPH_CUDA(cudaMallocHost(&hE, n * 4));
            SPH_CUDA(cudaMallocHost(&hSlot, n * 4));
            if (loBytes) {
                SPH_CUDA(cudaMalloc(&dLo, n * loBytes));
                SPH_CUDA(cudaMallocHost(&hLo, n * loBytes));
            }
        } catch (...) { // a half-built object gets no destructor call: free what was made
            release();
            throw;
        }
    }
    ~CaptureBuffers() { release(); }
    void release() noexcept { // no throw: also during unwinding
        for (void* p : {(void*)dA, (void*)dB, (void*)dE, (void*)dSlot, dLo})
            if (p)
                cudaFree(p);
        for (void* p : {(void*)hA, (void*)hB, (void*)hE, (void*)hSlot, hLo})
            if (p)
                cudaFreeHost(p);
        if (taken)
            cudaEventDestroy(taken);
        if (copied)
            cudaEventDestroy(copied);
        if (copyStream)
            cudaStreamDestroy(copyStream);
        dA = dB = nullptr;
        dE = nullptr;
        dSlot = nullptr;
        hA = hB = nullptr;
        hE = nullptr;
        hSlot = nullptr;
        dLo = hLo = nullptr;
        taken = copied = nullptr;
        copyStream = nullptr;
    }
    CaptureBuffers(const CaptureBuffers&) = delete;
    CaptureBuffers& operator=(const CaptureBuffers&) = delete;
};

namespace {

template <int D> class CudaStateCapture final : public StateCapture<D> {
  public:
    CudaStateCapture(std::shared_ptr<CaptureBuffers> b, std::shared_ptr<const ParticleSet<D>> templ,
                     const TimeState& ts, double rho0)
        : StateCapture<D>(ts), b_(std::move(b)), templ_(std::move(templ)), hostStep_(ts.step), rho0_(rho0) {}

    void collect(ParticleSet<D>& ps) override {
        if (!b_)
            throw Error("internal: a CUDA state capture was collected twice");
        SPH_CUDA(cudaEventSynchronize(b_->copied));
        ps = *templ_; // masses, kinds, ids (and sizes); the rest is overwritten
        unpackDeviceState<D>({b_->hA, b_->hB, b_->hE, b_->hSlot, b_->n, rho0_, b_->hLo}, ps);
        b_.reset(); // the engine may reuse the buffers from now on
    }

  private:
    std::shared_ptr<CaptureBuffers> b_;
    std::shared_ptr<const ParticleSet<D>> templ_;
    long long hostStep_;
    double rho0_; // kg/m^3, the device's reference density (the rows carry rho - rho0)
};

} // namespace

template <int D> std::unique_ptr<StateCapture<D>> CudaEngine<D>::captureState() {
    const std::size_t N = std::size_t(n_);
    // A capture still held (not yet collected) keeps its buffers; this one takes a free set of the pool, or
    // new ones. The pool keeps up to kCapturePool sets: the writer's capture and the run-time probes' one are
    // in flight together, and allocating pinned memory per capture costs milliseconds.
    // Where the card has no room for the ~80 B per particle of the snapshot (device and pinned), the state is
    // downloaded now instead: slower output, the same result.
    // After one failure to allocate them (for this particle count) every later write downloads directly.
    if (captureFailedFor_ == n_)
        return Engine<D>::captureState();
    const std::size_t loBytes = v_.xlo ? sizeof(PosLo<D>) : 0;
    capturePool_.erase(std::remove_if(capturePool_.begin(), capturePool_.end(),
                                      [&](const std::shared_ptr<CaptureBuffers>& b) {
                                          return b.use_count() == 1 && // free, and the wrong size
                                                 (b->n != N || b->loBytes != loBytes);
                                      }),
                       capturePool_.end());
    std::shared_ptr<CaptureBuffers> taken;
    for (const auto& b : capturePool_)
        if (b.use_count() == 1) {
            taken = b;
            break;
        }
    if (!taken) {
        try {
            taken = std::make_shared<CaptureBuffers>(N, loBytes, hostStep_);
        } catch (const Error&) {
            (void)cudaGetLastError(); // an out-of-memory error is not sticky; clear it
            // No room even for one set: never try again. With sets in the pool (all held now), only this
            // capture downloads directly.
            if (capturePool_.empty())
                captureFailedFor_ = n_;
            return Engine<D>::captureState();
        }
        if (capturePool_.size() < kCapturePool)
            capturePool_.push_back(taken);
    }
    taken->hostStep_ = hostStep_;
    CaptureBuffers& b = *taken;
    SPH_CUDA(cudaMemcpyAsync(b.dA, v_.A, N * 16, cudaMemcpyDeviceToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(b.dB, v_.B, N * 16, cudaMemcpyDeviceToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(b.dE, v_.e, N * 4, cudaMemcpyDeviceToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(b.dSlot, v_.slot, N * 4, cudaMemcpyDeviceToDevice, stream_));
    if (loBytes)
        SPH_CUDA(cudaMemcpyAsync(b.dLo, v_.xlo, N * loBytes, cudaMemcpyDeviceToDevice, stream_));
    SPH_CUDA(cudaEventRecord(b.taken, stream_));
    SPH_CUDA(cudaStreamWaitEvent(b.copyStream, b.taken, 0));
    SPH_CUDA(cudaMemcpyAsync(b.hA, b.dA, N * 16, cudaMemcpyDeviceToHost, b.copyStream));
    SPH_CUDA(cudaMemcpyAsync(b.hB, b.dB, N * 16, cudaMemcpyDeviceToHost, b.copyStream));
    SPH_CUDA(cudaMemcpyAsync(b.hE, b.dE, N * 4, cudaMemcpyDeviceToHost, b.copyStream));
    SPH_CUDA(cudaMemcpyAsync(b.hSlot, b.dSlot, N * 4, cudaMemcpyDeviceToHost, b.copyStream));
    if (loBytes)
        SPH_CUDA(cudaMemcpyAsync(b.hLo, b.dLo, N * loBytes, cudaMemcpyDeviceToHost, b.copyStream));
    SPH_CUDA(cudaEventRecord(b.copied, b.copyStream));
    const Control c = readControl(); // waits for the device-side copy only (the engine stream is idle)
    TimeState ts;
    ts.time = c.t;
    ts.step = c.step;
    ts.deltaT = c.dt > 0 ? c.dt : lastDt_;
    if (!captureTemplate_) // -parallel's setState makes none
        captureTemplate_ = std::make_shared<const ParticleSet<D>>(host_);
    return std::make_unique<CudaStateCapture<D>>(std::move(taken), captureTemplate_, ts, v_.prm.eos.rho0);
}

template std::unique_ptr<StateCapture<2>> CudaEngine<2>::captureState();
template std::unique_ptr<StateCapture<3>> CudaEngine<3>::captureState();

} // namespace sph::cuda
