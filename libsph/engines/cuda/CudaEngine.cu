#include "core/FloatSplit.hpp"
#include "engines/cuda/CellSortKernels.cuh"
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/CudaEngineFactory.hpp"
#include "engines/cuda/FusedLeapfrogKernels.cuh"
#include "engines/cuda/StateUnpack.cuh"
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fmt/format.h>

namespace sph::cuda {

namespace {
constexpr int kBlock = 128;
// At least one block: a rank of -parallel may hold no particle, and a grid of zero blocks is an error (every
// kernel checks its index against n).
int blocks(long long n) {
    return std::max(1, int((n + kBlock - 1) / kBlock));
}

template <int D> SphParams<D, float> toFloat(const SphParams<D, double>& p) {
    SphParams<D, float> f;
    f.kernel = {p.kernel.type, float(p.kernel.h), float(p.kernel.invH2), float(p.kernel.sigma),
                float(p.kernel.radius)};
    f.eos = {float(p.eos.rho0), float(p.eos.B), float(p.eos.gamma), float(p.eos.c0)};
    f.alpha = float(p.alpha);
    f.beta = float(p.beta);
    f.eta2 = float(p.eta2);
    f.xsphEps = float(p.xsphEps);
    f.lj = {float(p.lj.D), p.lj.p1, p.lj.p2, float(p.lj.r0)};
    for (int k = 0; k < D; ++k)
        f.g[k] = float(p.g[k]);
    f.densityDiffusion = p.densityDiffusion;
    f.delta = float(p.delta);
    f.viscosity = p.viscosity;
    f.nu0 = float(p.nu0);
    f.boundary = p.boundary;
    // mDBC's floor and switch limits as the case sets them (until session 14 the float defaults were kept, so
    // the GPU ignored boundaryForce.determinantLimit / kernelSumLimit and floored at 1000 kg/m^3, not rho0)
    f.mdbc = {float(p.mdbc.rho0), float(p.mdbc.determinantLimit), float(p.mdbc.kernelSumLimit)};
    return f;
}
} // namespace

template <int D> CudaEngine<D>::CudaEngine(const EngineSettings<D>& s) : s_(s) {
    SPH_CUDA(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
    SPH_CUDA(cudaMallocHost(&hostCtrl_, sizeof(Control)));
    v_.prm = toFloat(s.params);
    const double reach = std::max(s.params.kernel.radius, s.params.lj.r0);
    const double skin = s.verletSkin * reach;
    // Cells (reach + skin) / R wide with a stencil of R cells each way: pairs within reach now were within
    // reach + skin at the last sort. R = 3: fewer candidates per particle than R = 2 (-13 % in 2D, -19 % in
    // 3D; measured +20 % and +10 % in speed, bench/NOTES.md v6), affordable since the cell table is one array
    // (v8). SPHFOAM_CELLS_PER_REACH=1 or 2 selects larger cells (less cell-table memory). Split in two along
    // x (v20, SPHFOAM_CELL_SPLIT_X=1 or 2), the rows are clipped to the reach at half-cell steps: ~10 % fewer
    // candidates in 3D, for twice the cells at 2 B each (DeviceView.cuh). Default: split in 3D, measured
    // +12.4 % and +12.8 % particle-steps/s there (H200, bench/NOTES.md v20); not in 2D, where it measured
    // -1.9 % and -2.0 % and the unsplit 16-bit table saves 15 B per particle.
    v_.cellsPerReach = 3;
    if (const char* env = std::getenv("SPHFOAM_CELLS_PER_REACH"))
        v_.cellsPerReach = std::clamp(std::atoi(env), 1, 3);
    v_.splitX = D == 3 ? 2 : 1;
    if (const char* env = std::getenv("SPHFOAM_CELL_SPLIT_X"))
        v_.splitX = std::clamp(std::atoi(env), 1, 2);
    // SPHFOAM_FULL_STENCIL=1: every cell of the stencil, for the A/B test of the row clipping (same sums).
    const char* full = std::getenv("SPHFOAM_FULL_STENCIL");
    v_.clipRows = full && std::atoi(full) == 1 ? 0 : 1;
    v_.grid = makeCellGrid<D, float>(s.meta.domainMin.data(), s.meta.domainMax.data(),
                                     (reach + skin) / v_.cellsPerReach * (1 + 1e-5), // float-rounding margin
                                     kMaxCells, v_.splitX);
    numCells_ = int(v_.grid.numCells());
    v_.step = {s.adjustTimeStep ? 1 : 0,
               float(s.maxCo),
               float(s.deltaT),
               float(std::min(s.maxDeltaT, 1e30)),
               float(s.minDeltaT),
               float(s.rhoMinFactor * s.params.eos.rho0),
               float(s.rhoMaxFactor * s.params.eos.rho0),
               float(0.5 * skin),
               s.integrator == IntegratorType::symplectic ? 1 : 0};
}

template <int D> CudaEngine<D>::~CudaEngine() {
    release();
    if (candidatesDown_)
        cudaEventDestroy(candidatesDown_);
    if (hostCtrl_)
        cudaFreeHost(hostCtrl_);
    if (stream_)
        cudaStreamDestroy(stream_);
}

template <int D> void CudaEngine<D>::setState(const ParticleSet<D>& ps, const TimeState& ts) {
    if (ps.size() >= (1u << 30))
        throw Error("the CUDA engine holds at most 2^30 particles");
    host_ = ps;
    // -parallel writes from the gathered host state and never captures; a copy of every particle per
    // migration is not free (the capture makes its own if ever asked: CudaStateCapture.cu).
    captureTemplate_ = halo_ ? nullptr : std::make_shared<const ParticleSet<D>>(ps);
    v_.massFluid = v_.massBoundary = 0;
    // One mass per particle kind (as DualSPHysics): saves a load per neighbour.
    for (std::size_t i = 0; i < ps.size(); ++i) {
        float& m = ps.kind[i] == ParticleKind::fluid ? v_.massFluid : v_.massBoundary;
        if (m == 0)
            m = float(ps.m[i]);
        else if (std::abs(m - ps.m[i]) > 1e-6 * std::abs(ps.m[i]))
            throw Error("the CUDA engine needs one mass per particle kind; particle " +
                        std::to_string(ps.id[i]) + " differs");
    }
    nOwned_ = int(ps.size());
    // -parallel: room for the halo copies too (a refresh that brings more grows the arrays)
    // SPHFOAM_HALO_ROOM=0: no room (the first refresh grows the arrays; for the tests of that path).
    const char* roomEnv = std::getenv("SPHFOAM_HALO_ROOM");
    const bool noRoom = roomEnv && std::atoi(roomEnv) == 0;
    const long long room =
        halo_ && !noRoom ? (long long)ps.size() * 5 / 4 + 4096 : std::max<long long>(1, (long long)ps.size());
    // -parallel calls setState at every migration: the arrays are kept while they have room (a cudaFree,
    // cudaMalloc and cudaMallocHost of every buffer cost ~0.1 s a migration at a million particles).
    if (halo_ && ps.size() <= std::size_t(capacity_) && !allocations_.empty())
        reuseAllocation(int(ps.size()));
    else
        allocate(int(ps.size()), int(std::min<long long>(room, (1ll << 30) - 1)));
    inSetStateOrder_ = true;
    fullRefreshDue_ = true;
    uploadGhosts(ps);
    const long long nSet = (long long)ps.size();
    const double rho0 = v_.prm.eos.rho0; // the device's float rho0, so that rho = rho0 + drho means one thing
#pragma omp parallel for schedule(static) // each i its own rows (every migration of a -parallel GPU rank)
    for (long long i = 0; i < nSet; ++i) {
        const float drho = float(ps.rho[i] - rho0); // the rows carry rho - rho0 (Kinematics, Integrators.hpp)
        float p = pressureOverRho2OfDeviation(v_.prm.eos, drho);
        float x[3] = {0, 0, 0}, u[3] = {0, 0, 0}, lo[3] = {0, 0, 0};
        for (int k = 0; k < D; ++k) {
            const FloatSplit split = splitToFloat(ps.x[k][i]); // lo: what the float cannot hold
            x[k] = split.hi;
            lo[k] = split.lo;
            u[k] = float(ps.v[k][i]);
        }
        if (pinLo_) {
            if constexpr (D == 3)
                pinLo_[i] = make_float4(lo[0], lo[1], lo[2], 0.f);
            else
                pinLo_[i] = make_float2(lo[0], lo[1]);
        }
        pinA_[i] = make_float4(x[0], x[1], x[2], drho);
        pinB_[i] = make_float4(u[0], u[1], u[2], p);
        pinE_[i] = float(ps.e[i]);
        pinSlot_[i] = std::uint32_t(i) | (ps.kind[i] == ParticleKind::boundary ? kBoundaryBit : 0u);
    }
    const std::size_t N = ps.size();
    SPH_CUDA(cudaMemcpyAsync(v_.A, pinA_, N * 16, cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(v_.B, pinB_, N * 16, cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(v_.e, pinE_, N * 4, cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaMemcpyAsync(v_.slot, pinSlot_, N * 4, cudaMemcpyHostToDevice, stream_));
    if (v_.xlo)
        SPH_CUDA(cudaMemcpyAsync(v_.xlo, pinLo_, N * sizeof(PosLo<D>), cudaMemcpyHostToDevice, stream_));
    Control c{};
    c.t = ts.time;
    c.step = ts.step;
    c.needSort = 1;
    c.dtMinBits = 0x7f7fffffu; // FLT_MAX
    *hostCtrl_ = c;
    SPH_CUDA(cudaMemcpyAsync(v_.ctrl, hostCtrl_, sizeof(Control), cudaMemcpyHostToDevice, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    hostStep_ = ts.step;
    lastDt_ = ts.deltaT > 0 ? ts.deltaT : s_.deltaT;
    // Enough threads to keep every SM busy: one per particle for large cases, up to a warp per particle for
    // small.
    int dev = 0, sms = 132;
    SPH_CUDA(cudaGetDevice(&dev));
    SPH_CUDA(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, dev));
    // Lanes per particle in the force kernel: one thread per particle when the case fills the GPU; otherwise
    // groups of 4..32 lanes with hit compaction (measured: bench/NOTES.md). SPHFOAM_TPP overrides it.
    long long wanted = (long long)sms * 2048;
    threadsPerParticle_ = 1;
    if ((long long)n_ * 2 < wanted) {
        threadsPerParticle_ = D == 2 ? 4 : 8;
        while (threadsPerParticle_ < 32 && (long long)n_ * threadsPerParticle_ * 2 <= wanted)
            threadsPerParticle_ *= 2;
    }
    if (const char* env = std::getenv("SPHFOAM_TPP")) {
        int t = std::atoi(env);
        if (t == 1 || t == 4 || t == 8 || t == 16 || t == 32)
            threadsPerParticle_ = t;
    }
    setupNeighbourList(); // the one-thread force kernel of the serial engine (CudaNeighbourList.cu)
    fusedLeapfrog_ = s_.integrator == IntegratorType::leapfrog && !halo_ && fusedLeapfrogWanted(D);
    if (!halo_)
        buildGraph(); // -parallel steps are launched one by one (advanceDecomposed)
}

// The leapfrog corrector fused with the next drift (FusedLeapfrogKernels.cuh, bench/NOTES.md v18) in 2D, the
// separate kernels in 3D, unless SPHFOAM_FUSED_LEAPFROG=0|1 overrides it. Measured on an H100 (session 19,
// bench/RESULTS.md): +12 % at 1.29M and +15 % at 5.14M particles in 2D, where the integrator's bytes weigh
// against a light force kernel; -3 % at 1.44M and 3.30M in 3D, where the fused kernel's extra registers cost
// more than the bytes it saves. Serial engine only (-parallel launches its kernels one by one). Read at each
// setState.
bool fusedLeapfrogWanted(int dimension) {
    const char* env = std::getenv("SPHFOAM_FUSED_LEAPFROG");
    if (env && (std::strcmp(env, "0") == 0 || std::strcmp(env, "1") == 0))
        return env[0] == '1';
    return dimension == 2;
}

template <int D> void CudaEngine<D>::enqueueStep() {
    if (s_.integrator !=
        IntegratorType::leapfrog) { // predictorCorrector or symplectic (kPredictPC/kCorrectPC)
        enqueueMdbc();              // mDBC: the boundary densities before every evaluation of the rates
        enqueueForce(v_.Ra, v_.Rb, 1, 0);
        kComputeDt<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step);
        kPredictPC<D><<<blocks(n_), kBlock, 0, stream_>>>(v_);
        enqueueMdbc();
        enqueueForce(v_.Ra, v_.Rb, 0, 0);
        kCorrectPC<D><<<blocks(n_), kBlock, 0, stream_>>>(v_);
        kSkinCheck<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step.skinHalf);
    } else {
        enqueueMdbc();
        enqueueForce(v_.RaOld, v_.RbOld, 1, 1); // only on the first step
        kComputeDt<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step);
        kDriftLeapfrog<D><<<blocks(n_), kBlock, 0, stream_>>>(v_);
        enqueueMdbc();
        enqueueForce(v_.Ra, v_.Rb, 1, 0); // its dt limit serves the next step
        if (fusedLeapfrog_) { // the skin rule and the next step's start, then this corrector and that drift
            kPlanNextStep<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step);
            kCorrectDriftLeapfrog<D><<<blocks(n_), kBlock, 0, stream_>>>(v_);
        } else {
            kCorrectLeapfrog<D><<<blocks(n_), kBlock, 0, stream_>>>(v_);
            kSkinCheck<<<1, 1, 0, stream_>>>(v_.ctrl, v_.step.skinHalf);
        }
    }
    SPH_CUDA_LAUNCH("step kernels");
}

template <int D> void CudaEngine<D>::buildGraph() {
    cudaGraph_t graph;
    SPH_CUDA(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal));
    enqueueSort();
    for (int k = 0; k < stepsPerGraph_; ++k)
        enqueueStep();
    SPH_CUDA(cudaStreamEndCapture(stream_, &graph));
    SPH_CUDA(cudaGraphInstantiate(&graph_, graph, 0));
    SPH_CUDA(cudaGraphDestroy(graph));
}

__global__ void kBeginAdvance(Control* c, double tTarget, int maxSteps, double tStop) {
    c->tTarget = tTarget;
    c->tStop = tStop;
    c->maxSteps = maxSteps;
    c->stepsThisCall = 0;
    c->done = 0;
}

template <int D> Control CudaEngine<D>::readControl() {
    SPH_CUDA(cudaMemcpyAsync(hostCtrl_, v_.ctrl, sizeof(Control), cudaMemcpyDeviceToHost, stream_));
    SPH_CUDA(cudaStreamSynchronize(stream_));
    Control c = *hostCtrl_;
    if (c.fault &&
        c.predrifted) { // the fused leapfrog had begun the next step: the fault is the step before's
        c.step -= 1;
        c.stepsThisCall -= 1;
        c.t = c.tPrev;
        c.dtMinBits = c.dtMinBitsPrev;
    }
    return c;
}

template <int D> AdvanceResult CudaEngine<D>::advance(double tTarget, long maxSteps, double tStop) {
    if (halo_)
        return advanceDecomposed(tTarget, maxSteps, tStop);
    AdvanceResult res;
    int limit = int(std::min<long>(maxSteps, 1 << 30));
    kBeginAdvance<<<1, 1, 0, stream_>>>(v_.ctrl, tTarget, limit, tStop);
    SPH_CUDA_LAUNCH("begin advance");
    Control c = readControl();
    long long startStep = c.step;
    while (!c.done && !c.fault) {
        // Launch about as many graphs as the remaining time needs at the last step size, then check once.
        double est = lastDt_ > 0 ? (std::min(tTarget, tStop) - c.t) / lastDt_ : 1.0;
        long want = std::clamp<long>(long(est * 1.05) + 1, 1, limit - c.stepsThisCall + 1);
        int launches = int(std::clamp<long>((want + stepsPerGraph_ - 1) / stepsPerGraph_, 1, 400));
        for (int k = 0; k < launches; ++k)
            SPH_CUDA(cudaGraphLaunch(graph_, stream_));
        c = readControl();
        hostStep_ = c.step;
        if (c.stepsThisCall > 0)
            lastDt_ = std::max(1e-30, double(c.dt));
    }
    res.steps = long(c.step - startStep);
    res.time = c.t;
    faultResult(c, res);
    return res;
}

template <int D> void CudaEngine<D>::faultResult(const Control& c, AdvanceResult& res) const {
    if (c.fault) {
        res.fault = true;
        std::size_t slot = std::size_t(c.faultSlot);
        const char* what = c.fault == kFaultNonFinite ? "non-finite value"
                           : c.fault == kFaultDensity ? "density out of band"
                                                      : "time step below the floor";
        if (c.fault == kFaultCellOverflow)
            res.faultMessage = fmt::format(
                fmt::runtime(
                    "{:.0f} particles in one tile of {} cells of the cell sort, more than its 16-bit "
                    "table holds (65535): particles have piled up, which a stable run never does"),
                c.faultValue, kCellTile);
        else if (c.fault == kFaultDeltaT)
            res.faultMessage =
                fmt::format(fmt::runtime("{}: {:.3g} s < {:.3g} s"), what, c.faultValue, s_.minDeltaT);
        else
            res.faultMessage =
                fmt::format(fmt::runtime("{} at particle id {} (rho = {:.6g} kg/m^3, band [{:.6g}, {:.6g}])"),
                            what, host_.id[slot], c.faultValue, v_.step.rhoMin, v_.step.rhoMax);
    }
}

template class CudaEngine<2>;
template class CudaEngine<3>;

} // namespace sph::cuda
