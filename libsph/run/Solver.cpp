#include "run/Solver.hpp"
#include "core/Error.hpp"
#include "engines/Engine.hpp"
#include "io/AtomicFile.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"
#include "neighbours/NeighbourList.hpp"
#include "run/CaseSetup.hpp"
#include "run/FaultReport.hpp"
#include "run/OutOfDomain.hpp"
#include "run/RunTimeProbes.hpp"
#include "run/SolverCommon.hpp"
#include "run/StopSignal.hpp"
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <future>
#include <limits>
#include <optional>
#include <signal.h>

namespace sph {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The engines' test for having reached a target time (CpuEngine::advance).
double landingTolerance(double t) {
    return 1e-12 * std::max(1.0, std::abs(t));
}

std::string engineName(EngineChoice c) {
    return c == EngineChoice::cpu ? "cpu" : c == EngineChoice::cuda ? "cuda" : "auto";
}

template <int D> class TimeLoop {
  public:
    TimeLoop(const SolverOptions& opt, std::ostream& log, const StartPoint& start)
        : opt_(opt), log_(log), start_(start) {}

    void run() {
        t0_ = Clock::now();
        dicts_ = readCaseDictionaries(opt_.caseDir);
        ParticleSet<D> ps;
        TimeState ts;
        CarriedState<D> carried;
        readState<D>(start_.stateFile, ps, ts, meta_, &carried);
        settings_ = makeEngineSettings<D>(dicts_, meta_);
        attachBoundaryGhosts<D>(settings_, opt_.caseDir, ps); // mdbc only
        if (ts.deltaT <= 0)
            ts.deltaT = dicts_.control.deltaT;
        EngineChoice choice = opt_.engine ? *opt_.engine : dicts_.control.engine;
        std::string note;
        auto engine = makeEngine<D>(choice, settings_, note);
        banner(ps, ts, engine->name(), choice, note);
        engine->setState(ps, ts);
        if (const std::string k = engine->kernelChoices(); !k.empty())
            fmt::print(log_, "Kernels    : {}\n", k);
        engine->importCarried(carried);
        warnIfNotCarried(*engine, carried, ts);
        double setupSeconds = seconds(t0_);
        fmt::print(log_, "Setup (dictionaries, state, engine start) = {:.3f} s\n\n", setupSeconds);

        series_.emplace(opt_.caseDir / "VTK" / (caseName(opt_.caseDir) + ".vtk.series"));
        VtkSeries& series = *series_;
        if (ts.step == 0)
            writeVtkOnly(ps, ts, series); // the initial state, so ParaView shows t = 0 too

        const auto& cd = dicts_.control;
        long stepsLeft = cd.maxSteps ? *cd.maxSteps : std::numeric_limits<long>::max();
        countInitialFluid(ps);
        lastGood_ = ps; // the start state: on disk as the start time directory
        lastGoodTs_ = ts;
        if (cd.probeInterval > 0) // system/probesDict read during the run (RunTimeProbes.hpp)
            probes_ = std::make_unique<RunTimeProbes<D>>(opt_.caseDir, dicts_, settings_, meta_, ps, ts);
        auto loopStart = Clock::now();
        long stepsDone = 0;
        double simStart = ts.time;
        long chunkSteps = std::max<long>(1, opt_.chunkSteps);
        while (ts.time < cd.endTime - 1e-12 && stepsLeft > 0) {
            double next =
                std::min(cd.endTime, (std::floor(ts.time / cd.writeInterval + 1e-9) + 1) * cd.writeInterval);
            // Advance toward the next write time in chunks, so a stop request is seen quickly: the first of
            // chunkSteps steps, the following sized from the measured step time to take about chunkSeconds of
            // wall time (at most maxChunkSteps, so a fast GPU engine is not held back by per-call overhead).
            // The chunks change nothing in the result: the engine's target stays the write time.
            auto w0 = Clock::now();
            AdvanceResult r;
            long intervalSteps = 0;
            bool interrupted = false;
            const long toWriteStep = stepsToWriteStep(cd.writeSteps, ts.step); // a write at a listed step
            for (;;) {
                const long chunk = std::min({stepsLeft, chunkSteps, toWriteStep - intervalSteps});
                auto c0 = Clock::now();
                // With run-time probes the engine also stops after the step that reaches the next sample
                // time (that step is not shortened: the run takes the steps it takes without them).
                r = engine->advance(next, chunk, probes_ ? probes_->nextTime() : kNoStopTime);
                const double chunkWall = seconds(c0);
                stepsLeft -= r.steps;
                intervalSteps += r.steps;
                if (probes_ && !r.fault && probes_->due(r.time))
                    probes_->sample(*engine);
                const bool landed = r.steps < chunk && (!probes_ || r.time >= next - landingTolerance(next));
                if (r.fault || landed || stepsLeft <= 0 || intervalSteps >= toWriteStep)
                    break; // fault, landed on next, budget spent, or at a write step
                // Fluid outside the domain between writes: counted (cheap), removed; too many: write, stop.
                if (engine->fluidOutsideDomain() > 0 && removeBetweenWrites(*engine, ps, ts)) {
                    interrupted = true;
                    break;
                }
                if (gStopSignal.load(std::memory_order_relaxed) != 0) {
                    interrupted = true;
                    break;
                }
                finishPendingWrite(false); // log the previous write as soon as it is done
                if (r.steps > 0 && chunkWall > 0) {
                    const double perStep = chunkWall / double(r.steps);
                    const double want =
                        std::min(opt_.chunkSeconds / perStep, double(std::max<long>(1, opt_.maxChunkSteps)));
                    chunkSteps = std::max<long>(1, long(want));
                }
            }
            double advanceSeconds = seconds(w0);
            stepsDone += intervalSteps;
            if (r.fault) {
                engine->getState(ps, ts);
                handleFault(ps, ts, r); // throws
            }
            // Fluid outside the domain is removed before the write; the engine counts it without a download.
            // (Its log lines may come before those of the previous write, which is still being written.)
            if (engine->fluidOutsideDomain() > 0)
                removeBetweenWrites(*engine, ps, ts);
            const bool tooMany = tooManyRemoved();
            const int sig = gStopSignal.load(std::memory_order_relaxed);
            // The write overlaps the next steps: the engine captures its state (the CUDA engine: a
            // device-side copy, the download on a second stream) and the writer task collects it, computes
            // the diagnostics and writes the files. The previous write must have finished (its errors
            // surface, its log lines come first) before the next is started; one before stopping is waited
            // for.
            auto c0 = Clock::now();
            finishPendingWrite(true);
            waitSeconds_ += seconds(c0);
            auto c1 = Clock::now();
            std::unique_ptr<StateCapture<D>> capture = engine->captureState();
            ts = capture->timeState();
            CarriedState<D> carriedNow = engine->exportCarried();
            pending_.ts = ts;
            pending_.progress = {intervalSteps, ps.size(),  advanceSeconds,
                                 simStart,      cd.endTime, seconds(loopStart)};
            pending_.done =
                std::async(std::launch::async, [this, cap = std::move(capture),
                                                carried = std::move(carriedNow), ts, &series]() mutable {
                    ParticleSet<D> snapshot;
                    cap->collect(snapshot);
                    cap.reset();
                    Diagnostics dg = computeDiagnostics(snapshot, settings_.params.g);
                    writeTime(snapshot, carried, ts, series);
                    lastGood_ =
                        std::move(snapshot); // read by the solver thread only after this task is collected
                    lastGoodTs_ = ts;
                    return dg;
                });
            captureSeconds_ += seconds(c1);
            ++writes_;
            if (tooMany || sig != 0)
                finishPendingWrite(true);
            if (tooMany)
                throw Error(logOutOfDomainLimit(log_, removedTotal_, initialFluid_, cd.maxOutOfDomainFraction,
                                                ts.time));
            if (sig != 0) {
                logSignalStop(log_, sig, ts, interrupted);
                break;
            }
        }
        finishPendingWrite();
        if (probes_) {
            probes_->finish();
            fmt::print(log_, "{}\n", probes_->summary());
        }
        double loopSeconds = seconds(loopStart);
        fmt::print(log_, "Steps = {}  particle-steps/s = {:.4g}  (setup {:.3f} s excluded)\n", stepsDone,
                   loopSeconds > 0 ? double(stepsDone) * double(ps.size()) / loopSeconds : 0.0, setupSeconds);
        // What the writes cost the time loop: capturing the states, and waiting for a write still running
        // when the next was due (the writer thread slower than the steps between two writes).
        fmt::print(log_, "Writes = {}  capture = {:.3f} s  waiting for the writer = {:.3f} s\n", writes_,
                   captureSeconds_, waitSeconds_);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\nEnd\n", seconds(t0_),
                   std::round(seconds(t0_)));
    }

  private:
    // The fluid count the out-of-domain limit refers to: that of the seeded 0/ state.
    void countInitialFluid(const ParticleSet<D>& ps) {
        const std::size_t before = removedBeforeThisRun(opt_.caseDir, ps.size());
        initialFluid_ = ps.countKind(ParticleKind::fluid) + before;
        removedTotal_ = before;
    }

    bool tooManyRemoved() const {
        return double(removedTotal_) > dicts_.control.maxOutOfDomainFraction * double(initialFluid_);
    }

    // Between writes: the fluid particles the engine counts outside the domain are removed at once, as at a
    // write time (the carried integrator state is filtered alike). Returns whether the limit is now exceeded.
    bool removeBetweenWrites(Engine<D>& engine, ParticleSet<D>& ps, TimeState& ts) {
        engine.getState(ps, ts);
        CarriedState<D> carried = engine.exportCarried();
        if (removeFluidOutsideDomain<D>(ps, carried, meta_, ts.time, removedTotal_, log_) > 0) {
            engine.setState(ps, ts);
            engine.importCarried(carried);
        }
        return tooManyRemoved();
    }

    // A restart whose integrator carries state between steps (leapfrog) from a file without it (version 1, or
    // written by another integrator) re-evaluates the rates at the stored state: say that it is not exact.
    void warnIfNotCarried(const Engine<D>& engine, const CarriedState<D>& carried, const TimeState& ts) {
        if (!engine.carriesStateBetweenSteps() || !carried.empty() || ts.step == 0)
            return;
        const StateHeader h = readStateHeader(start_.stateFile);
        fmt::print(
            log_,
            "--> warning: {} (state file version {}) holds no carried integrator state; the rates "
            "of the last step are evaluated again at the stored state, so this restart is close to but "
            "not bit-identical with an uninterrupted run\n",
            start_.stateFile.string(), h.version);
    }

    // A numerical fault: the time directories written so far are left as they are (the latest holds the last
    // good state, also kept in lastGood_); the faulty state and a diagnostic go to
    // postProcessing/fault/<time>/.
    [[noreturn]] void handleFault(const ParticleSet<D>& bad, const TimeState& ts, const AdvanceResult& r) {
        // The last good state must be complete on disk. Should that write itself have failed, the fault is
        // still reported (lastGood_ is then the state of the write before, the latest time on disk).
        try {
            finishPendingWrite();
        } catch (const std::exception& e) {
            fmt::print(log_, "--> the write before the fault failed: {}\n", e.what());
        }
        if (probes_) {
            try {
                probes_->finish(); // the samples up to the fault are on disk
            } catch (const std::exception& e) {
                fmt::print(log_, "--> a run-time probe sample before the fault failed: {}\n", e.what());
            }
        }
        reportFault<D>({opt_.caseDir, &settings_, &meta_, &lastGood_, lastGoodTs_, &bad, ts, r}, log_);
    }

    // Collects the write task (rethrowing a failed write) and logs its time; without wait only when it is
    // done.
    void finishPendingWrite(bool wait = true) {
        if (!pending_.done.valid())
            return;
        if (!wait && pending_.done.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
            return;
        const Diagnostics dg = pending_.done.get();
        logWriteTime(log_, pending_.ts, pending_.progress, dg);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\n", seconds(t0_),
                   std::round(seconds(t0_)));
        log_.flush(); // log.sphFoam is followed with tail -f
    }

    static double seconds(Clock::time_point a) {
        return std::chrono::duration<double>(Clock::now() - a).count();
    }
    void banner(const ParticleSet<D>& ps, const TimeState& ts, const std::string& engine, EngineChoice choice,
                const std::string& note) {
        logBannerHead(log_, D, false, opt_.caseDir, start_, ts, note);
        fmt::print(log_, "Engine     : {} (requested {})\n", engine, engineName(choice));
        fmt::print(log_, "Particles  : {} fluid, {} boundary, {} total\n", ps.countKind(ParticleKind::fluid),
                   ps.countKind(ParticleKind::boundary), ps.size());
        logPhysics(log_, settings_.params);
    }

    void writeVtkOnly(const ParticleSet<D>& ps, const TimeState& ts, VtkSeries& series) {
        writeVtkFrame<D>(opt_.caseDir, ps, settings_.params.eos, dicts_.control.writeFormat, ts, series);
    }

    void writeTime(const ParticleSet<D>& ps, const CarriedState<D>& carried, const TimeState& ts,
                   VtkSeries& series) {
        writeState<D>(opt_.caseDir / timeName(ts.time) / kStateFileName, ps, ts, meta_, &carried);
        writeVtkOnly(ps, ts, series);
    }

    const SolverOptions& opt_;
    std::ostream& log_;
    StartPoint start_;
    CaseDictionaries dicts_;
    CaseMeta meta_;
    EngineSettings<D> settings_;
    ParticleSet<D> lastGood_; // the state of the last successful write (also the latest time directory)
    TimeState lastGoodTs_;
    std::size_t initialFluid_ = 0;    // fluid particles of the seeded state
    std::size_t removedTotal_ = 0;    // fluid particles removed as out of domain, earlier runs included
    std::optional<VtkSeries> series_; // outlives pending_ (declared first, destroyed last)
    std::unique_ptr<RunTimeProbes<D>> probes_; // controlDict probeInterval > 0
    struct PendingWrite {
        std::future<Diagnostics> done; // the write task: the diagnostics of the state it wrote
        TimeState ts;
        WriteProgress progress;
    } pending_;
    Clock::time_point t0_; // the start of run()
    long writes_ = 0;
    double captureSeconds_ = 0; // s, solver-thread time spent capturing states for the writes
    double waitSeconds_ = 0;    // s, solver-thread time spent waiting for the previous write
};

} // namespace

void runSolver(const SolverOptions& opt, std::ostream& log) {
    StopSignalGuard guard(opt.handleSignals);
    if (!fs::is_directory(opt.caseDir))
        throw Error("case directory " + opt.caseDir.string() + " does not exist");
    ControlDict cd = readCaseDictionaries(opt.caseDir).control; // validates every dictionary before any work
    StartPoint start = findStart(opt.caseDir, cd.startFrom);
    StateHeader hdr = readStateHeader(start.stateFile);
    if (hdr.dimension == 2)
        TimeLoop<2>(opt, log, start).run();
    else
        TimeLoop<3>(opt, log, start).run();
}

} // namespace sph
