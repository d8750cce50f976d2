#pragma once
// What the GPU tests share: the skip (with its printed reason) where no CUDA device is usable, and a run of N
// steps of a loaded case on a chosen engine.
#include "CaseFixture.hpp"
#include <cstdlib>
#include <gtest/gtest.h>
#include <optional>
#include <string>

#define SPH_REQUIRE_GPU()                                                                                    \
    do {                                                                                                     \
        std::string why;                                                                                     \
        if (!sph::cudaEngineAvailable(why))                                                                  \
            GTEST_SKIP() << "no usable CUDA device: " << why;                                                \
    } while (0)

namespace sph::test {

// Sets an environment variable for the lifetime of the object and then restores it (the engine reads it at
// construction).
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name))
            old_ = old;
        ::setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (old_)
            ::setenv(name_, old_->c_str(), 1);
        else
            ::unsetenv(name_);
    }

  private:
    const char* name_;
    std::optional<std::string> old_;
};

template <int D> struct EngineRun {
    ParticleSet<D> ps;
    TimeState ts;
    Diagnostics dg;
    double bytesPerParticle = 0; // the engine's device (or host) memory per particle
};

// steps steps of c from its seeded state on engine which, checked for faults and for the step count.
template <int D> EngineRun<D> runSteps(EngineChoice which, const LoadedCase<D>& c, long steps) {
    std::string log;
    auto engine = makeEngine<D>(which, c.settings, log);
    TimeState ts0;
    ts0.deltaT = c.settings.deltaT;
    engine->setState(c.particles, ts0);
    AdvanceResult r = engine->advance(1e9, steps);
    EXPECT_FALSE(r.fault) << r.faultMessage;
    EXPECT_EQ(r.steps, steps);
    EngineRun<D> out;
    engine->getState(out.ps, out.ts);
    out.dg = engine->diagnostics();
    out.bytesPerParticle = engine->bytesPerParticle();
    return out;
}

} // namespace sph::test
