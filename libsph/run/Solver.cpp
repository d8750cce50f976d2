#include "run/Solver.hpp"
#include "core/Error.hpp"
#include "engines/Engine.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"
#include "run/CaseSetup.hpp"
#include <chrono>
#include <future>
#include <optional>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>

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
                         "no time directory with a state file in " + caseDir.string() + " (run sphSeed first)");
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
        readState<D>(start_.stateFile, ps, ts, meta_);
        settings_ = makeEngineSettings<D>(dicts_, meta_);
        if (ts.deltaT <= 0) ts.deltaT = dicts_.control.deltaT;
        EngineChoice choice = opt_.engine ? *opt_.engine : dicts_.control.engine;
        std::string note;
        auto engine = makeEngine<D>(choice, settings_, note);
        banner(ps, ts, engine->name(), choice, note);
        engine->setState(ps, ts);
        double setupSeconds = seconds(t0);
        fmt::print(log_, "Setup (dictionaries, state, engine start) = {:.3f} s\n\n", setupSeconds);

        series_.emplace(opt_.caseDir / "VTK" / (caseName() + ".vtk.series"));
        VtkSeries& series = *series_;
        if (ts.step == 0) writeVtkOnly(ps, ts, series); // the initial state, so ParaView shows t = 0 too

        const auto& cd = dicts_.control;
        long stepsLeft = cd.maxSteps ? *cd.maxSteps : std::numeric_limits<long>::max();
        auto loopStart = Clock::now();
        long stepsDone = 0;
        double simStart = ts.time;
        while (ts.time < cd.endTime - 1e-12 && stepsLeft > 0) {
            double next = std::min(cd.endTime, (std::floor(ts.time / cd.writeInterval + 1e-9) + 1) * cd.writeInterval);
            auto w0 = Clock::now();
            AdvanceResult r = engine->advance(next, stepsLeft);
            double advanceSeconds = seconds(w0);
            stepsLeft -= r.steps;
            stepsDone += r.steps;
            engine->getState(ps, ts);
            if (r.fault) {
                finishPendingWrite();
                fmt::print(log_, "\n--> numerical fault at step {} (time {:.6g} s): {}\n", ts.step, ts.time,
                           r.faultMessage);
                throw Error(fmt::format("numerical fault at step {}, time {:.6g} s: {}; the last good state is "
                                        "the latest time directory",
                                        ts.step, ts.time, r.faultMessage));
            }
            // The files are written by a background task while the engine goes on to the next write time; the
            // previous write must have finished (and its errors surface) first.
            finishPendingWrite();
            pending_ = std::async(std::launch::async, [this, snapshot = ps, ts, &series] { writeTime(snapshot, ts, series); });
            double wall = seconds(loopStart);
            double rate = advanceSeconds > 0 ? double(r.steps) * double(ps.size()) / advanceSeconds : 0;
            double frac = (ts.time - simStart) / std::max(1e-300, cd.endTime - simStart);
            double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
            Diagnostics dg = computeDiagnostics(ps, settings_.params.g);
            fmt::print(log_, "Time = {}\n", timeName(ts.time));
            fmt::print(log_, "deltaT = {:.6g}  steps = {} (total {})  particle-steps/s = {:.4g}  ETA = {:.1f} s\n",
                       ts.deltaT, r.steps, ts.step, rate, eta);
            fmt::print(log_, "mass = {:.10g}  E = {:.8g} J  rho = [{:.6g}, {:.6g}]  |v|max = {:.4g} m/s\n",
                       dg.fluidMass, dg.totalEnergy(), dg.minRho, dg.maxRho, dg.maxSpeed);
            fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\n", seconds(t0), std::round(seconds(t0)));
        }
        finishPendingWrite();
        double loopSeconds = seconds(loopStart);
        fmt::print(log_, "Steps = {}  particle-steps/s = {:.4g}  (setup {:.3f} s excluded)\n", stepsDone,
                   loopSeconds > 0 ? double(stepsDone) * double(ps.size()) / loopSeconds : 0.0, setupSeconds);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\nEnd\n", seconds(t0), std::round(seconds(t0)));
    }

  private:
    void finishPendingWrite() {
        if (pending_.valid()) pending_.get(); // rethrows a failed write
    }

    static double seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
    std::string caseName() const { return fs::absolute(opt_.caseDir).lexically_normal().filename().string(); }

    void banner(const ParticleSet<D>& ps, const TimeState& ts, const std::string& engine, EngineChoice choice,
                const std::string& note) {
        fmt::print(log_, "/*---------------------------------------------------------------------------*\\\n");
        fmt::print(log_, "  sphFoam {}  (commit {})   weakly compressible SPH, {}D\n", SPHFOAM_VERSION,
                   SPHFOAM_GIT_COMMIT, D);
        fmt::print(log_, "\\*---------------------------------------------------------------------------*/\n");
        fmt::print(log_, "Case       : {}\n", fs::absolute(opt_.caseDir).lexically_normal().string());
        fmt::print(log_, "Start      : {} (time {} s, step {})\n", start_.stateFile.string(), timeName(ts.time), ts.step);
        if (!note.empty()) fmt::print(log_, "{}", note);
        fmt::print(log_, "Engine     : {} (requested {})\n", engine, engineName(choice));
        fmt::print(log_, "Particles  : {} fluid, {} boundary, {} total\n", ps.countKind(ParticleKind::fluid),
                   ps.countKind(ParticleKind::boundary), ps.size());
        const auto& p = settings_.params;
        fmt::print(log_, "Physics    : h = {:.6g} m, radius = {:.6g} m, c0 = {:.6g} m/s, B = {:.6g} Pa, "
                         "alpha = {}, beta = {}, XSPH eps = {}, LJ D = {:.6g} r0 = {:.6g}\n\n",
                   p.kernel.h, p.kernel.radius, p.eos.c0, p.eos.B, p.alpha, p.beta, p.xsphEps, p.lj.D, p.lj.r0);
    }

    std::string vtkName(const TimeState& ts) const { return fmt::format("{}_{}.vtk", caseName(), ts.step); }

    void writeVtkOnly(const ParticleSet<D>& ps, const TimeState& ts, VtkSeries& series) {
        std::string name = vtkName(ts);
        writeVtk<D>(opt_.caseDir / "VTK" / name, ps, settings_.params.eos, dicts_.control.writeFormat, ts.time);
        series.add(name, ts.time);
    }

    void writeTime(const ParticleSet<D>& ps, const TimeState& ts, VtkSeries& series) {
        writeState<D>(opt_.caseDir / timeName(ts.time) / kStateFileName, ps, ts, meta_);
        writeVtkOnly(ps, ts, series);
    }

    const SolverOptions& opt_;
    std::ostream& log_;
    StartPoint start_;
    CaseDictionaries dicts_;
    CaseMeta meta_;
    EngineSettings<D> settings_;
    std::optional<VtkSeries> series_; // outlives pending_ (declared first, destroyed last)
    std::future<void> pending_;
};

} // namespace

void runSolver(const SolverOptions& opt, std::ostream& log) {
    if (!fs::is_directory(opt.caseDir)) throw Error("case directory " + opt.caseDir.string() + " does not exist");
    ControlDict cd = readCaseDictionaries(opt.caseDir).control; // validates every dictionary before any work
    StartPoint start = findStart(opt.caseDir, cd.startFrom);
    StateHeader hdr = readStateHeader(start.stateFile);
    if (hdr.dimension == 2)
        TimeLoop<2>(opt, log, start).run();
    else
        TimeLoop<3>(opt, log, start).run();
}

} // namespace sph
