// mDBC on the CUDA engine (English et al. 2022; the physics is libsph/physics/Mdbc.hpp, shared with the CPU
// engine): the ghost nodes of the boundary particles, uploaded at setState, and the kernel that sets every
// boundary particle's density from the fluid around its ghost before each rate evaluation.
#include "engines/cuda/CellTraversal.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "physics/Mdbc.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace sph::cuda {

namespace {
constexpr int kMdbcBlock = 128;

// One thread per boundary particle. Fluid neighbours of the ghost are visited in cell-sorted order (the same
// order as the candidates of a particle at the ghost), so the sums, and the density, are deterministic. The
// boundary entries written here (A.w, B.w) are read by no other thread of this kernel: only fluid j are
// summed.
template <int D> __global__ void kMdbcDensity(DeviceView<D> v, const float4* ghost) {
    if (halted(v.ctrl))
        return;
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n)
        return;
    const std::uint32_t s = v.slot[i];
    if (!(s & kBoundaryBit) || (s & kHaloBit)) // -parallel: a halo copy's density is set by its owner
        return;
    const float4 g4 = ghost[s & kSlotIndexMask];
    const Vec<D, float> xg = xyz<D>(g4);
    const float4 a = v.A[i];
    GhostMoments<D, float> acc{};
    forEachCandidate<D>(v, xg, [&](std::uint32_t j) {
        if (__ldg(&v.slot[j]) & kBoundaryBit)
            return;
        const float4 aj = __ldg(&v.A[j]);
        accumulateGhostMoments<D, float>(v.prm.kernel, xg, xyz<D>(aj), v.massFluid, v.prm.eos.rho0 + aj.w,
                                         acc);
    });
    const float rho = mdbcBoundaryDensity<D, float>(acc, xg, xyz<D>(a), v.prm.mdbc);
    const float drho = rho - v.prm.eos.rho0; // the rows carry rho - rho0; exact (Sterbenz)
    v.A[i].w = drho;
    v.B[i].w = pressureOverRho2OfDeviation(v.prm.eos, drho);
}
} // namespace

template <int D> void CudaEngine<D>::freeGhosts() {
    if (!v_.ghost)
        return;
    const auto it = std::find(allocations_.begin(), allocations_.end(), (void*)v_.ghost);
    if (it != allocations_.end()) { // always, unless release() has freed it already (then v_.ghost is null)
        cudaFree(v_.ghost);
        allocations_.erase(it);
    }
    deviceBytes_ -= ghostCapacity_ * sizeof(float4);
    v_.ghost = nullptr;
    ghostCapacity_ = 0;
}

template <int D> void CudaEngine<D>::uploadGhosts(const ParticleSet<D>& ps) {
    if (s_.params.boundary != BoundaryType::mdbc || ps.size() == 0) {
        freeGhosts();
        return;
    }
    if (!s_.ghosts)
        throw Error("mdbc boundaries: the engine was given no ghost nodes");
    std::vector<float4> g(ps.size(), make_float4(0, 0, 0, 0));
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.kind[i] != ParticleKind::boundary)
            continue;
        const Vec<D, double>* p = s_.ghosts->find(ps.id[i]);
        if (!p)
            throw Error(fmt::format(fmt::runtime("mdbc boundaries: boundary particle {} has no ghost node"),
                                    ps.id[i]));
        float x[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k)
            x[k] = float((*p)[k]);
        g[i] = make_float4(x[0], x[1], x[2], 1.f);
    }
    // -parallel calls setState at every migration: the buffer is kept while it has room (release() frees it
    // with the other allocations and clears ghostCapacity_)
    if (!v_.ghost || g.size() > ghostCapacity_) {
        freeGhosts();
        void* d = nullptr;
        SPH_CUDA(cudaMalloc(&d, g.size() * sizeof(float4)));
        allocations_.push_back(d);
        deviceBytes_ += g.size() * sizeof(float4);
        v_.ghost = static_cast<float4*>(d);
        ghostCapacity_ = g.size();
    }
    // in stream order, after any kernel that still reads the buffer; g lives until the copy is done
    SPH_CUDA(cudaMemcpyAsync(v_.ghost, g.data(), g.size() * sizeof(float4), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
}

template <int D> void CudaEngine<D>::enqueueMdbc() {
    if (!v_.ghost || n_ == 0)
        return;
    kMdbcDensity<D><<<(n_ + kMdbcBlock - 1) / kMdbcBlock, kMdbcBlock, 0, stream_>>>(v_, v_.ghost);
}

template void CudaEngine<2>::uploadGhosts(const ParticleSet<2>&);
template void CudaEngine<3>::uploadGhosts(const ParticleSet<3>&);
template void CudaEngine<2>::freeGhosts();
template void CudaEngine<3>::freeGhosts();
template void CudaEngine<2>::enqueueMdbc();
template void CudaEngine<3>::enqueueMdbc();

} // namespace sph::cuda
