#pragma once
// Leapfrog with the corrector of step n and the drift of step n+1 in one kernel (SPHFOAM_FUSED_LEAPFROG=1,
// bench/NOTES.md v18). The separate kernels move 296 B per particle-step (drift 108, corrector 188); the
// fused one reads the corrector's 104 B and writes its 68 B once, for 172 B, because the drift of step n+1
// starts from the corrected state of step n while it is still in registers. The arithmetic is that of
// kCorrectLeapfrog followed by kDriftLeapfrog, call for call, so the states are the same bit for bit (GPU
// test CudaFusedLeapfrog.*).
//
// What makes the drift of step n+1 legal inside step n is decided by kPlanNextStep, after the force
// evaluation of step n, from what kSkinCheck and the next kComputeDt would decide: no fault, no re-sort due
// (the skin rule of step n), neither the target nor the step limit reached, and a stable step above the
// floor. Then it begins step n+1 as kComputeDt would (counters, time, the step in dtNext) and sets
// predrifted, which makes the fused kernel drift and the next step's kComputeDt and kDriftLeapfrog stand
// aside. Otherwise the next step starts as without fusion: a sort, the end of the advance or the floor fault
// all come from its kComputeDt after this step's correction. So an advance still ends on a corrected state,
// and no sort ever sees a drifted one.
//
// After a fault found by the corrector, the host reads the counters, the time and the stability limit of the
// faulty step (CudaEngine::readControl), and the faulty particle keeps its corrected state. The blocks that
// ran before it have drifted on. (In either layout the blocks that start after a fault skip their update, so
// the state of a faulted step is a diagnostic, not one time level.)
#include "engines/cuda/StepKernels.cuh"

namespace sph::cuda {

// One thread, after the force evaluation of a leapfrog step, in place of kSkinCheck (StepControl.hpp,
// planNextStep).
static __global__ void kPlanNextStep(Control* c, StepSettings s) {
    planNextStep(c, s);
}

// The corrector of this step (kCorrectLeapfrog), then, where kPlanNextStep began the next step, its drift
// (kDriftLeapfrog) from the corrected state in registers.
template <int D> __global__ void kCorrectDriftLeapfrog(DeviceView<D> v) {
    const Control* c = v.ctrl;
    if (!c->correctDue || c->fault)
        return;
    const int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= v.n)
        return;
    const std::uint32_t slot = v.slot[i];
    const bool boundary = slot & kBoundaryBit;
    if ((slot & kHaloBit) || (boundary && v.prm.boundary != BoundaryType::dynamic))
        return;
    const float dt = c->dt;
    const float4 ra = v.Ra[i], rb = v.Rb[i];
    const ParticleRates<D, float> rNew = loadRates<D>(ra, rb);
    const Kinematics<D, float> sPred = loadState(v, i);
    Kinematics<D, float> s = leapfrogCorrect(sPred, loadRates<D>(v.RaOld[i], v.RbOld[i]), rNew, dt);
    v.RaOld[i] = ra; // the rates at n+1 start the next step
    v.RbOld[i] = rb;
    if (boundary)
        s = boundaryDensityOnly(sPred, s);
    if (!c->predrifted) {
        storeState(v, i, s, !boundary);
        return;
    }
    if (!boundary && checkFinalState(v, i, s)) { // a faulty particle is left at its corrected state, as the
        storeState(v, i, s, false);              // separate kernels leave it, for the fault report
        return;
    }
    storeDrift(v, i, s, leapfrogDriftPredict(positionedAt(s, driftOrigin(v, s.x)), rNew, c->dtNext),
               boundary);
}

} // namespace sph::cuda
