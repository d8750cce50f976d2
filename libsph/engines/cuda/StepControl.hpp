#pragma once
// The CUDA engine's step control: the scalars its step loop keeps on the device (Control), the run settings
// the kernels read (StepSettings), and the one-thread decisions between the particle kernels (the step size,
// the end of an advance, the Verlet-skin rule, the fused leapfrog's early start of the next step). Plain data
// and SPH_HD functions without CUDA types, so the kernels of StepKernels.cuh and FusedLeapfrogKernels.cuh
// are thin wrappers and the host unit tests (tests/unit/test_step_control.cpp) can run the same decisions
// step by step, the fused sequence against the separate one.
#include "core/HostDevice.hpp"
#include <cfloat>
#include <cmath>
#include <cstring>

namespace sph::cuda {

// Scalars the step loop reads and writes on the device, so no step needs the host.
struct Control {
    double t;       // s, current time
    double tTarget; // s, the advance() target
    double tStop;   // s, advance() also ends after the first step ending at or after it (kNoStopTime: none)
    float dt;       // s, step being taken
    int done;       // 1 once tTarget or maxSteps is reached: every later kernel returns at once
    int needSort;   // 1 when some particle moved more than half the skin since the last sort
    int ratesValid; // leapfrog: the stored rates belong to the current state
    int fault;      // 0, or a FaultCode
    int faultSlot;  // the offending particle's slot
    float faultValue;
    unsigned
        dtMinBits; // min over particles of the stable step, as float bits (positive floats order as uints)
    unsigned maxMoveBits; // this step's largest particle displacement, as float bits
    float sinceSort;      // m, sum of the per-step largest displacements since the last sort
    long long step;       // steps since the start of the run
    int stepsThisCall;
    int maxSteps;
    // fused leapfrog (FusedLeapfrogKernels.cuh): predrifted = 1 while the state holds the drift of step
    // `step`, begun by kPlanNextStep inside the step before (dtNext its dt, tPrev the time before it);
    // correctDue = 1 when the step whose force was just evaluated is running, so the fused kernel corrects it
    int predrifted;
    int correctDue;
    float dtNext;           // s
    double tPrev;           // s
    unsigned dtMinBitsPrev; // the stability minimum that the early start consumed
};

// kFaultCellOverflow: more particles in one tile of the cell table than its 16-bit offsets hold
// (DeviceView.cuh); faultValue is the count.
enum FaultCode : int {
    kFaultNone = 0,
    kFaultNonFinite = 1,
    kFaultDensity = 2,
    kFaultDeltaT = 3,
    kFaultCellOverflow = 4
};

struct StepSettings {
    int adjustTimeStep;
    float maxCo, fixedDt, maxDeltaT, minDeltaT;
    float rhoMin, rhoMax; // kg/m^3, the density band
    float skinHalf; // m, half the skin: re-sort before any particle can move farther since the last sort
    int symplectic; // kPredictPC/kCorrectPC: 1 = symplectic updates, 0 = predictor-corrector
};

// Float bits (positive floats order as unsigned integers, which is how the kernels reduce them atomically).
SPH_HD float floatOfBits(unsigned b) {
#if defined(__CUDA_ARCH__)
    return __uint_as_float(b);
#else
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
#endif
}
SPH_HD unsigned bitsOfFloat(float f) {
#if defined(__CUDA_ARCH__)
    return __float_as_uint(f);
#else
    unsigned b;
    std::memcpy(&b, &f, sizeof b);
    return b;
#endif
}

// A step stops when the advance is done or faulted, and also when the skin is used up: the rest of the
// graph's steps are skipped until the next graph launch, which starts with the sort.
SPH_HD bool halted(const Control* c) {
    return c->done | c->fault | c->needSort;
}

// The step after the current one, as computeDtStep takes it: 0 when the advance is over (the target or the
// step limit reached), -1 when the stable step is below the floor, else 1 with *dt the step to take (landed
// on tTarget exactly when it would overshoot it or leave a sliver) and *t the time it ends at.
SPH_HD int plannedStep(const Control* c, const StepSettings& s, float* dt, double* t) {
    const double tiny = 1e-12 * fmax(1.0, fabs(c->tTarget));
    const double stopTiny = 1e-12 * fmax(1.0, fabs(c->tStop));
    if (c->t >= c->tTarget - tiny || c->t >= c->tStop - stopTiny || c->stepsThisCall >= c->maxSteps)
        return 0;
    const float dtMin = floatOfBits(c->dtMinBits);
    const float d = s.adjustTimeStep ? fminf(s.maxCo * dtMin, s.maxDeltaT) : s.fixedDt;
    *dt = d;
    if (!(d >= s.minDeltaT))
        return -1;
    const double remaining = c->tTarget - c->t;
    if (double(d) > remaining || remaining - double(d) < 0.01 * double(d)) {
        *dt = float(remaining);
        *t = c->tTarget;
    } else {
        *t = c->t + double(d);
    }
    return 1;
}

// Takes the planned step: the stability minimum is consumed and the counters advance.
SPH_HD void beginStep(Control* c, double t) {
    c->dtMinBits = bitsOfFloat(FLT_MAX);
    c->t = t;
    c->step += 1;
    c->stepsThisCall += 1;
    c->ratesValid = 1;
}

// kComputeDt: picks this step's dt from the reduced stability limit, lands the last step on tTarget exactly,
// and stops the advance when the target or the step limit is reached. A step that the fused leapfrog has
// begun already (planNextStep) only takes its dt.
SPH_HD void computeDtStep(Control* c, const StepSettings& s) {
    if (halted(c))
        return;
    if (c->predrifted) {
        c->dt = c->dtNext;
        return;
    }
    float dt = 0.f;
    double t = c->t;
    const int plan = plannedStep(c, s, &dt, &t);
    if (plan == 0) {
        c->done = 1;
        return;
    }
    if (plan < 0) {
        c->dtMinBits = bitsOfFloat(FLT_MAX);
        c->fault = kFaultDeltaT;
        c->faultValue = dt;
        return;
    }
    c->dt = dt;
    beginStep(c, t);
}

// The Verlet-skin rule on the largest move of this step: the cell list of the last sort finds every pair
// within the reach as long as no particle is farther than half the skin from where it was sorted. The sum of
// the per-step maximum displacements bounds that distance; since the next force is evaluated after the next
// step's motion, a re-sort is asked for once the sum plus two steps of the current maximum would exceed it.
// Returns whether a re-sort is due.
SPH_HD bool skinRule(Control* c, float skinHalf) {
    const float m = floatOfBits(c->maxMoveBits);
    c->maxMoveBits = 0u;
    c->sinceSort += m;
    if (c->sinceSort + 2.f * m > skinHalf) {
        c->needSort = 1;
        return true;
    }
    return false;
}

// kSkinCheck, at the end of every step.
SPH_HD void skinCheckStep(Control* c, float skinHalf) {
    if (c->done | c->fault | c->needSort)
        return;
    skinRule(c, skinHalf);
}

// kPlanNextStep, after the force evaluation of a leapfrog step, in place of kSkinCheck
// (FusedLeapfrogKernels.cuh): the skin rule of this step, then, where the next step can start at once (no
// fault, no re-sort due, neither the target nor the step limit reached, a stable step above the floor), that
// step begun as computeDtStep would begin it, with its dt in dtNext and predrifted set. Anything else is left
// to the next step's computeDtStep, as without fusion. correctDue tells the fused kernel that this step is
// running: a halt set here (the re-sort) must not stop its correction, whereas a halt from before must.
SPH_HD void planNextStep(Control* c, const StepSettings& s) {
    if (halted(c)) { // predrifted stays as it is: after a fault it says which step the fault belongs to
        c->correctDue = 0;
        return;
    }
    c->correctDue = 1;
    c->predrifted = 0;
    if (skinRule(c, s.skinHalf))
        return;
    float dt = 0.f;
    double t = c->t;
    if (plannedStep(c, s, &dt, &t) != 1)
        return; // the end of the advance or the floor fault: the next computeDtStep says so
    c->tPrev = c->t;
    c->dtMinBitsPrev = c->dtMinBits;
    c->dtNext = dt;
    beginStep(c, t);
    c->predrifted = 1;
}

} // namespace sph::cuda
