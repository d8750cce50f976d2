#include "run/RunTimeProbes.hpp"

#include "case/ResolveTait.hpp"
#include "core/Error.hpp"
#include "io/TimeDirectories.hpp"
#include "post/PostUtility.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace sph {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
}

// The sample tolerance: a time this close below a sample time has reached it (as the engines' stop test).
double tolerance(double t) {
    return 1e-12 * std::max(1.0, std::abs(t));
}

// The first multiple of interval that t has not reached (a sample at t itself is the one just taken). With
// the same tolerance as due() and the engines' stop: a time a hair below a multiple has reached it, and the
// next sample must lie beyond, or the engine would stop at once again, with no step.
double multipleAfter(double t, double interval) {
    double k = std::floor(t / interval) + 1;
    while (t >= k * interval - tolerance(k * interval))
        k += 1;
    return k * interval;
}

} // namespace

template <int D>
RunTimeProbes<D>::RunTimeProbes(const std::filesystem::path& caseDir, const CaseDictionaries& dicts,
                                const EngineSettings<D>& settings, const CaseMeta& meta,
                                const ParticleSet<D>& start, const TimeState& ts)
    : interval_(dicts.control.probeInterval),
      shownDir_(std::filesystem::path("postProcessing") / "runTimeProbes" / timeName(ts.time)),
      dir_(caseDir / shownDir_),
      sampler_(readProbesSettings(caseDir), resolveTait(dicts.transport, dicts.gravity, meta), meta,
               settings.params, start) {
    if (!(interval_ > 0))
        throw Error("internal: run-time probes without a positive controlDict probeInterval");
    if (sampler_.empty())
        throw Error(fmt::format("controlDict probeInterval {:g} s: {} lists no probes to sample", interval_,
                                (caseDir / "system" / "probesDict").string()));
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec)
        throw Error("cannot create " + dir_.string() + ": " + ec.message());
    const std::string timeNote = fmt::format(
        "time averaging: none; sampled by sphFoam during the run at the end of the first step at or after "
        "each multiple of probeInterval = {:g} s (the step is not shortened; the first column is the step's "
        "time)",
        interval_);
    const auto open = [&](const char* name, const std::vector<Point3>& positions,
                          const std::vector<std::string>& notes) {
        File f{dir_ / name, {}};
        f.os.open(f.path, std::ios::out | std::ios::trunc);
        f.os << probesTableHeader(positions, notes);
        f.os.flush();
        if (!f.os)
            throw Error("cannot write " + f.path.string());
        files_.push_back(std::move(f));
    };
    const auto& s = sampler_.settings();
    if (!s.points.pressureProbes.empty())
        open("p", sampler_.pressurePositions(), sampler_.pressureNotes(timeNote));
    if (!s.wallProbes.empty())
        open("pWall", sampler_.wallPositions(), sampler_.wallNotes(timeNote));
    if (!sampler_.gaugePositions().empty())
        open("height", sampler_.gaugePositions(), sampler_.heightNotes(timeNote));
    append(ts.time, sampler_.sample(sampler_.nearProbes(start)));
    ++samples_;
    next_ = multipleAfter(ts.time, interval_);
}

template <int D> RunTimeProbes<D>::~RunTimeProbes() {
    if (inFlight_.valid())
        inFlight_.wait();
}

template <int D> bool RunTimeProbes<D>::due(double t) const {
    return t >= next_ - tolerance(next_);
}

template <int D> void RunTimeProbes<D>::sample(Engine<D>& engine) {
    const auto w0 = Clock::now();
    finish();
    waitSeconds_ += secondsSince(w0);
    const auto k0 = Clock::now();
    std::unique_ptr<StateCapture<D>> capture = engine.captureState();
    captureSeconds_ += secondsSince(k0);
    const double t = capture->timeState().time;
    next_ = multipleAfter(t, interval_);
    inFlight_ = std::async(std::launch::async, [this, cap = std::move(capture), t]() mutable {
        const auto c0 = Clock::now();
        // Into the same set every time: its arrays keep their memory, so a collect copies into pages already
        // touched instead of faulting in ~100 MB anew (1.15M particles).
        cap->collect(scratch_);
        cap.reset(); // the engine may reuse the capture's buffers
        append(t, sampler_.sample(sampler_.nearProbes(scratch_)));
        return secondsSince(c0);
    });
    ++samples_;
}

template <int D> void RunTimeProbes<D>::finish() {
    if (inFlight_.valid())
        workSeconds_ += inFlight_.get();
}

template <int D> void RunTimeProbes<D>::append(double time, const ProbeReadings& r) {
    for (auto& f : files_) {
        const std::string name = f.path.filename().string();
        const auto& values = name == "p" ? r.p : name == "pWall" ? r.pWall : r.height;
        f.os << probesTableRow(time, values);
        f.os.flush(); // followed with tail -f, and complete up to the last sample should the run fail
        if (!f.os)
            throw Error("cannot write " + f.path.string() + " (disk full?)");
    }
}

template <int D> std::string RunTimeProbes<D>::summary() const {
    std::string files;
    for (const auto& f : files_)
        files += (files.empty() ? "" : ", ") + f.path.filename().string();
    return fmt::format("Probes = {} samples every {:g} s in {} ({}): capture {:.3f} s, waiting for the "
                       "sampler {:.3f} s, sampler thread {:.3f} s",
                       samples_, interval_, shownDir_.string(), files, captureSeconds_, waitSeconds_,
                       workSeconds_);
}

template class RunTimeProbes<2>;
template class RunTimeProbes<3>;

} // namespace sph
