// The halo refresh of the CUDA engine as one rank of sphFoam -parallel (CudaEngineDecomposed.cu has the
// step loop): the full refresh (a new halo list, the halo behind the owned entries, a sort by cell) and,
// between two full refreshes, the refresh of the same halo particles' values; growing the arrays.

#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/HaloRefreshKernels.cuh"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cub/device/device_select.cuh>
#include <fmt/format.h>
#include <limits>

namespace sph::cuda {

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
    std::vector<PosLo<D>> lo(v_.xlo ? No : 0);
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
    if (v_.xlo)
        down(lo.data(), v_.xlo, No * sizeof(PosLo<D>));
    down(extra0.data(), x0, No * 16);
    down(extra1.data(), x1, No * 16);
    SPH_CUDA(cudaStreamSynchronize(stream_));
    const long long room = (long long)entries * 5 / 4 + 4096;
    allocate(nOwned_, int(std::min<long long>(room, (1ll << 30) - 1)));
    uploadGhosts(host_); // mDBC: allocate() freed them (indexed by setState order, as host_)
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
    if (v_.xlo && !lo.empty())
        up(v_.xlo, lo.data(), No * sizeof(PosLo<D>));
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
    hs_.ownedPos = (std::uint32_t*)alloc(N * 4);
    hs_.haloPos = (std::uint32_t*)alloc(N * 4);
    hs_.edge = (std::uint8_t*)alloc(N);
    hs_.haloAxis = (double*)alloc(N * 8);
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
        kAxisExtent<<<rankBlocks(No), kRankBlock, 0, stream_>>>(No, v_.A, axis, hs_.extent);
        SPH_CUDA_LAUNCH("halo: owned extent");
        unsigned got[2];
        SPH_CUDA(cudaMemcpyAsync(got, hs_.extent, sizeof got, cudaMemcpyDeviceToHost, stream_));
        SPH_CUDA(cudaStreamSynchronize(stream_));
        lo = fromOrderedBits(got[0]);
        hi = fromOrderedBits(got[1]);
    }
    // Two skins, not one: the skin rule (kSkinCheck) estimates the next step's motion from this step's, which
    // a fast-growing step size can beat; the cell list shares that exposure with the serial engine, the halo
    // takes a margin to spare (copies only). The bands are those of the owned extent at this sort.
    const std::vector<HaloBand> bands = halo_->bands(lo, hi, 4.0 * v_.step.skinHalf); // collective
    if (bands.size() > std::size_t(kMaxHaloBands))
        throw Error(fmt::format(fmt::runtime("the CUDA engine runs on at most {} ranks with -parallel"),
                                kMaxHaloBands + 1));
    unsigned count = 0;
    if (No > 0 && !bands.empty()) {
        SPH_CUDA(cudaMemcpyAsync(hs_.bands, bands.data(), bands.size() * sizeof(HaloBand),
                                 cudaMemcpyHostToDevice, stream_));
        kFlagBands<<<rankBlocks(No), kRankBlock, 0, stream_>>>(No, v_.A, axis, hs_.bands, int(bands.size()),
                                                               hs_.index, hs_.flag);
        SPH_CUDA(cub::DeviceSelect::Flagged(hs_.temp, hs_.tempBytes, hs_.index, hs_.flag, hs_.selected,
                                            hs_.count, No, stream_));
        kGatherSelected<<<rankBlocks(No), kRankBlock, 0, stream_>>>(hs_.count, hs_.selected, v_.A, v_.B, v_.e,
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
    haloSent_.assign(pinSlot_, pinSlot_ + count);
    return candidatesFromPinned(count);
}

template <int D> ParticleSet<D> CudaEngine<D>::candidatesFromPinned(std::size_t count) {
    ParticleSet<D> c;
    c.resize(count);
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t i = haloSent_[j]; // setState index: masses, kinds and ids are the host's
        const float4 a = pinA_[j], b = pinB_[j];
        const float xa[3] = {a.x, a.y, a.z}, va[3] = {b.x, b.y, b.z};
        for (int d = 0; d < D; ++d) {
            c.x[d][j] = xa[d];
            c.v[d][j] = va[d];
        }
        c.rho[j] = double(v_.prm.eos.rho0) + double(a.w); // the rows carry rho - rho0
        c.e[j] = pinE_[j];
        c.m[j] = host_.m[i];
        c.kind[j] = host_.kind[i];
        c.id[j] = host_.id[i];
    }
    return c;
}

template <int D> void CudaEngine<D>::packHaloRows(const ParticleSet<D>& halo, std::size_t first) {
    for (std::size_t h = 0; h < halo.size(); ++h) {
        float x[3] = {0, 0, 0}, u[3] = {0, 0, 0};
        for (int d = 0; d < D; ++d) {
            x[d] = float(halo.x[d][h]);
            u[d] = float(halo.v[d][h]);
        }
        pinA_[first + h] = make_float4(x[0], x[1], x[2], float(halo.rho[h] - double(v_.prm.eos.rho0)));
        pinB_[first + h] = make_float4(u[0], u[1], u[2], 0.f);
        pinE_[first + h] = float(halo.e[h]);
    }
}

// Between two full refreshes: the current values of the halo candidates down (enqueued; the pinned buffers
// hold them once the stream has passed this point), exchangeAgain, the halo's up to its sorted entries.
// Collective.
template <int D> void CudaEngine<D>::refreshHaloValues() {
    enqueueHaloCandidatesDown();
    SPH_CUDA(cudaStreamSynchronize(stream_));
    enqueueHaloValuesUp(halo_->exchangeAgain(candidatesFromPinned(haloSent_.size()))); // collective
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the pinned buffers are written again by the next refresh
}

template <int D> void CudaEngine<D>::enqueueHaloCandidatesDown() {
    const std::size_t count = haloSent_.size();
    if (!count)
        return;
    kGatherSent<<<rankBlocks((long long)count), kRankBlock, 0, stream_>>>(
        int(count), hs_.selected, hs_.ownedPos, StateRows{v_.A, v_.B, v_.e}, StateRows{hs_.A, hs_.B, hs_.e});
    SPH_CUDA_LAUNCH("halo values: gather");
    SPH_CUDA(cudaMemcpyAsync(pinA_, hs_.A, count * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinB_, hs_.B, count * 16, cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaMemcpyAsync(pinE_, hs_.e, count * 4, cudaMemcpyDeviceToHost, stream_));
}

template <int D> void CudaEngine<D>::enqueueHaloValuesUp(const ParticleSet<D>& halo) {
    const std::size_t H = halo.size();
    if (H != haloSize_)
        throw Error(fmt::format(fmt::runtime("internal: the halo changed size between refreshes ({} to {})"),
                                haloSize_, H));
    packHaloRows(halo, 0); // P/rho^2: kScatterHalo
    if (H) {
        SPH_CUDA(cudaMemcpyAsync(hs_.A, pinA_, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(hs_.B, pinB_, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(hs_.e, pinE_, H * 4, cudaMemcpyHostToDevice, stream_));
        kScatterHalo<D><<<rankBlocks((long long)H), kRankBlock, 0, stream_>>>(v_, int(H), hs_.haloPos, hs_.A,
                                                                              hs_.B, hs_.e);
        SPH_CUDA_LAUNCH("halo values: scatter");
    }
}

// A full refresh: the owned entries back in setState order; the two-phase exchange; the halo uploaded behind
// them; every entry sorted by cell. Otherwise the values of the same halo. Collective.
template <int D> void CudaEngine<D>::refreshHalo() {
    if (!fullRefreshDue_ && v_.step.skinHalf > 0) { // no skin (verletSkin 0): a new halo every evaluation
        refreshHaloValues();
        return;
    }
    const std::size_t No = std::size_t(nOwned_);
    if (!hs_.index)
        allocateHaloScratch();
    if (!inSetStateOrder_ && n_ > 0) {
        // Rates are dead at a refresh (the evaluation that follows writes them): their buffer is the scratch.
        auto unsort4 = [&](float4* a) {
            auto* tmp = v_.Ra;
            kToSetStateOrder<float4><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(n_, v_.slot, a, tmp);
            SPH_CUDA(cudaMemcpyAsync(a, tmp, No * 16, cudaMemcpyDeviceToDevice, stream_));
        };
        auto unsort1 = [&](std::uint32_t* a) {
            auto* tmp = (std::uint32_t*)v_.Ra;
            kToSetStateOrder<std::uint32_t><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(n_, v_.slot, a, tmp);
            SPH_CUDA(cudaMemcpyAsync(a, tmp, No * 4, cudaMemcpyDeviceToDevice, stream_));
        };
        unsort4(v_.A);
        unsort4(v_.B);
        if (v_.xlo) {
            auto* tmp = (PosLo<D>*)v_.Ra;
            kToSetStateOrder<PosLo<D>><<<rankBlocks(n_), kRankBlock, 0, stream_>>>(n_, v_.slot, v_.xlo, tmp);
            SPH_CUDA(cudaMemcpyAsync(v_.xlo, tmp, No * sizeof(PosLo<D>), cudaMemcpyDeviceToDevice, stream_));
        }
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
        pinSlot_[k] = std::uint32_t(k) | kHaloBit | (boundary ? kBoundaryBit : 0u);
    }
    packHaloRows(halo, No); // P/rho^2: kHaloPressure
    if (H) {
        SPH_CUDA(cudaMemcpyAsync(v_.A + No, pinA_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.B + No, pinB_ + No, H * 16, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.e + No, pinE_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
        SPH_CUDA(cudaMemcpyAsync(v_.slot + No, pinSlot_ + No, H * 4, cudaMemcpyHostToDevice, stream_));
    }
    n_ = v_.n = int(total);
    haloSize_ = H;
    if (!haloSent_.empty()) // for refreshHaloValues (ensureCapacity may have made hs_ anew)
        SPH_CUDA(cudaMemcpyAsync(hs_.selected, haloSent_.data(), haloSent_.size() * 4, cudaMemcpyHostToDevice,
                                 stream_));
    if (H)
        kHaloPressure<D><<<rankBlocks((long long)H), kRankBlock, 0, stream_>>>(v_, int(No));
    kRequestSort<<<1, 1, 0, stream_>>>(v_.ctrl);
    SPH_CUDA_LAUNCH("halo refresh");
    inSetStateOrder_ = false; // the sort reorders every entry
    enqueueSort();
    kEntryPositions<<<rankBlocks(n_), kRankBlock, 0, stream_>>>(n_, nOwned_, v_.slot, hs_.ownedPos,
                                                                hs_.haloPos);
    SPH_CUDA_LAUNCH("halo refresh: sorted positions");
    if (haloOverlap_)
        enqueueEdgeMarks(halo); // which entries the interior force pass computes until the next full refresh
    SPH_CUDA(cudaStreamSynchronize(stream_)); // the pinned buffers and haloSent_ are written again later
    fullRefreshDue_ = false;
}

template void CudaEngine<2>::ensureCapacity(int);
template void CudaEngine<2>::allocateHaloScratch();
template ParticleSet<2> CudaEngine<2>::haloCandidates();
template ParticleSet<2> CudaEngine<2>::candidatesFromPinned(std::size_t);
template void CudaEngine<2>::packHaloRows(const ParticleSet<2>&, std::size_t);
template void CudaEngine<2>::refreshHaloValues();
template void CudaEngine<2>::enqueueHaloCandidatesDown();
template void CudaEngine<2>::enqueueHaloValuesUp(const ParticleSet<2>&);
template void CudaEngine<2>::refreshHalo();
template void CudaEngine<3>::ensureCapacity(int);
template void CudaEngine<3>::allocateHaloScratch();
template ParticleSet<3> CudaEngine<3>::haloCandidates();
template ParticleSet<3> CudaEngine<3>::candidatesFromPinned(std::size_t);
template void CudaEngine<3>::packHaloRows(const ParticleSet<3>&, std::size_t);
template void CudaEngine<3>::refreshHaloValues();
template void CudaEngine<3>::enqueueHaloCandidatesDown();
template void CudaEngine<3>::enqueueHaloValuesUp(const ParticleSet<3>&);
template void CudaEngine<3>::refreshHalo();

} // namespace sph::cuda
