// The CUDA engine's step control (libsph/engines/cuda/StepControl.hpp) run on the host, one decision at a
// time, in the order the leapfrog step graph launches its kernels (CudaEngine::enqueueStep): the separate
// corrector and drift kernels against the fused leapfrog step (bench/NOTES.md v18). The particle kernels are
// stood in for by events (a drift with its dt and end time, a correction with its dt, a sort) and by
// synthetic stability limits and moves, so the test checks what the GPU test CudaFusedLeapfrog.* cannot
// check without a GPU: that both sequences take the same steps, sorts and landings on the target times, end
// on a corrected state, and report a fault at the same step and time. Runs everywhere, GPU or not.
#include "engines/cuda/StepControl.hpp"
#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

using namespace sph::cuda;

namespace {

struct Event {
    char kind; // 'D' drift, 'C' correction, 'S' sort
    float dt;  // s, the step the drift or correction used
    double t;  // s, the end time of a drift's step (0 otherwise)
    bool operator==(const Event& o) const { return kind == o.kind && dt == o.dt && t == o.t; }
};

std::string describe(const std::vector<Event>& ev, std::size_t at) {
    std::string s;
    for (std::size_t k = at < 3 ? 0 : at - 3; k < std::min(ev.size(), at + 3); ++k)
        s += std::string(1, ev[k].kind) + "(" + std::to_string(ev[k].dt) + ", " + std::to_string(ev[k].t) +
             ") ";
    return s;
}

// The device state of one run: the Control block, the events, and the synthetic physics.
struct StepModel {
    bool fused = false;
    Control c{};
    StepSettings s{};
    std::vector<Event> events;
    int evaluations = 0, drifts = 0, corrections = 0;
    double dtScale = 1e-4;      // s, stable steps around this
    int floorAtEvaluation = -1; // from this evaluation on, the stable step is below the floor
    int faultAtCorrection = -1; // this correction finds a density out of band (checkFinalState)

    void force() { // a force kernel with reduceDt: the minimum of the particles' stable steps
        float dt = float(dtScale * (1.0 + 0.3 * std::sin(0.7 * evaluations)));
        if (floorAtEvaluation >= 0 && evaluations >= floorAtEvaluation)
            dt = 0.5f * s.minDeltaT / s.maxCo;
        ++evaluations;
        c.dtMinBits = std::min(c.dtMinBits, bitsOfFloat(dt));
    }
    void drift(float dt) { // a drift kernel: records itself and reports its largest move
        events.push_back({'D', dt, c.t});
        const float move = float(s.skinHalf * 0.12 * (1.0 + 0.6 * std::cos(1.3 * drifts)));
        ++drifts;
        c.maxMoveBits = std::max(c.maxMoveBits, bitsOfFloat(move));
    }
    bool correct(float dt) { // returns whether this correction found the fault (checkFinalState)
        events.push_back({'C', dt, 0.0});
        if (corrections++ == faultAtCorrection && c.fault == 0) {
            c.fault = kFaultDensity;
            c.faultSlot = 7;
            return true;
        }
        return false;
    }
    void sort() { // enqueueSort: every kernel is skipped unless a sort is due; kSortDone
        if (!c.needSort || c.done || c.fault)
            return;
        events.push_back({'S', 0.f, 0.0});
        c.needSort = 0;
        c.sinceSort = 0.f;
    }
    void step() {                          // CudaEngine::enqueueStep, leapfrog
        if (!(halted(&c) || c.ratesValid)) // the first step's evaluation (onlyIfRatesInvalid)
            force();
        computeDtStep(&c, s);
        if (!halted(&c) && !c.predrifted)
            drift(c.dt);
        if (!halted(&c))
            force();
        if (!fused) {
            if (!halted(&c))
                correct(c.dt);
            skinCheckStep(&c, s.skinHalf);
            return;
        }
        planNextStep(&c, s);
        if (c.correctDue && !c.fault) {
            if (!correct(c.dt) && c.predrifted) // a thread that finds a fault stores its corrected state
                drift(c.dtNext);
        }
    }
    // CudaEngine::advance: kBeginAdvance, then graphs (a sort and 25 steps) until done or faulted; returns
    // the Control as readControl gives it to the host.
    Control advance(double tTarget, int maxSteps, double tStop = 1e300) { // 1e300: kNoStopTime (Engine.hpp)
        c.tTarget = tTarget;
        c.tStop = tStop;
        c.maxSteps = maxSteps;
        c.stepsThisCall = 0;
        c.done = 0;
        for (int graph = 0; graph < 100000 && !c.done && !c.fault; ++graph) {
            sort();
            for (int k = 0; k < 25; ++k)
                step();
        }
        Control h = c;
        if (h.fault && h.predrifted) { // CudaEngine::readControl
            h.step -= 1;
            h.stepsThisCall -= 1;
            h.t = h.tPrev;
            h.dtMinBits = h.dtMinBitsPrev;
        }
        return h;
    }
};

StepModel model(bool fused, bool adjust) {
    StepModel m;
    m.fused = fused;
    m.s.adjustTimeStep = adjust;
    m.s.maxCo = 0.2f;
    m.s.fixedDt = 2e-5f;
    m.s.maxDeltaT = 1e-3f;
    m.s.minDeltaT = 1e-9f;
    m.s.skinHalf = 1e-3f;
    m.c.needSort = 1; // setState
    m.c.dtMinBits = bitsOfFloat(FLT_MAX);
    return m;
}

void expectSameEvents(const StepModel& fused, const StepModel& separate, std::size_t upTo) {
    ASSERT_GE(fused.events.size(), upTo);
    ASSERT_GE(separate.events.size(), upTo);
    for (std::size_t k = 0; k < upTo; ++k)
        ASSERT_TRUE(fused.events[k] == separate.events[k])
            << "event " << k << ": fused " << describe(fused.events, k) << "| separate "
            << describe(separate.events, k);
}

// After a density fault the fused sequence has consumed this step's stability minimum and moves for the step
// it began; those are dead then (the run stops), so `faulted` compares what the host reports.
void expectSameControl(const Control& a, const Control& b, bool faulted = false) {
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.dt, b.dt);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.stepsThisCall, b.stepsThisCall);
    EXPECT_EQ(a.done, b.done);
    EXPECT_EQ(a.fault, b.fault);
    EXPECT_EQ(a.faultValue, b.faultValue);
    if (faulted)
        return;
    EXPECT_EQ(a.needSort, b.needSort);
    EXPECT_EQ(a.sinceSort, b.sinceSort);
    EXPECT_EQ(a.dtMinBits, b.dtMinBits);
    EXPECT_EQ(a.maxMoveBits, b.maxMoveBits);
}

std::size_t count(const std::vector<Event>& ev, char kind) {
    std::size_t n = 0;
    for (const Event& e : ev)
        n += e.kind == kind;
    return n;
}

} // namespace

// Three advances, two of them landing on target times inside a graph, the third ending on the step limit;
// the synthetic moves use up the skin every few steps.
TEST(StepControl, FusedLeapfrogTakesTheStepsOfTheSeparateKernels) {
    for (bool adjust : {true, false}) {
        StepModel fused = model(true, adjust), separate = model(false, adjust);
        const double t1 = 137.5 * 2e-5, t2 = 2.1 * t1;
        for (auto [t, n] : {std::pair{t1, 100000}, std::pair{t2, 100000}, std::pair{1e9, 400}}) {
            const Control f = fused.advance(t, n), s = separate.advance(t, n);
            expectSameControl(f, s);
            EXPECT_EQ(f.done, 1);
            if (t < 1e9)
                EXPECT_EQ(f.t, t) << "the advance lands on its target";
            else
                EXPECT_EQ(f.stepsThisCall, n);
        }
        ASSERT_EQ(fused.events.size(), separate.events.size());
        expectSameEvents(fused, separate, separate.events.size());
        // every step corrected, the last event a correction: an advance ends on a corrected state
        EXPECT_EQ(count(fused.events, 'C'), std::size_t(fused.c.step));
        EXPECT_EQ(count(fused.events, 'D'), std::size_t(fused.c.step));
        EXPECT_EQ(fused.events.back().kind, 'C');
        EXPECT_GT(count(fused.events, 'S'), 20u)
            << "the moves no longer use up the skin: the test lost power";
        std::printf("[step control] adjust %d: %lld steps, %zu sorts, t = %.9g s, the same both ways\n",
                    adjust, fused.c.step, count(fused.events, 'S'), fused.c.t);
    }
}

// The run-time probes' stop (advance's tStop): both sequences end after the first step that reaches it,
// without shortening that step, and continuing takes the steps of an advance that had no stop.
TEST(StepControl, AStopTimeEndsTheAdvanceAfterTheStepThatReachesItUnshortened) {
    for (bool fused : {true, false}) {
        StepModel stopped = model(fused, true), straight = model(fused, true);
        const double target = 300 * 2e-5;
        const double stops[] = {13.3 * 2e-5, 41.7 * 2e-5, 90.05 * 2e-5};
        std::vector<double> stopTimes;
        for (double stop : stops) {
            const Control c = stopped.advance(target, 100000, stop);
            EXPECT_EQ(c.done, 1);
            EXPECT_GE(c.t, stop) << "the step that reaches the stop time ends the advance";
            EXPECT_LT(c.t - double(c.dt), stop) << "and it is the first to reach it";
            EXPECT_NE(c.t, stop) << "not shortened to land on it";
            stopTimes.push_back(c.t);
        }
        const Control a = stopped.advance(target, 100000), b = straight.advance(target, 100000);
        EXPECT_EQ(a.t, b.t); // stepsThisCall differs: the stopped run's last advance began later
        EXPECT_EQ(a.dt, b.dt);
        EXPECT_EQ(a.step, b.step);
        EXPECT_EQ(a.done, 1);
        EXPECT_EQ(a.sinceSort, b.sinceSort);
        EXPECT_EQ(a.t, target);
        ASSERT_EQ(stopped.events.size(), straight.events.size());
        expectSameEvents(stopped, straight, straight.events.size());
        for (double t : stopTimes) { // each stop time is a step end of the straight run
            bool found = false;
            for (const Event& e : straight.events)
                found = found || (e.kind == 'D' && e.t == t);
            EXPECT_TRUE(found) << "fused " << fused << ": no step of the straight run ends at " << t;
        }
    }
}

// A density fault found by the corrector of step 58 (the third graph): the fused sequence has begun step 59
// by then, and the host's reading of the Control takes it back to step 58.
TEST(StepControl, AFaultInTheFusedCorrectorIsReportedAtItsStep) {
    StepModel fused = model(true, true), separate = model(false, true);
    fused.faultAtCorrection = separate.faultAtCorrection = 57;
    const Control f = fused.advance(1e9, 1000), s = separate.advance(1e9, 1000);
    EXPECT_EQ(s.fault, kFaultDensity);
    EXPECT_EQ(s.step, 58);
    EXPECT_EQ(f.predrifted, 1) << "the fused step no longer runs ahead here: the test lost power";
    expectSameControl(f, s, true);
    EXPECT_EQ(f.faultSlot, s.faultSlot);
    EXPECT_EQ(f.dtMinBits, s.dtMinBits) << "the carried stability limit is the faulty step's";
    ASSERT_EQ(fused.events.size(), separate.events.size());
    expectSameEvents(fused, separate, separate.events.size()); // and the faulty state is not drifted
}

// A stable step below the floor from evaluation 40 on: the fault comes from computeDtStep at the start of the
// step after, once the step before is corrected, in both sequences.
TEST(StepControl, TheTimeStepFloorFaultsAfterTheCorrectionBothWays) {
    StepModel fused = model(true, true), separate = model(false, true);
    fused.floorAtEvaluation = separate.floorAtEvaluation = 40;
    const Control f = fused.advance(1e9, 1000), s = separate.advance(1e9, 1000);
    EXPECT_EQ(s.fault, kFaultDeltaT);
    EXPECT_LT(s.faultValue, separate.s.minDeltaT);
    expectSameControl(f, s);
    ASSERT_EQ(fused.events.size(), separate.events.size());
    expectSameEvents(fused, separate, separate.events.size());
    auto last = separate.events.rbegin();
    while (last != separate.events.rend() && last->kind == 'S')
        ++last; // a sort the skin rule asked for may come between the correction and the fault
    ASSERT_NE(last, separate.events.rend());
    EXPECT_EQ(last->kind, 'C');
    EXPECT_EQ(count(separate.events, 'C'), std::size_t(s.step));
}
