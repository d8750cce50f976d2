#pragma once
// Run-time probes (controlDict probeInterval > 0): sphFoam reads system/probesDict's probes during the run,
// at the end of the first step at or after each multiple of probeInterval (and at the start time), and
// appends one row per sample to postProcessing/runTimeProbes/<startTime>/p, pWall and height, in the probes
// utility's format, through the same ProbeSampler. The step size is never shortened for a sample: a run with
// them takes the same steps as one without; the sample times are the step ends, written in the first column.
// No time window is applied (the rows are the raw readings); the probesDict's timeWindow applies to the
// probes utility's output only.
//
// Why: the probes utility reads the written times only, and dense writes cost a large run more time in the
// writer than in the steps (damBreak3D, 1.15M particles, writes every 2.5 ms: 95 of 126 s waiting for the
// writer, bench/RESULTS.md), while the validation's plateau means and arrival times want millisecond
// sampling. A sample is a state capture (the CUDA engine: a device-side copy, downloaded on a second stream);
// a worker thread keeps the particles near the probes and reads them while the engine goes on. OpenFOAM's
// probes function object and DualSPHysics' gauges likewise sample during the run.
#include "engines/Engine.hpp"
#include "post/ProbeSampler.hpp"
#include "run/CaseSetup.hpp"

#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <string>
#include <vector>

namespace sph {

template <int D> class RunTimeProbes {
  public:
    // Reads system/probesDict, creates the output files (replacing those of an earlier run from the same
    // start time) and takes the first sample, of the start state.
    RunTimeProbes(const std::filesystem::path& caseDir, const CaseDictionaries& dicts,
                  const EngineSettings<D>& settings, const CaseMeta& meta, const ParticleSet<D>& start,
                  const TimeState& ts);
    ~RunTimeProbes(); // waits for a sample in flight (finish() reports its error; a destructor cannot)
    RunTimeProbes(const RunTimeProbes&) = delete;
    RunTimeProbes& operator=(const RunTimeProbes&) = delete;

    // s, the next sample is due at the first step end at or after it: the engine's advance stops there
    // (Engine::advance's tStop)
    double nextTime() const { return next_; }
    bool due(double t) const;
    // Samples the engine's state now: waits for the previous sample (rethrowing its error), takes a capture
    // and reads it on the worker thread. So at most one probe capture is held besides the writer's.
    void sample(Engine<D>& engine);
    // Waits for the sample in flight; rethrows its error.
    void finish();
    // One log line: samples, interval, files, and what they cost the time loop.
    std::string summary() const;

  private:
    void append(double time, const ProbeReadings& r); // one row in each file, flushed

    double interval_;
    double next_ = 0;
    std::filesystem::path shownDir_; // postProcessing/runTimeProbes/<startTime>, for the log
    std::filesystem::path dir_;      // the same in the case directory
    ProbeSampler<D> sampler_;
    struct File {
        std::filesystem::path path;
        std::ofstream os;
    };
    std::vector<File> files_;      // p, pWall, height: those probesDict has probes for
    std::future<double> inFlight_; // the worker's sample: its seconds of work
    ParticleSet<D> scratch_;       // the worker's copy of the captured state, reused
    long samples_ = 0;
    double captureSeconds_ = 0; // s, time-loop thread: taking the captures
    double waitSeconds_ = 0;    // s, time-loop thread: waiting for the previous sample
    double workSeconds_ = 0;    // s, worker thread: collecting, selecting and reading the samples
};

} // namespace sph
