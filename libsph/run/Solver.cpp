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

struct StartPoint {
    fs::path stateFile;
    double time;
};

StartPoint findStart(const fs::path& caseDir, StartFrom from) {
    auto times = listTimeDirectories(caseDir);
    if (times.empty())
        throw InputError((caseDir / "system/controlDict").string(), 0, "startFrom",
                         "no time directory with a state file in " + caseDir.string() +
                             " (run sphSeed first)");
    if (from == StartFrom::startTime) {
        if (std::abs(times.front().time) > 1e-12)
            throw InputError((caseDir / "system/controlDict").string(), 0, "startFrom",
                             "startTime: there is no 0/ directory (run sphSeed first)");
        return {times.front().path / kStateFileName, times.front().time};
    }
    return {times.back().path / kStateFileName, times.back().time};
}

std::string engineName(EngineChoice c) {
    return c == EngineChoice::cpu ? "cpu" : c == EngineChoice::cuda ? "cuda" : "auto";
}

template <int D> class TimeLoop {
  public:
    TimeLoop(const SolverOptions& opt, std::ostream& log, const StartPoint& start)
        : opt_(opt), log_(log), start_(start) {}

    void run() {
        auto t0 = Clock::now();
        dicts_ = readCaseDictionaries(opt_.caseDir);
        ParticleSet<D> ps;
        TimeState ts;
        CarriedState<D> carried;
        readState<D>(start_.stateFile, ps, ts, meta_, &carried);
        settings_ = makeEngineSettings<D>(dicts_, meta_);
        if (ts.deltaT <= 0)
            ts.deltaT = dicts_.control.deltaT;
        EngineChoice choice = opt_.engine ? *opt_.engine : dicts_.control.engine;
        std::string note;
        auto engine = makeEngine<D>(choice, settings_, note);
        banner(ps, ts, engine->name(), choice, note);
        engine->setState(ps, ts);
        engine->importCarried(carried);
        warnIfNotCarried(*engine, carried, ts);
        double setupSeconds = seconds(t0);
        fmt::print(log_, "Setup (dictionaries, state, engine start) = {:.3f} s\n\n", setupSeconds);

        series_.emplace(opt_.caseDir / "VTK" / (caseName() + ".vtk.series"));
        VtkSeries& series = *series_;
        if (ts.step == 0)
            writeVtkOnly(ps, ts, series); // the initial state, so ParaView shows t = 0 too

        const auto& cd = dicts_.control;
        long stepsLeft = cd.maxSteps ? *cd.maxSteps : std::numeric_limits<long>::max();
        countInitialFluid(ps);
        lastGood_ = ps; // the start state: on disk as the start time directory
        lastGoodTs_ = ts;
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
            for (;;) {
                const long chunk = std::min(stepsLeft, chunkSteps);
                auto c0 = Clock::now();
                r = engine->advance(next, chunk);
                const double chunkWall = seconds(c0);
                stepsLeft -= r.steps;
                intervalSteps += r.steps;
                if (r.fault || r.steps < chunk || stepsLeft <= 0)
                    break; // fault, landed on next, or budget spent
                // Fluid outside the domain between writes: counted (cheap), removed; too many: write, stop.
                if (engine->fluidOutsideDomain() > 0 && removeBetweenWrites(*engine, ps, ts)) {
                    interrupted = true;
                    break;
                }
                if (gStopSignal.load(std::memory_order_relaxed) != 0) {
                    interrupted = true;
                    break;
                }
                if (r.steps > 0 && chunkWall > 0) {
                    const double perStep = chunkWall / double(r.steps);
                    const double want =
                        std::min(opt_.chunkSeconds / perStep, double(std::max<long>(1, opt_.maxChunkSteps)));
                    chunkSteps = std::max<long>(1, long(want));
                }
            }
            double advanceSeconds = seconds(w0);
            stepsDone += intervalSteps;
            engine->getState(ps, ts);
            if (r.fault)
                handleFault(ps, ts, r); // throws
            CarriedState<D> carriedNow = engine->exportCarried();
            if (removeFluidOutsideDomain<D>(ps, carriedNow, meta_, ts.time, removedTotal_, log_) > 0) {
                engine->setState(ps, ts); // only then, and with the carried state put back after it
                engine->importCarried(carriedNow);
            }
            const bool tooMany = tooManyRemoved();
            const int sig = gStopSignal.load(std::memory_order_relaxed);
            // The files are written by a background task while the engine goes on to the next write time; the
            // previous write must have finished (and its errors surface) first. A write before stopping is
            // waited for, so it is complete (or its error reported) before the run ends.
            finishPendingWrite();
            pending_ = std::async(std::launch::async,
                                  [this, snapshot = ps, carriedSnapshot = std::move(carriedNow), ts,
                                   &series] { writeTime(snapshot, carriedSnapshot, ts, series); });
            if (tooMany || sig != 0)
                finishPendingWrite();
            lastGood_ = ps;
            lastGoodTs_ = ts;
            double wall = seconds(loopStart);
            double rate = advanceSeconds > 0 ? double(intervalSteps) * double(ps.size()) / advanceSeconds : 0;
            double frac = (ts.time - simStart) / std::max(1e-300, cd.endTime - simStart);
            double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
            Diagnostics dg = computeDiagnostics(ps, settings_.params.g);
            fmt::print(log_, "Time = {}\n", timeName(ts.time));
            fmt::print(log_,
                       "deltaT = {:.6g}  steps = {} (total {})  particle-steps/s = {:.4g}  ETA = {:.1f} s\n",
                       ts.deltaT, intervalSteps, ts.step, rate, eta);
            fmt::print(log_, "mass = {:.10g}  E = {:.8g} J  rho = [{:.6g}, {:.6g}]  |v|max = {:.4g} m/s\n",
                       dg.fluidMass, dg.totalEnergy(), dg.minRho, dg.maxRho, dg.maxSpeed);
            fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\n", seconds(t0),
                       std::round(seconds(t0)));
            log_.flush(); // log.sphFoam is followed with tail -f
            if (tooMany) {
                fmt::print(log_,
                           "--> {} of {} initial fluid particles have left the domain (limit "
                           "maxOutOfDomainFraction = {}); wrote time {} and stopped\n\n",
                           removedTotal_, initialFluid_, cd.maxOutOfDomainFraction, timeName(ts.time));
                throw Error(fmt::format(
                    "{} of {} initial fluid particles ({:.3g} %) have left the domain, more than "
                    "maxOutOfDomainFraction = {} allows; the state at time {} s was written",
                    removedTotal_, initialFluid_, 100.0 * double(removedTotal_) / double(initialFluid_),
                    cd.maxOutOfDomainFraction, timeName(ts.time)));
            }
            if (sig != 0) {
                fmt::print(log_,
                           "--> {} received: wrote time {} (step {}){}; stopping. Continue with startFrom "
                           "latestTime.\n\n",
                           signalName(sig), timeName(ts.time), ts.step,
                           interrupted ? " before the next write time" : "");
                break;
            }
        }
        finishPendingWrite();
        double loopSeconds = seconds(loopStart);
        fmt::print(log_, "Steps = {}  particle-steps/s = {:.4g}  (setup {:.3f} s excluded)\n", stepsDone,
                   loopSeconds > 0 ? double(stepsDone) * double(ps.size()) / loopSeconds : 0.0, setupSeconds);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\nEnd\n", seconds(t0),
                   std::round(seconds(t0)));
    }

  private:
    // The fluid count the out-of-domain limit refers to: that of the seeded 0/ state. A restart state may
    // already lack particles removed earlier; boundary particles are never removed, so the difference in
    // particle count to 0/ is the number removed before this run.
    void countInitialFluid(const ParticleSet<D>& ps) {
        std::size_t before = 0;
        std::error_code ec;
        const fs::path zero = opt_.caseDir / "0" / kStateFileName;
        if (fs::is_regular_file(zero, ec)) {
            try {
                StateHeader h = readStateHeader(zero);
                if (h.count > ps.size())
                    before = std::size_t(h.count - ps.size());
            } catch (const std::exception&) {
                // an unreadable 0/ does not stop a restart from a later time; count from the start state
            }
        }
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
        finishPendingWrite(); // the last good state must be complete on disk
        reportFault<D>({opt_.caseDir, &settings_, &meta_, &lastGood_, lastGoodTs_, &bad, ts, r}, log_);
    }

    void finishPendingWrite() {
        if (pending_.valid())
            pending_.get(); // rethrows a failed write
    }

    static double seconds(Clock::time_point a) {
        return std::chrono::duration<double>(Clock::now() - a).count();
    }
    // "-case ." normalises to ".../name/", whose filename() is empty: take the last non-empty component.
    std::string caseName() const {
        fs::path p = fs::absolute(opt_.caseDir).lexically_normal();
        return (p.filename().empty() ? p.parent_path().filename() : p.filename()).string();
    }

    void banner(const ParticleSet<D>& ps, const TimeState& ts, const std::string& engine, EngineChoice choice,
                const std::string& note) {
        fmt::print(log_,
                   "/*---------------------------------------------------------------------------*\\\n");
        fmt::print(log_, "  sphFoam {}  (commit {})   weakly compressible SPH, {}D\n", SPHFOAM_VERSION,
                   SPHFOAM_GIT_COMMIT, D);
        fmt::print(log_,
                   "\\*---------------------------------------------------------------------------*/\n");
        fmt::print(log_, "Case       : {}\n", fs::absolute(opt_.caseDir).lexically_normal().string());
        fmt::print(log_, "Start      : {} (time {} s, step {})\n", start_.stateFile.string(),
                   timeName(ts.time), ts.step);
        if (!note.empty())
            fmt::print(log_, "{}", note);
        fmt::print(log_, "Engine     : {} (requested {})\n", engine, engineName(choice));
        fmt::print(log_, "Particles  : {} fluid, {} boundary, {} total\n", ps.countKind(ParticleKind::fluid),
                   ps.countKind(ParticleKind::boundary), ps.size());
        const auto& p = settings_.params;
        fmt::print(log_,
                   "Physics    : h = {:.6g} m, radius = {:.6g} m, c0 = {:.6g} m/s, B = {:.6g} Pa, "
                   "alpha = {}, beta = {}, XSPH eps = {}, LJ D = {:.6g} r0 = {:.6g}\n\n",
                   p.kernel.h, p.kernel.radius, p.eos.c0, p.eos.B, p.alpha, p.beta, p.xsphEps, p.lj.D,
                   p.lj.r0);
    }

    std::string vtkName(const TimeState& ts) const { return fmt::format("{}_{}.vtk", caseName(), ts.step); }

    void writeVtkOnly(const ParticleSet<D>& ps, const TimeState& ts, VtkSeries& series) {
        std::string name = vtkName(ts);
        writeVtk<D>(opt_.caseDir / "VTK" / name, ps, settings_.params.eos, dicts_.control.writeFormat,
                    ts.time);
        series.add(name, ts.time);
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
    std::future<void> pending_;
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
