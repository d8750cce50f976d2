// Sets the OpenMP thread count for a scope. Tests of small cases use one thread: the CPU engine's results do
// not depend on the thread count (bit-identical, see CpuEngine.DeterministicAcrossRunsAndThreadCounts), and
// on a shared 2-core machine the barrier waits of an oversubscribed team made 2-thread runs 3-8 times slower
// than serial ones at 0.4k-5k particles.
#pragma once

#include <omp.h>

namespace sph::test {

struct ThreadCount {
    int saved;
    explicit ThreadCount(int n) : saved(omp_get_max_threads()) { omp_set_num_threads(n); }
    ~ThreadCount() { omp_set_num_threads(saved); }
    ThreadCount(const ThreadCount&) = delete;
    ThreadCount& operator=(const ThreadCount&) = delete;
};

} // namespace sph::test
