// The clipped cell traversal of the CUDA engine (CellTraversal.cuh, bench/NOTES.md v8): visiting only the
// stencil rows within reach, each clipped to the chord, leaves out candidates whose pair terms are exactly
// zero, so N steps with it equal N steps over the full stencil (SPHFOAM_FULL_STENCIL=1) bit for bit, in 2D
// and 3D, at every cells-per-reach setting. Each test skips, with the reason printed, where no CUDA device is
// usable.
#include "../common/GpuTestSupport.hpp"
#include <cstdlib>
#include <gtest/gtest.h>

using namespace sph;

namespace {

// Sets an environment variable for the lifetime of the object (the engine reads it at construction).
class ScopedEnv {
  public:
    ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
    ~ScopedEnv() { ::unsetenv(name_); }

  private:
    const char* name_;
};

template <int D> test::EngineRun<D> run(const test::LoadedCase<D>& c, long steps, bool full, const char* R) {
    ScopedEnv r("SPHFOAM_CELLS_PER_REACH", R);
    ScopedEnv f("SPHFOAM_FULL_STENCIL", full ? "1" : "0");
    return test::runSteps<D>(EngineChoice::cuda, c, steps);
}

template <int D> void expectIdentical(const test::EngineRun<D>& a, const test::EngineRun<D>& b) {
    ASSERT_EQ(a.ps.size(), b.ps.size());
    for (int d = 0; d < D; ++d) {
        EXPECT_EQ(a.ps.x[d], b.ps.x[d]) << "x" << d;
        EXPECT_EQ(a.ps.v[d], b.ps.v[d]) << "v" << d;
    }
    EXPECT_EQ(a.ps.rho, b.ps.rho);
    EXPECT_EQ(a.ps.e, b.ps.e);
    EXPECT_EQ(a.ts.time, b.ts.time);
}

} // namespace

TEST(CudaStencil, ClippedRowsEqualTheFullStencil2D) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<2>(test::sourceDir() / "cases/damBreakObstacle");
    for (const char* R : {"1", "2", "3"}) {
        SCOPED_TRACE(std::string("cells per reach ") + R);
        expectIdentical(run<2>(c, 300, false, R), run<2>(c, 300, true, R));
    }
}

TEST(CudaStencil, ClippedRowsEqualTheFullStencil3D) {
    SPH_REQUIRE_GPU();
    auto c = test::loadCase<3>(test::sourceDir() / "tests/data/damBreak3DSmall");
    for (const char* R : {"2", "3"}) {
        SCOPED_TRACE(std::string("cells per reach ") + R);
        expectIdentical(run<3>(c, 150, false, R), run<3>(c, 150, true, R));
    }
}
