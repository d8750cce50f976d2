#pragma once
// The CUDA engine's per-step kernels: thin loops that call the shared SPH_HD physics (FluidPair,
// BoundaryForce, Integrators). Every kernel returns at once when the device-side Control says the advance is
// done or faulted, so a captured graph of many steps needs no host decision between steps.
#include "core/CompensatedSum.hpp"
#include "engines/cuda/CellTraversal.cuh"
#include "engines/cuda/DeviceView.cuh"
#include "engines/cuda/ForceVariants.cuh"
#include "physics/Integrators.hpp"
#include "physics/NeighbourContribution.hpp"
#include <cfloat>

namespace sph::cuda {

template <int D> __device__ __forceinline__ ParticleRates<D, float> loadRates(float4 a, float4 b) {
    ParticleRates<D, float> r;
    r.dvdt = xyz<D>(a);
    r.drhodt = a.w;
    r.xsph = xyz<D>(b);
    r.dedt = b.w;
    r.maxMu = 0.f;
    return r;
}

// Sums a particle's rates over the TPP threads of its group (a power of two within one warp).
template <int TPP, int D> __device__ __forceinline__ void groupReduce(ParticleRates<D, float>& r) {
    for (int off = TPP / 2; off > 0; off >>= 1) {
        for (int k = 0; k < D; ++k) {
            r.dvdt[k] += __shfl_xor_sync(0xffffffffu, r.dvdt[k], off);
            r.xsph[k] += __shfl_xor_sync(0xffffffffu, r.xsph[k], off);
        }
        r.drhodt += __shfl_xor_sync(0xffffffffu, r.drhodt, off);
        r.dedt += __shfl_xor_sync(0xffffffffu, r.dedt, off);
        r.maxMu = fmaxf(r.maxMu, __shfl_xor_sync(0xffffffffu, r.maxMu, off));
    }
}

// Whether entry i is computed by this launch: every entry, or with the halo overlap (-parallel) only the
// interior (pass 0) or only the edge (pass 1) entries. An entry outside the pass is treated as a halo copy.
template <int D> __device__ __forceinline__ bool inForcePass(const DeviceView<D>& v, int i) {
    return v.forcePass < 0 || int(v.edge[i]) == v.forcePass;
}

// One thread per particle, for cases large enough to fill the GPU. Measured faster there than the lane groups
// below (bench/NOTES.md, v3): the divergent pair branch costs less than the groups' ballots and queue
// traffic (a per-thread hit queue in local memory, v11, was slower still). MinBlocks > 1 caps the registers
// so that MinBlocks blocks of 128 threads fit on an SM (occupancy against spills; bench/NOTES.md, v6 and
// v12). Scheme (ForceVariants.cuh) fixes the options of a common scheme at compile time.
template <int D, int MinBlocks = 1, class Scheme = AnyScheme>
__global__ void __launch_bounds__(128, MinBlocks)
    kForceThread(DeviceView<D> v, float4* Ra, float4* Rb, int reduceDt, int onlyIfRatesInvalid) {
    const Control* ctrl = v.ctrl;
    if (halted(ctrl) || (onlyIfRatesInvalid && ctrl->ratesValid))
        return;
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    float dtLocal = FLT_MAX;
    const std::uint32_t iSlot = i < v.n && inForcePass(v, i) ? v.slot[i] : kHaloBit;
    const bool iBoundary = iSlot & kBoundaryBit;
    const auto& prm = v.prm;
    // DBC: boundary particles get their density rate as well (only that; they set no stable-step limit).
    // Halo copies get none: their owner integrates them.
    if (!(iSlot & kHaloBit) && (!iBoundary || Scheme::boundary(prm) == BoundaryType::dynamic)) {
        const float4 a = v.A[i], b = v.B[i];
        const FluidState<D, float> si = fluidStateFromRow<D, float>(prm, xyz<D>(a), xyz<D>(b), a.w, b.w,
                                                                    iBoundary ? v.massBoundary : v.massFluid);
        ParticleRates<D, float> r = ParticleRates<D, float>::zero();
        const float reach2 = fmaxf(prm.kernel.radius * prm.kernel.radius, prm.lj.r0 * prm.lj.r0);
        forEachForceCandidate<D>(v, i, si.x, [&](std::uint32_t j) {
            const float4 aj = __ldg(&v.A[j]);
            if (norm2(si.x - xyz<D>(aj)) < reach2) {
                const float4 bj = __ldg(&v.B[j]);
                const bool boundary = __ldg(&v.slot[j]) & kBoundaryBit;
                const FluidState<D, float> sj = fluidStateFromRow<D, float>(
                    prm, xyz<D>(aj), xyz<D>(bj), aj.w, bj.w, boundary ? v.massBoundary : v.massFluid);
                if (iBoundary)
                    accumulateBoundaryDensity<D, float, Scheme>(prm, si, sj, boundary, r);
                else
                    accumulateNeighbour<D, float, Scheme>(prm, si, sj, boundary, r);
            }
        });
        if (!iBoundary)
            finishRates(prm, r);
        Ra[i] = pack<D>(r.dvdt, r.drhodt);
        Rb[i] = pack<D>(r.xsph, r.dedt);
        if (!iBoundary)
            dtLocal = particleStableDt(prm, si.c, r.dvdt, r.maxMu);
    }
    if (!reduceDt)
        return;
    for (int off = 16; off > 0; off >>= 1)
        dtLocal = fminf(dtLocal, __shfl_xor_sync(0xffffffffu, dtLocal, off));
    if ((threadIdx.x & 31) == 0)
        atomicMin(&v.ctrl->dtMinBits, __float_as_uint(dtLocal));
}

// Rates of every fluid particle, computed by a group of TPP lanes (4..32, within one warp) per particle.
// The lanes test consecutive candidates together (coalesced loads), and the hits are compacted through a
// small shared-memory queue so that the pair physics always runs with the whole group busy: without it the
// ~10 % (3D) to ~25 % (2D) of candidates that are neighbours would make every lane wait for the pair branch
// of any other lane. With reduceDt the smallest stable step goes to ctrl->dtMinBits.
constexpr int kForceBlock = 128;

template <int D, int TPP>
__global__ void __launch_bounds__(kForceBlock)
    kForce(DeviceView<D> v, float4* Ra, float4* Rb, int reduceDt, int onlyIfRatesInvalid) {
    static_assert(TPP >= 2 && TPP <= 32 && (TPP & (TPP - 1)) == 0, "TPP: a power of two in [2, 32]");
    const Control* ctrl = v.ctrl;
    if (halted(ctrl) || (onlyIfRatesInvalid && ctrl->ratesValid))
        return;
    __shared__ std::uint32_t queue[kForceBlock * 2];
    const int t = blockIdx.x * blockDim.x + threadIdx.x;
    const int i = t / TPP, lane = threadIdx.x % TPP;
    const int warpLane = threadIdx.x & 31, groupBase = warpLane & ~(TPP - 1);
    const unsigned groupMask = (TPP == 32 ? 0xffffffffu : ((1u << TPP) - 1u)) << groupBase;
    std::uint32_t* q = queue + 2 * (threadIdx.x - lane); // 2*TPP entries per group
    const auto& prm = v.prm;
    const std::uint32_t iSlot = i < v.n && inForcePass(v, i) ? v.slot[i] : kHaloBit;
    const bool iBoundary = iSlot & kBoundaryBit;
    // uniform within a group; DBC boundary particles get their density rate as well, halo copies none
    const bool active = !(iSlot & kHaloBit) && (!iBoundary || prm.boundary == BoundaryType::dynamic);
    ParticleRates<D, float> r = ParticleRates<D, float>::zero();
    FluidState<D, float> si;
    if (active) {
        const float4 a = v.A[i], b = v.B[i];
        si = fluidStateFromRow<D, float>(prm, xyz<D>(a), xyz<D>(b), a.w, b.w,
                                         iBoundary ? v.massBoundary : v.massFluid);
        const float reach2 = fmaxf(prm.kernel.radius * prm.kernel.radius, prm.lj.r0 * prm.lj.r0);
        auto pair = [&](std::uint32_t j) {
            const float4 aj = v.A[j], bj = v.B[j];
            const bool boundary = v.slot[j] & kBoundaryBit;
            const FluidState<D, float> sj = fluidStateFromRow<D, float>(
                prm, xyz<D>(aj), xyz<D>(bj), aj.w, bj.w, boundary ? v.massBoundary : v.massFluid);
            if (iBoundary)
                accumulateBoundaryDensity(prm, si, sj, boundary, r);
            else
                accumulateNeighbour(prm, si, sj, boundary, r);
        };
        int count = 0; // queued hits, uniform within the group
        forEachCellRow<D>(v, si.x, [&](std::uint32_t b, std::uint32_t e) {
            for (std::uint32_t base = b; base < e; base += TPP) {
                const std::uint32_t j = base + lane;
                bool hit = false;
                if (j < e)
                    hit = norm2(si.x - xyz<D>(__ldg(&v.A[j]))) < reach2;
                const unsigned m = __ballot_sync(groupMask, hit) >> groupBase;
                if (hit)
                    q[count + __popc(m & ((1u << lane) - 1u))] = j;
                count += __popc(m);
                __syncwarp(groupMask);
                if (count >= TPP) { // a full round of pairs, one per lane
                    pair(q[lane]);
                    count -= TPP;
                    std::uint32_t rest = lane < count ? q[TPP + lane] : 0u;
                    __syncwarp(groupMask);
                    if (lane < count)
                        q[lane] = rest;
                    __syncwarp(groupMask);
                }
            }
        });
        if (lane < count)
            pair(q[lane]);
        for (int off = TPP / 2; off > 0; off >>= 1) {
            for (int k = 0; k < D; ++k) {
                r.dvdt[k] += __shfl_xor_sync(groupMask, r.dvdt[k], off, TPP);
                r.xsph[k] += __shfl_xor_sync(groupMask, r.xsph[k], off, TPP);
            }
            r.drhodt += __shfl_xor_sync(groupMask, r.drhodt, off, TPP);
            r.dedt += __shfl_xor_sync(groupMask, r.dedt, off, TPP);
            r.maxMu = fmaxf(r.maxMu, __shfl_xor_sync(groupMask, r.maxMu, off, TPP));
        }
    }
    float dtLocal = FLT_MAX;
    if (active && lane == 0) {
        if (!iBoundary)
            finishRates(prm, r);
        Ra[i] = pack<D>(r.dvdt, r.drhodt);
        Rb[i] = pack<D>(r.xsph, r.dedt);
        if (!iBoundary)
            dtLocal = particleStableDt(prm, si.c, r.dvdt, r.maxMu);
    }
    if (!reduceDt)
        return;
    __syncwarp();
    for (int off = 16; off > 0; off >>= 1)
        dtLocal = fminf(dtLocal, __shfl_xor_sync(0xffffffffu, dtLocal, off));
    if (warpLane == 0)
        atomicMin(&v.ctrl->dtMinBits, __float_as_uint(dtLocal));
}

// One thread: the step's dt, or the end of the advance (StepControl.hpp, computeDtStep).
static __global__ void kComputeDt(Control* c, StepSettings s) {
    computeDtStep(c, s);
}

template <int D> __device__ __forceinline__ Kinematics<D, float> loadState(const DeviceView<D>& v, int i) {
    float4 a = v.A[i], b = v.B[i];
    return {xyz<D>(a), xyz<D>(b), a.w, v.e[i]};
}

// Flags a fault for a state at the end of a step: a non-finite value or a density outside the band. Returns
// whether this state is faulty.
template <int D>
__device__ __forceinline__ bool checkFinalState(const DeviceView<D>& v, int i,
                                                const Kinematics<D, float>& s) {
    const float rho = v.prm.eos.rho0 + s.drho;
    bool finite = isfinite(s.drho) && isfinite(s.e);
    for (int k = 0; k < D; ++k)
        finite = finite && isfinite(s.x[k]) && isfinite(s.v[k]);
    int code = !finite ? kFaultNonFinite : (rho < v.step.rhoMin || rho > v.step.rhoMax) ? kFaultDensity : 0;
    if (code && atomicCAS(&v.ctrl->fault, 0, code) == 0) {
        v.ctrl->faultSlot = int(v.slot[i] & kSlotIndexMask);
        v.ctrl->faultValue = rho;
    }
    return code != 0;
}

// Stores the state, the pressure that goes with it, and flags a fault or a needed re-sort.
template <int D>
__device__ __forceinline__ void storeState(const DeviceView<D>& v, int i, const Kinematics<D, float>& s,
                                           bool finalOfStep) {
    v.A[i] = pack<D>(s.x, s.drho); // the rows carry rho - rho0 (Integrators.hpp, Kinematics)
    v.B[i] = pack<D>(s.v, pressureOverRho2OfDeviation(v.prm.eos, s.drho));
    v.e[i] = s.e;
    if (finalOfStep)
        checkFinalState(v, i, s);
}

// The largest distance any particle moved in this step, for the Verlet-skin rule (kSkinCheck). A warp's
// active lanes reduce first so that only one atomic per warp reaches the control block.
__device__ __forceinline__ void reportMove(Control* c, float distance) {
    const unsigned mask = __activemask();
    const unsigned m = __reduce_max_sync(mask, __float_as_uint(distance)); // distances >= 0 order as uints
    if ((threadIdx.x & 31) == unsigned(__ffs(mask) - 1))
        atomicMax(&c->maxMoveBits, m);
}

// One thread, at the end of every step: the Verlet-skin rule (StepControl.hpp, skinCheckStep).
static __global__ void kSkinCheck(Control* c, float skinHalf) {
    skinCheckStep(c, skinHalf);
}

// Fluid particles, and DBC boundary particles (`boundary`): those go through the same update (their rates
// hold only d rho/dt) and keep only the density (boundaryDensityOnly); they report no move and no fault.
// Halo copies (-parallel) are not updated.
#define SPH_FLUID_THREAD                                                                                     \
    if (halted(v.ctrl))                                                                                      \
        return;                                                                                              \
    const int i = blockIdx.x * blockDim.x + threadIdx.x;                                                     \
    if (i >= v.n)                                                                                            \
        return;                                                                                              \
    const std::uint32_t slot = v.slot[i];                                                                    \
    const bool boundary = slot & kBoundaryBit;                                                               \
    if ((slot & kHaloBit) || (boundary && v.prm.boundary != BoundaryType::dynamic))                          \
        return;                                                                                              \
    const float dt = v.ctrl->dt;

// Predictor-corrector, or the symplectic scheme when v.step.symplectic (same buffers, same data flow).
template <int D> __global__ void kPredictPC(DeviceView<D> v) {
    SPH_FLUID_THREAD
    Kinematics<D, float> s0 = loadState(v, i);
    v.A0[i] = v.A[i];
    v.V0[i] = pack<D>(s0.v, s0.e);
    const ParticleRates<D, float> r = loadRates<D>(v.Ra[i], v.Rb[i]);
    const Kinematics<D, float> s = v.step.symplectic ? symplecticPredict(s0, r, dt) : pcPredict(s0, r, dt);
    storeState(v, i, boundary ? boundaryDensityOnly(s0, s) : s, false);
}

// The integrator updates are affine in the position with unit slope, so called at x = 0 they return the
// displacement alone, which is then added to hi + lo without rounding it away (core/CompensatedSum.hpp).
template <int D>
__device__ __forceinline__ Kinematics<D, float> positionedAt(const Kinematics<D, float>& s, Vec<D, float> x) {
    return {x, s.v, s.drho, s.e};
}

// Where a drift starts. With the low parts kept, the integrator starts at the origin and so returns the
// displacement itself, which advancePosition adds compensated; without them it starts at x0, so the plain
// float update is the integrator's own x0 + dt*v, as before v16 (bench/NOTES.md).
template <int D>
__device__ __forceinline__ Vec<D, float> driftOrigin(const DeviceView<D>& v, const Vec<D, float>& x0) {
    return v.xlo ? Vec<D, float>::zero() : x0;
}

// The final position of a step from the integrator's result x (relative to driftOrigin), written back into x;
// returns the length of the move, for the Verlet-skin rule.
template <int D>
__device__ __forceinline__ float advancePosition(const DeviceView<D>& v, int i, const Vec<D, float>& x0,
                                                 Vec<D, float>& x) {
    if (!v.xlo)
        return sqrtf(norm2(x - x0));
    const Vec<D, float> dx = x;
    Vec<D, float> lo = xyz<D>(v.xlo[i]);
    x = compensatedAdd(x0, lo, dx);
    v.xlo[i] = packLo<D>(lo);
    return sqrtf(norm2(dx));
}

template <int D> __global__ void kCorrectPC(DeviceView<D> v) {
    SPH_FLUID_THREAD
    float4 a0 = v.A0[i], v0 = v.V0[i];
    const Kinematics<D, float> s0{xyz<D>(a0), xyz<D>(v0), a0.w, v0.w};
    const Kinematics<D, float> s0Start = positionedAt(s0, driftOrigin(v, s0.x));
    const ParticleRates<D, float> r = loadRates<D>(v.Ra[i], v.Rb[i]);
    const float4 aHalf = v.A[i], bHalf = v.B[i];
    Kinematics<D, float> s =
        v.step.symplectic
            ? symplecticCorrect(s0Start, Kinematics<D, float>{xyz<D>(aHalf), xyz<D>(bHalf), aHalf.w, 0.f}, r,
                                dt, v.prm.eos.rho0)
            : pcCorrect(s0Start, xyz<D>(bHalf), r, dt);
    if (boundary) { // its position is s0's (boundaryDensityOnly keeps the fixed state)
        storeState(v, i, boundaryDensityOnly(s0, s), false);
        return;
    }
    const float moved = advancePosition(v, i, s0.x, s.x);
    storeState(v, i, s, true);
    reportMove(v.ctrl, moved);
}

// Stores the result s of a drift from the state `from` (s relative to driftOrigin): a DBC boundary particle
// keeps all but its density (boundaryDensityOnly), a fluid particle takes the move and reports it for the
// Verlet-skin rule. Shared by kDriftLeapfrog and the fused kernel (FusedLeapfrogKernels.cuh).
template <int D>
__device__ __forceinline__ void storeDrift(const DeviceView<D>& v, int i, const Kinematics<D, float>& from,
                                           Kinematics<D, float> s, bool boundary) {
    if (boundary) {
        storeState(v, i, boundaryDensityOnly(from, s), false);
        return;
    }
    const float moved = advancePosition(v, i, from.x, s.x);
    storeState(v, i, s, false);
    reportMove(v.ctrl, moved);
}

template <int D> __global__ void kDriftLeapfrog(DeviceView<D> v) {
    SPH_FLUID_THREAD
    if (v.ctrl->predrifted) // the fused kernel of the last step drifted already (FusedLeapfrogKernels.cuh)
        return;
    const Kinematics<D, float> s0 = loadState(v, i);
    storeDrift(v, i, s0,
               leapfrogDriftPredict(positionedAt(s0, driftOrigin(v, s0.x)),
                                    loadRates<D>(v.RaOld[i], v.RbOld[i]), dt),
               boundary);
}

template <int D> __global__ void kCorrectLeapfrog(DeviceView<D> v) {
    SPH_FLUID_THREAD
    float4 ra = v.Ra[i], rb = v.Rb[i];
    const Kinematics<D, float> sPred = loadState(v, i);
    Kinematics<D, float> s =
        leapfrogCorrect(sPred, loadRates<D>(v.RaOld[i], v.RbOld[i]), loadRates<D>(ra, rb), dt);
    v.RaOld[i] = ra; // the rates at n+1 start the next step
    v.RbOld[i] = rb;
    storeState(v, i, boundary ? boundaryDensityOnly(sPred, s) : s, !boundary);
}

#undef SPH_FLUID_THREAD

} // namespace sph::cuda
