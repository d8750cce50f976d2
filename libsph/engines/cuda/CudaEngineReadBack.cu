// What the CUDA engine gives back to the host outside the step loop: its state (getState), the diagnostics of
// that state, and the neighbour sets of a fresh sort (for the tests against the CPU engine's lists). Kept
// apart from CudaEngine.cu, which holds the step loop.
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/StateUnpack.cuh"
#include <algorithm>
#include <fmt/format.h>

namespace sph::cuda {

template <int D> void CudaEngine<D>::getState(ParticleSet<D>& ps, TimeState& ts) {
    const std::size_t N = std::size_t(n_);
    SPH_CUDA(cudaMemcpyAsync(pinA_, v_.A, N * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinB_, v_.B, N * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinE_, v_.e, N * 4, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinSlot_, v_.slot, N * 4, cudaMemcpyDeviceToHost, stream_));
    if (v_.xlo)
        SPH_CUDA(cudaMemcpyAsync(pinLo_, v_.xlo, N * sizeof(PosLo<D>), cudaMemcpyDeviceToHost, stream_));
    Control c = readControl();
    unpackDeviceState<D>({pinA_, pinB_, pinE_, pinSlot_, N, v_.prm.eos.rho0, pinLo_}, host_);
    ps = host_;
    ts.time = c.t;
    ts.step = c.step;
    ts.deltaT = c.dt > 0 ? c.dt : lastDt_;
}

template <int D> Diagnostics CudaEngine<D>::diagnostics() {
    ParticleSet<D> ps;
    TimeState ts;
    getState(ps, ts);
    return computeDiagnostics(ps, s_.params.g);
}

template <int D> std::vector<std::vector<std::uint32_t>> CudaEngine<D>::neighbourSets(double radius) {
    // A sort outside any step: set the flag, run the sort path once, read the lists back.
    int one = 1;
    SPH_CUDA(cudaMemcpyAsync(&v_.ctrl->needSort, &one, sizeof(int), cudaMemcpyHostToDevice, stream_));
    int zero = 0;
    SPH_CUDA(cudaMemcpyAsync(&v_.ctrl->done, &zero, sizeof(int), cudaMemcpyHostToDevice, stream_));
    enqueueSort();
    SPH_CUDA(cudaStreamSynchronize(stream_));
    fullRefreshDue_ = true; // -parallel: the halo's position tables are those of the sort before this one
    const std::size_t N = std::size_t(n_);
    auto copy = [&](void* dst, const void* src, std::size_t bytes, cudaMemcpyKind kind) {
        SPH_CUDA(cudaMemcpyAsync(dst, src, bytes, kind, stream_));
        SPH_CUDA(cudaStreamSynchronize(stream_));
    };
    std::vector<std::uint32_t> count(N), offsets(N + 1, 0);
    std::uint32_t *dCount = nullptr, *dOff = nullptr, *dOut = nullptr;
    SPH_CUDA(cudaMalloc(&dCount, N * 4));
    kNeighbourCounts<D>
        <<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_, float(radius * radius), dCount, nullptr, nullptr);
    copy(count.data(), dCount, N * 4, cudaMemcpyDeviceToHost);
    for (std::size_t k = 0; k < N; ++k)
        offsets[k + 1] = offsets[k] + count[k];
    SPH_CUDA(cudaMalloc(&dOff, N * 4));
    SPH_CUDA(cudaMalloc(&dOut, std::max<std::size_t>(offsets[N], 1) * 4));
    copy(dOff, offsets.data(), N * 4, cudaMemcpyHostToDevice);
    kNeighbourCounts<D>
        <<<rankBlocks(n_), kRankBlock, 0, stream_>>>(v_, float(radius * radius), nullptr, dOff, dOut);
    std::vector<std::uint32_t> flat(offsets[N]), slots(N);
    copy(flat.data(), dOut, flat.size() * 4, cudaMemcpyDeviceToHost);
    copy(slots.data(), v_.slot, N * 4, cudaMemcpyDeviceToHost);
    cudaFree(dCount);
    cudaFree(dOff);
    cudaFree(dOut);
    std::vector<std::vector<std::uint32_t>> sets(N);
    for (std::size_t k = 0; k < N; ++k) {
        auto& s = sets[slots[k] & kSlotIndexMask];
        s.assign(flat.begin() + offsets[k], flat.begin() + offsets[k + 1]);
        std::sort(s.begin(), s.end());
    }
    return sets;
}

template <int D> std::string CudaEngine<D>::kernelChoices() const {
    const bool leapfrog = s_.integrator == IntegratorType::leapfrog;
    return fmt::format(fmt::runtime("force kernel {} lane{} per particle{}; positions {}; {}"),
                       threadsPerParticle_, threadsPerParticle_ == 1 ? "" : "s",
                       v_.list.entries ? " with a neighbour list" : "", v_.xlo ? "compensated" : "float",
                       !leapfrog        ? "integrator kernels predictor and corrector"
                       : fusedLeapfrog_ ? "leapfrog corrector fused with the next drift"
                                        : "leapfrog drift and corrector apart");
}

template void CudaEngine<2>::getState(ParticleSet<2>&, TimeState&);
template Diagnostics CudaEngine<2>::diagnostics();
template std::vector<std::vector<std::uint32_t>> CudaEngine<2>::neighbourSets(double);
template void CudaEngine<3>::getState(ParticleSet<3>&, TimeState&);
template Diagnostics CudaEngine<3>::diagnostics();
template std::vector<std::vector<std::uint32_t>> CudaEngine<3>::neighbourSets(double);
template std::string CudaEngine<2>::kernelChoices() const;
template std::string CudaEngine<3>::kernelChoices() const;

} // namespace sph::cuda
