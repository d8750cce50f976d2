// core/CompensatedSum.hpp: the error-free addition behind the CUDA engine's float positions (bench/NOTES.md
// v16). Float arithmetic on the host, the same as on the device.
#include "core/CompensatedSum.hpp"
#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace sph;

TEST(CompensatedSum, TwoSumIsExact) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> big(-4.f, 4.f);
    std::uniform_real_distribution<float> scale(-30.f, 5.f);
    for (int n = 0; n < 100000; ++n) {
        // operands of every relative size, including |b| > |a| (coordinates near 0)
        const float a = big(rng), b = big(rng) * std::exp2(scale(rng));
        const SumAndError<float> r = twoSum(a, b);
        EXPECT_EQ(r.sum, a + b);
        // float + float fits in a double exactly: the error term restores the exact sum
        ASSERT_EQ(double(r.sum) + double(r.error), double(a) + double(b)) << a << " + " << b;
    }
}

// A coordinate at 0.5 m advanced by 1e-8 m a step (1e-4 m/s at dt = 1e-4 s), less than half the float
// spacing there (3e-8 m): the plain update never moves; the compensated one moves by the sum of the steps.
TEST(CompensatedSum, SlowMotionAccumulatesWherePlainFloatStalls) {
    Vec<2, float> plain{{0.5f, -0.25f}}, hi = plain, lo = Vec<2, float>::zero();
    const Vec<2, float> dx{{1e-8f, -7e-9f}};
    const int steps = 100000;
    for (int s = 0; s < steps; ++s) {
        plain = plain + dx;
        hi = compensatedAdd(hi, lo, dx);
    }
    EXPECT_EQ(plain[0], 0.5f) << "the plain float update was expected to stall";
    for (int k = 0; k < 2; ++k) {
        const double exact = (k == 0 ? 0.5 : -0.25) + double(steps) * double(dx[k]);
        // only the rounding of dx + lo remains, at most 2^-24 (|dx| + ulp(hi) / 2) a step: 2.4e-10 m here,
        // against the 1e-3 m the plain update loses
        const double bound = steps * std::ldexp(1.0, -24) * (std::abs(dx[k]) + 3e-8);
        EXPECT_NEAR(double(hi[k]) + double(lo[k]), exact, bound) << "axis " << k;
        EXPECT_LE(std::abs(lo[k]), 0.5f * std::abs(std::nextafter(hi[k], 2.f * hi[k]) - hi[k]))
            << "lo stays below half a float spacing of hi";
    }
}
