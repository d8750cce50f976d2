#pragma once
// SIGINT/SIGTERM handling of the solver: the handler only sets an atomic flag, which the time loop polls
// between advance chunks to write the current time and stop cleanly (OpenFOAM's writeNow).
#include <atomic>
#include <csignal>
#include <string>

namespace sph {

// Set by the SIGINT/SIGTERM handler (or requestSolverStop); a lock-free atomic is async-signal-safe.
extern std::atomic<int> gStopSignal;
extern "C" void onStopSignal(int sig);

std::string signalName(int sig);

// Installs the stop handler for SIGINT and SIGTERM for the lifetime of the object and restores the previous
// handlers after. SA_RESETHAND: a second signal gets the default action, so a second Ctrl-C still kills a run
// that hangs in a write. SA_RESTART: interrupted file writes are resumed rather than failed.
class StopSignalGuard {
  public:
    explicit StopSignalGuard(bool install) : installed_(install) {
        if (!installed_) return;
        struct sigaction sa {};
        sa.sa_handler = onStopSignal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESTART | SA_RESETHAND;
        sigaction(SIGINT, &sa, &oldInt_);
        sigaction(SIGTERM, &sa, &oldTerm_);
    }
    ~StopSignalGuard() {
        if (installed_) {
            sigaction(SIGINT, &oldInt_, nullptr);
            sigaction(SIGTERM, &oldTerm_, nullptr);
        }
        gStopSignal.store(0); // a request is consumed by the run it stopped (or that ended anyway)
    }
    StopSignalGuard(const StopSignalGuard&) = delete;
    StopSignalGuard& operator=(const StopSignalGuard&) = delete;

  private:
    bool installed_;
    struct sigaction oldInt_ {}, oldTerm_ {};
};


} // namespace sph
