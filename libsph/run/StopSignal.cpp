#include "run/StopSignal.hpp"
#include "run/Solver.hpp"
#include <fmt/format.h>

namespace sph {

std::atomic<int> gStopSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void onStopSignal(int sig) { gStopSignal.store(sig, std::memory_order_relaxed); }

std::string signalName(int sig) {
    return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : fmt::format("signal {}", sig);
}

void requestSolverStop(int signal) { gStopSignal.store(signal == 0 ? SIGTERM : signal); }

} // namespace sph
