// The asynchronous output of the CUDA engine (issue 3, CudaStateCapture.cu): a state captured at a write time
// and collected after the engine has gone on (or has been destroyed) is the state of that moment, bit for bit
// the one getState gives then; the engine's further steps are unchanged by the capture. Each test skips, with
// the reason printed, where no CUDA device is usable.
#include "../common/GpuTestSupport.hpp"
#include <gtest/gtest.h>
#include <thread>

using namespace sph;

namespace {

std::unique_ptr<Engine<2>> startEngine(const test::LoadedCase<2>& c) {
    std::string log;
    auto e = makeEngine<2>(EngineChoice::cuda, c.settings, log);
    EXPECT_EQ(e->name(), "cuda");
    TimeState ts0;
    ts0.deltaT = c.settings.deltaT;
    e->setState(c.particles, ts0);
    return e;
}

void advanceBy(Engine<2>& e, long steps) {
    const AdvanceResult r = e.advance(1e9, steps);
    ASSERT_FALSE(r.fault) << r.faultMessage;
    ASSERT_EQ(r.steps, steps);
}

void expectSameState(const ParticleSet<2>& a, const ParticleSet<2>& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.m, b.m);
    for (int d = 0; d < 2; ++d) {
        EXPECT_EQ(a.x[d], b.x[d]) << "x" << d;
        EXPECT_EQ(a.v[d], b.v[d]) << "v" << d;
    }
    EXPECT_EQ(a.rho, b.rho);
    EXPECT_EQ(a.e, b.e);
}

} // namespace

TEST(CudaCapture, CollectedLaterIsTheStateOfTheCapture) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    auto e = startEngine(c);
    advanceBy(*e, 40);
    ParticleSet<2> now;
    TimeState tsNow;
    e->getState(now, tsNow);
    auto cap = e->captureState();
    EXPECT_EQ(cap->timeState().step, tsNow.step);
    EXPECT_EQ(cap->timeState().time, tsNow.time);
    advanceBy(*e, 60); // the engine goes on before the capture is collected
    ParticleSet<2> got;
    std::thread writer([&] { cap->collect(got); }); // collected on another thread, as the solver does
    writer.join();
    expectSameState(got, now);
    EXPECT_THROW(cap->collect(got), Error);
}

TEST(CudaCapture, TheCaptureChangesNoLaterStep) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    auto plain = startEngine(c);
    advanceBy(*plain, 100);
    auto captured = startEngine(c);
    for (int k = 0; k < 4; ++k) { // four captures one after another, the buffers reused each time
        advanceBy(*captured, 25);
        ParticleSet<2> now, got;
        TimeState ts;
        captured->getState(now, ts);
        auto cap = captured->captureState();
        cap->collect(got);
        SCOPED_TRACE("capture " + std::to_string(k));
        expectSameState(got, now);
    }
    ParticleSet<2> a, b;
    TimeState ta, tb;
    plain->getState(a, ta);
    captured->getState(b, tb);
    EXPECT_EQ(ta.step, tb.step);
    expectSameState(a, b);
}

TEST(CudaCapture, OutlivesItsEngine) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    auto e = startEngine(c);
    advanceBy(*e, 30);
    ParticleSet<2> at30, at50;
    TimeState ts;
    e->getState(at30, ts);
    auto first = e->captureState();
    advanceBy(*e, 20);
    e->getState(at50, ts);
    auto second = e->captureState(); // the first still holds its buffers: the second gets its own
    e.reset();
    ParticleSet<2> a, b;
    second->collect(b);
    first->collect(a);
    expectSameState(a, at30);
    expectSameState(b, at50);
}
