// The CUDA engine's carried integrator state (for exact restarts) and its out-of-domain count (for the
// solver's checks between writes). Kept apart from CudaEngine.cu, which holds the step loop.
//
// What leapfrog carries on the device between steps (StepKernels.cuh): RaOld = (dv/dt, drho/dt) and
// RbOld = (XSPH correction, de/dt) of the last evaluation, in cell-sorted order; Control::ratesValid = 1 once
// they belong to the current state; Control::dtMinBits = the smallest stable step of that evaluation (float
// bits), which the next kComputeDt turns into the step. Predictor-corrector and symplectic carry nothing.
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "particles/DomainCheck.hpp"
#include <cstring>
#include <fmt/format.h>

namespace sph::cuda {

namespace {
constexpr int kCountBlock = 128;

struct DomainBounds {
    double lo[3], hi[3]; // m
};

// Counts the fluid particles outside the domain. The comparison is in double, on the float positions widened
// plus their low parts where kept (as StateUnpack.cuh forms them), so it agrees with the host-side removal in
// the solver, which sees the same values after getState.
template <int D> __global__ void kCountOutsideDomain(DeviceView<D> v, DomainBounds b, unsigned* count) {
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n || (v.slot[i] & (kBoundaryBit | kHaloBit)))
        return;
    const float4 a = v.A[i];
    double x[3] = {a.x, a.y, a.z};
    if (v.xlo) {
        const PosLo<D> lo = v.xlo[i];
        x[0] += double(lo.x);
        x[1] += double(lo.y);
        if constexpr (D == 3)
            x[2] += double(lo.z);
    }
    if (outsideDomain<D>(b.lo, b.hi, x))
        atomicAdd(count, 1u);
}
} // namespace

template <int D> CarriedState<D> CudaEngine<D>::exportCarried() {
    CarriedState<D> c;
    if (!carriesStateBetweenSteps() || n_ == 0)
        return c;
    const Control ctrl = readControl();
    if (!ctrl.ratesValid)
        return c;                          // no step since setState: the next step evaluates afresh anyway
    const std::size_t N = std::size_t(n_); // entries on the device: the owned particles, then any halo
    std::vector<float4> ra(N), rb(N);
    SPH_CUDA(cudaMemcpyAsync(ra.data(), v_.RaOld, N * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(rb.data(), v_.RbOld, N * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinSlot_, v_.slot, N * 4, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    c.resize(std::size_t(nOwned_));
    for (std::size_t k = 0; k < N; ++k) {
        if (pinSlot_[k] & kHaloBit)
            continue;
        const std::size_t i = pinSlot_[k] & kSlotIndexMask; // back to setState order
        const float a[3] = {ra[k].x, ra[k].y, ra[k].z}, b[3] = {rb[k].x, rb[k].y, rb[k].z};
        for (int d = 0; d < D; ++d) {
            c.dvdt[d][i] = a[d];
            c.xsph[d][i] = b[d];
        }
        c.drhodt[i] = ra[k].w;
        c.dedt[i] = rb[k].w;
    }
    float dtMin = 0;
    std::memcpy(&dtMin, &ctrl.dtMinBits, sizeof(float));
    c.stableDeltaT = dtMin;
    return c;
}

template <int D> void CudaEngine<D>::importCarried(const CarriedState<D>& c) {
    if (!carriesStateBetweenSteps() || c.empty())
        return;
    const std::size_t N = std::size_t(nOwned_);
    if (c.size() != N)
        throw Error(fmt::format(
            fmt::runtime("carried integrator state for {} particles given to an engine holding {}"), c.size(),
            N));
    // The rates go to the entry that holds each particle: setState leaves the arrays in setState order, or
    // already sorted by cell where it sized the neighbour list (CudaNeighbourList.cu), and every later sort
    // permutes RaOld/RbOld with the state. slot[k] is the setState index of entry k.
    std::vector<std::uint32_t> slot(N);
    SPH_CUDA(cudaMemcpyAsync(slot.data(), v_.slot, N * 4, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    std::vector<float4> ra(N), rb(N);
    for (std::size_t k = 0; k < N; ++k) {
        const std::size_t i = slot[k] & kSlotIndexMask;
        if (i >= N)
            throw Error("carried integrator state: a device entry names no particle of this engine");
        float a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
        for (int d = 0; d < D; ++d) {
            a[d] = float(c.dvdt[d][i]);
            b[d] = float(c.xsph[d][i]);
        }
        ra[k] = make_float4(a[0], a[1], a[2], float(c.drhodt[i]));
        rb[k] = make_float4(b[0], b[1], b[2], float(c.dedt[i]));
    }
    const float dtMin = float(c.stableDeltaT);
    unsigned dtBits = 0;
    std::memcpy(&dtBits, &dtMin, sizeof(unsigned));
    const int one = 1;
    SPH_CUDA(cudaMemcpyAsync(v_.RaOld, ra.data(), N * 16, cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(v_.RbOld, rb.data(), N * 16, cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(
        cudaMemcpyAsync(&v_.ctrl->dtMinBits, &dtBits, sizeof(unsigned), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(&v_.ctrl->ratesValid, &one, sizeof(int), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the host buffers go out of scope
}

template <int D> std::size_t CudaEngine<D>::fluidOutsideDomain() {
    if (n_ == 0 || !hasDomain<D>(s_.meta))
        return 0;
    DomainBounds b{};
    for (int k = 0; k < 3; ++k) {
        b.lo[k] = s_.meta.domainMin[k];
        b.hi[k] = s_.meta.domainMax[k];
    }
    unsigned count = 0;
    SPH_CUDA(cudaMemsetAsync(outsideCount_, 0, sizeof(unsigned), stream_));
    kCountOutsideDomain<D>
        <<<(n_ + kCountBlock - 1) / kCountBlock, kCountBlock, 0, stream_>>>(v_, b, outsideCount_);
    SPH_CUDA_LAUNCH("out-of-domain count");
    SPH_CUDA(cudaMemcpyAsync(&count, outsideCount_, sizeof(unsigned), cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    return count;
}

template CarriedState<2> CudaEngine<2>::exportCarried();
template CarriedState<3> CudaEngine<3>::exportCarried();
template void CudaEngine<2>::importCarried(const CarriedState<2>&);
template void CudaEngine<3>::importCarried(const CarriedState<3>&);
template std::size_t CudaEngine<2>::fluidOutsideDomain();
template std::size_t CudaEngine<3>::fluidOutsideDomain();

} // namespace sph::cuda
