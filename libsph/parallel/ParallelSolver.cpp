#include "parallel/ParallelSolver.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/DomainExchange.hpp"
#include "parallel/ParallelSupport.hpp"
#include "particles/DomainCheck.hpp"
#include "physics/NeighbourContribution.hpp"
#include "run/CaseSetup.hpp"
#include "run/FaultReport.hpp"
#include "run/OutOfDomain.hpp"
#include "run/SolverCommon.hpp"
#include "run/StopSignal.hpp"
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <iostream>
#include <limits>
#include <optional>

namespace sph {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
}

template <int D> class ParallelTimeLoop {
  public:
    ParallelTimeLoop(const Communicator& comm, const SolverOptions& opt, std::ostream& log, StartPoint start)
        : comm_(comm), opt_(opt), log_(log), start_(std::move(start)) {}

    void run() {
        const auto t0 = Clock::now();
        ParticleSet<D> ps;
        CarriedState<D> carried;
        TimeState ts;
        std::string note;
        collectively(comm_, [&] { setup(ps, carried, ts); });
        const double ghostReach = shareBoundaryGhosts(comm_, settings_, opt_.caseDir, ps);
        makeRankEngine(note);
        // mDBC: a boundary particle's density comes from the fluid in reach of its ghost node, up to
        // ghostReach farther than the particle itself; the halo is that much wider
        exchange_.emplace(comm_, initialBounds(comm_, decomp_, meta_, ps),
                          interactionRadius(settings_.params) + ghostReach);
        exchange_->migrate(ps, &carried); // rank 0 read the whole state: every particle goes to its owner
        engine_->setHaloExchange(&*exchange_);
        engine_->setState(ps, ts);
        engine_->importCarried(carried);
        banner(ps, ts, note);
        const double setupSeconds = seconds(t0);
        fmt::print(log_, "Setup (dictionaries, state, decomposition, engines) = {:.3f} s\n\n", setupSeconds);

        series_.emplace(opt_.caseDir / "VTK" / (caseName(opt_.caseDir) + ".vtk.series"));
        lastGood_ = exchange_->gather(ps);
        lastGoodTs_ = ts;
        if (ts.step == 0)
            collectively(comm_, [&] {
                if (comm_.rank() == 0)
                    writeVtkOnly(lastGood_, ts);
            });
        countInitialFluid(ps);

        const auto& cd = dicts_.control;
        long stepsLeft = cd.maxSteps ? *cd.maxSteps : std::numeric_limits<long>::max();
        const auto loopStart = Clock::now();
        long stepsDone = 0;
        const double simStart = ts.time;
        while (ts.time < cd.endTime - 1e-12 && stepsLeft > 0) {
            const double next =
                std::min(cd.endTime, (std::floor(ts.time / cd.writeInterval + 1e-9) + 1) * cd.writeInterval);
            // Chunks of migrationInterval steps, between which particles migrate (the result does not depend
            // on the chunks: the engine's target stays the write time) and a stop request is seen.
            const auto w0 = Clock::now();
            AdvanceResult r;
            long intervalSteps = 0;
            bool interrupted = false, tooMany = false;
            const long toWriteStep = stepsToWriteStep(cd.writeSteps, ts.step); // a write at a listed step
            for (;;) {
                const long chunk =
                    std::min({stepsLeft, decomp_.migrationInterval, toWriteStep - intervalSteps});
                r = engine_->advance(next, chunk);
                stepsLeft -= r.steps;
                intervalSteps += r.steps;
                sinceRebalance_ += r.steps;
                if (r.fault || r.steps < chunk || stepsLeft <= 0 || intervalSteps >= toWriteStep)
                    break; // fault, landed on next, budget spent, or at a write step
                if (comm_.sum((long long)engine_->fluidOutsideDomain()) > 0) {
                    pull(ps, carried, ts);
                    tooMany = removeOutside(ps, carried, ts);
                    if (tooMany) {
                        interrupted = true;
                        break;
                    }
                }
                if (comm_.max(double(gStopSignal.load(std::memory_order_relaxed))) > 0) {
                    interrupted = true;
                    break;
                }
                redistribute(ps, carried, ts);
            }
            const double advanceSeconds = seconds(w0);
            stepsDone += intervalSteps;
            pull(ps, carried, ts);
            if (r.fault)
                handleFault(ps, ts, r); // throws
            tooMany = removeOutside(ps, carried, ts) || tooMany;
            const int sig = int(comm_.max(double(gStopSignal.load(std::memory_order_relaxed))));
            CarriedState<D> carriedAll;
            ParticleSet<D> all = exchange_->gather(ps, &carried, &carriedAll);
            collectively(comm_, [&] {
                if (comm_.rank() == 0)
                    writeTime(all, carriedAll, ts);
            });
            lastGood_ = std::move(all);
            lastGoodTs_ = ts;
            logWrite(ps, ts, intervalSteps, advanceSeconds, simStart, loopStart, t0);
            if (tooMany)
                throw CollectiveError(logOutOfDomainLimit(log_, removedTotal_, initialFluid_,
                                                          cd.maxOutOfDomainFraction, ts.time));
            if (sig != 0) {
                logSignalStop(log_, sig, ts, interrupted);
                break;
            }
            redistribute(ps, carried, ts);
        }
        const double loopSeconds = seconds(loopStart);
        fmt::print(log_, "Steps = {}  particle-steps/s = {:.4g}  (setup {:.3f} s excluded)\n", stepsDone,
                   loopSeconds > 0 ? double(stepsDone) * double(totalParticles_) / loopSeconds : 0.0,
                   setupSeconds);
        // what migration costs a rank (pull, migrate, setState): with a GPU engine it is a host round trip
        // of every particle, so migrationInterval trades it against the halo's growth
        fmt::print(log_, "Migrations = {}  {:.3f} s (rank 0; included above)\n", redistributions_,
                   redistributeSeconds_);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\nEnd\n", seconds(t0),
                   std::round(seconds(t0)));
    }

  private:
    // Every rank reads the dictionaries and the state's header; rank 0 alone reads the particles.
    void setup(ParticleSet<D>& ps, CarriedState<D>& carried, TimeState& ts) {
        dicts_ = readCaseDictionaries(opt_.caseDir);
        decomp_ = readDecomposeParDict(opt_.caseDir, D, comm_.size());
        const StateHeader h = readStateHeader(start_.stateFile);
        ts = h.time;
        meta_ = h.meta;
        if (comm_.rank() == 0)
            readState<D>(start_.stateFile, ps, ts, meta_, &carried);
        settings_ = makeEngineSettings<D>(dicts_, meta_);
        if (ts.deltaT <= 0)
            ts.deltaT = dicts_.control.deltaT;
    }

    // One engine per rank, the same kind on every rank: CUDA (one GPU per rank, localRank % GPUs on the node)
    // when asked for or, with auto, when every rank has a usable device; the CPU engine otherwise.
    // Collective, and outside setup, where a rank that failed alone would leave the others waiting here.
    void makeRankEngine(std::string& note) {
        const EngineChoice choice = opt_.engine ? *opt_.engine : dicts_.control.engine;
        std::string why, device;
        bool gpu = false;
        if (choice != EngineChoice::cpu) {
            device = selectCudaDeviceForRank(comm_.localRank());
            gpu = cudaEngineAvailable(why);
        }
        const bool gpuEverywhere = comm_.min(gpu ? 1.0 : 0.0) > 0;
        collectively(comm_, [&] {
            if (choice == EngineChoice::cuda && !gpuEverywhere)
                throw Error("engine cuda requested with -parallel but " +
                            (gpu ? std::string("another rank has no usable CUDA device") : why));
            if (choice == EngineChoice::automatic && !gpuEverywhere)
                note += "engine auto: not every rank has a usable CUDA device (" +
                        (gpu ? std::string("another rank has none") : why) +
                        "); the CPU engine on every rank\n";
            const bool cuda = choice != EngineChoice::cpu && gpuEverywhere;
            if (cuda && comm_.rank() == 0)
                note += "engine cuda: one GPU per rank (rank 0: " + device + ")\n";
            engine_ = makeEngine<D>(cuda ? EngineChoice::cuda : EngineChoice::cpu, settings_, note);
            if (cuda && !decomp_.migrationIntervalGiven)
                decomp_.migrationInterval = kGpuMigrationInterval;
        });
    }

    // The engine's owned particles (and carried rates) back into ps, without the halo behind them.
    void pull(ParticleSet<D>& ps, CarriedState<D>& carried, TimeState& ts) {
        engine_->getState(ps, ts);
        ps.resize(exchange_->owned());
        carried = engine_->exportCarried();
        if (!carried.empty())
            carried.resize(exchange_->owned());
    }

    // Migration across the slab bounds, after moving them when method balanced is due.
    void redistribute(ParticleSet<D>& ps, CarriedState<D>& carried, TimeState& ts) {
        const auto r0 = Clock::now();
        pull(ps, carried, ts);
        if (decomp_.method == DecompositionMethod::balanced && sinceRebalance_ >= decomp_.rebalanceInterval) {
            exchange_->setBounds(balancedBounds(comm_, decomp_.axis, ps));
            sinceRebalance_ = 0;
            ++rebalances_;
        }
        migrated_ += comm_.sum((long long)exchange_->migrate(ps, &carried));
        engine_->setState(ps, ts);
        engine_->importCarried(carried);
        ++redistributions_;
        redistributeSeconds_ += seconds(r0);
    }

    // Removes the fluid outside the domain on every rank (and restarts the engines on what is left); rank 0
    // logs as the serial run does, from the gathered state. Returns whether more than maxOutOfDomainFraction
    // of the initial fluid has now left.
    bool removeOutside(ParticleSet<D>& ps, CarriedState<D>& carried, const TimeState& ts) {
        std::size_t outside = 0;
        if (hasDomain<D>(meta_))
            for (std::size_t i = 0; i < ps.size(); ++i) {
                double x[D];
                for (int k = 0; k < D; ++k)
                    x[k] = ps.x[k][i];
                outside += ps.kind[i] == ParticleKind::fluid &&
                           outsideDomain<D>(meta_.domainMin.data(), meta_.domainMax.data(), x);
            }
        if (comm_.sum((long long)outside) == 0)
            return tooManyRemoved();
        ParticleSet<D> all = exchange_->gather(ps);
        if (comm_.rank() == 0) {
            CarriedState<D> none;
            std::size_t total = removedTotal_; // the log's running count; removedTotal_ is summed below
            removeFluidOutsideDomain<D>(all, none, meta_, ts.time, total, log_);
        }
        std::size_t mine = 0;
        NullBuffer nb;
        std::ostream quiet(&nb);
        const std::size_t removed = removeFluidOutsideDomain<D>(ps, carried, meta_, ts.time, mine, quiet);
        removedTotal_ += std::size_t(comm_.sum((long long)removed));
        exchange_->setOwned(ps.size());
        engine_->setState(ps, ts);
        engine_->importCarried(carried);
        return tooManyRemoved();
    }

    bool tooManyRemoved() const {
        return double(removedTotal_) > dicts_.control.maxOutOfDomainFraction * double(initialFluid_);
    }

    // As the serial solver: the fluid of 0/ is the reference; particles missing from the start state were
    // removed by earlier runs.
    void countInitialFluid(const ParticleSet<D>& ps) {
        totalParticles_ = std::size_t(comm_.sum((long long)ps.size()));
        const std::size_t fluid = std::size_t(comm_.sum((long long)ps.countKind(ParticleKind::fluid)));
        const std::size_t before = removedBeforeThisRun(opt_.caseDir, totalParticles_);
        initialFluid_ = fluid + before;
        removedTotal_ = before;
    }

    [[noreturn]] void handleFault(const ParticleSet<D>& ps, const TimeState& ts, AdvanceResult r) {
        // Only the ranks that found the fault know what it is (the others read "on another rank"): the
        // report names the lowest such rank's.
        const bool found = r.faultMessage != kFaultOnAnotherRank;
        const double source = comm_.min(found ? double(comm_.rank()) : 1e300);
        if (source < 1e300)
            comm_.broadcast(r.faultMessage, int(source));
        const ParticleSet<D> bad = exchange_->gather(ps);
        std::string message;
        if (comm_.rank() == 0) {
            try {
                reportFault<D>({opt_.caseDir, &settings_, &meta_, &lastGood_, lastGoodTs_, &bad, ts, r},
                               log_);
            } catch (const std::exception& e) {
                message = e.what();
            }
        }
        comm_.broadcast(message, 0);
        throw CollectiveError(message);
    }

    void writeVtkOnly(const ParticleSet<D>& all, const TimeState& ts) {
        writeVtkFrame<D>(opt_.caseDir, all, settings_.params.eos, dicts_.control.writeFormat, ts, *series_);
    }

    void writeTime(const ParticleSet<D>& all, const CarriedState<D>& carried, const TimeState& ts) {
        writeState<D>(opt_.caseDir / timeName(ts.time) / kStateFileName, all, ts, meta_, &carried);
        writeVtkOnly(all, ts);
    }

    void banner(const ParticleSet<D>& ps, const TimeState& ts, const std::string& note) {
        const long long fluid = comm_.sum((long long)ps.countKind(ParticleKind::fluid));
        const long long total = comm_.sum((long long)ps.size());
        logBannerHead(log_, D, true, opt_.caseDir, start_, ts, note);
        fmt::print(log_, "Engine     : {} on each of {} MPI ranks\n", engine_->name(), comm_.size());
        fmt::print(log_, "Particles  : {} fluid, {} boundary, {} total\n", fluid, total - fluid, total);
        fmt::print(log_, "Decompose  : {} slabs along {}, method {}, migration every {} steps{}\n",
                   comm_.size(), axisName(decomp_.axis),
                   decomp_.method == DecompositionMethod::simple ? "simple" : "balanced",
                   fmt::format("{}{}", decomp_.migrationInterval,
                               decomp_.migrationIntervalGiven ? "" : " (the default for this engine)"),
                   decomp_.method == DecompositionMethod::balanced
                       ? fmt::format(", bounds moved every {} steps", decomp_.rebalanceInterval)
                       : std::string());
        logSubdomains(ps);
        logPhysics(log_, settings_.params);
    }

    void logSubdomains(const ParticleSet<D>& ps) {
        const auto fluid = comm_.allgather((long long)ps.countKind(ParticleKind::fluid));
        const auto owned = comm_.allgather((long long)ps.size());
        const auto halo = comm_.allgather((long long)exchange_->haloSize());
        fmt::print(log_,
                   "Subdomains : fluid per rank [{}] (imbalance {:.1f} %), particles [{}], halo [{}], "
                   "bounds {} = [{:.6g}]\n",
                   fmt::join(fluid, ", "), 100 * countImbalance(fluid), fmt::join(owned, ", "),
                   fmt::join(halo, ", "), axisName(decomp_.axis), fmt::join(exchange_->bounds().cuts, ", "));
    }

    void logWrite(const ParticleSet<D>& ps, const TimeState& ts, long intervalSteps, double advanceSeconds,
                  double simStart, Clock::time_point loopStart, Clock::time_point t0) {
        const auto& cd = dicts_.control;
        totalParticles_ = std::size_t(comm_.sum((long long)ps.size()));
        const Diagnostics dg = globalDiagnostics(comm_, ps, settings_.params.g); // collective: every rank
        logWriteTime(
            log_, ts,
            {intervalSteps, totalParticles_, advanceSeconds, simStart, cd.endTime, seconds(loopStart)}, dg);
        logSubdomains(ps);
        fmt::print(log_, "Migrated   : {} particles in all, bounds moved {} times\n", migrated_, rebalances_);
        fmt::print(log_, "ExecutionTime = {:.3f} s  ClockTime = {:.0f} s\n\n", seconds(t0),
                   std::round(seconds(t0)));
        log_.flush();
    }

    const Communicator& comm_;
    const SolverOptions& opt_;
    std::ostream& log_;
    StartPoint start_;
    CaseDictionaries dicts_;
    DecomposeParDict decomp_;
    CaseMeta meta_;
    EngineSettings<D> settings_;
    std::unique_ptr<Engine<D>> engine_;
    std::optional<DomainExchange<D>> exchange_;
    std::optional<VtkSeries> series_;
    ParticleSet<D> lastGood_; // rank 0: the state of the latest time directory
    TimeState lastGoodTs_;
    std::size_t initialFluid_ = 0, removedTotal_ = 0, totalParticles_ = 0;
    long sinceRebalance_ = 0;
    long long migrated_ = 0, rebalances_ = 0;
    long long redistributions_ = 0;
    double redistributeSeconds_ = 0;
};

} // namespace

void runParallelSolver(const SolverOptions& opt, std::ostream& log) {
    MpiSession session;
    const Communicator comm;
    NullBuffer nb;
    std::ostream quiet(&nb);
    std::ostream& out = comm.rank() == 0 ? log : quiet;
    std::string failure;
    try {
        StopSignalGuard guard(opt.handleSignals);
        StartPoint start;
        int dimension = 0;
        collectively(comm, [&] {
            if (!fs::is_directory(opt.caseDir))
                throw Error("case directory " + opt.caseDir.string() + " does not exist");
            const ControlDict cd =
                readCaseDictionaries(opt.caseDir).control; // every dictionary, before any work
            if (cd.probeInterval > 0) // the samples would need the ranks' particles gathered at every one
                throw Error((opt.caseDir / "system" / "controlDict").string() +
                            ": probeInterval: run-time probes are not available with -parallel yet; set "
                            "probeInterval 0 and run the probes utility on the written times");
            start = findStart(opt.caseDir, cd.startFrom);
            dimension = readStateHeader(start.stateFile).dimension;
        });
        if (dimension == 2)
            ParallelTimeLoop<2>(comm, opt, out, start).run();
        else
            ParallelTimeLoop<3>(comm, opt, out, start).run();
    } catch (const CollectiveError& e) {
        failure = e.what(); // every rank has it: thrown from rank 0 once MPI is finalised
    } catch (const std::exception& e) {
        std::cerr << "\n--> sphFoam FATAL ERROR (sphFoam -parallel, rank " << comm.rank() << ")\n    "
                  << e.what() << "\n"
                  << std::endl;
        abortAllRanks(1);
    }
    if (!failure.empty() && comm.rank() == 0)
        throw Error(failure);
}

} // namespace sph
