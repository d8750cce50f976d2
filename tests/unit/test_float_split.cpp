// core/FloatSplit.hpp: a double as the nearest float plus a float remainder, on the host. The loop below has
// the shape of the CUDA engine's setState (an OpenMP loop over particles filling float rows), the shape in
// which g++ 12.2 dropped the rounding of a plain float(x - double(float(x))) and gave lo = 0 (session 19).
#include "core/FloatSplit.hpp"
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace sph;

namespace {

struct Row4 {
    float x, y, z, w;
};
struct Row2 {
    float x, y;
};

// Positions of a 2D set, split as setState splits them: hi rows and lo rows, with a pressure-like power in
// the fourth column (setState's equation of state), which keeps g++ from vectorising the loop across
// particles: its scalar form, and the remainder iterations of a vectorised one, are where the rounding was
// dropped.
void splitRows(const std::vector<double> (&x)[2], std::vector<Row4>& hiRows, std::vector<Row2>& loRows) {
    const long long n = (long long)x[0].size();
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < n; ++i) {
        float hi[3] = {0, 0, 0}, lo[3] = {0, 0, 0};
        for (int k = 0; k < 2; ++k) {
            const FloatSplit s = splitToFloat(x[k][i]);
            hi[k] = s.hi;
            lo[k] = s.lo;
        }
        loRows[i] = {lo[0], lo[1]};
        hiRows[i] = {hi[0], hi[1], hi[2], std::pow(1.f + 1e-3f * hi[1], 7.f)};
    }
}

} // namespace

TEST(FloatSplit, HiIsTheNearestFloatAndHiPlusLoHoldsTheDouble) {
    std::mt19937_64 rng(19);
    std::uniform_real_distribution<double> u(-0.2, 1.2); // a tank's coordinates, m
    // a few particles (fewer than the threads: remainder iterations only) up to many
    for (const std::size_t n : {1u, 3u, 7u, 100u, 20000u}) {
        std::vector<double> x[2];
        for (auto& c : x) {
            c.resize(n);
            for (double& v : c)
                v = u(rng);
        }
        std::vector<Row4> hiRows(n);
        std::vector<Row2> loRows(n);
        splitRows(x, hiRows, loRows);
        std::size_t nonzeroLo = 0;
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 2; ++k) {
                const double v = x[k][i];
                const float hi = k == 0 ? hiRows[i].x : hiRows[i].y, lo = k == 0 ? loRows[i].x : loRows[i].y;
                // nearest: no float lies closer to v than hi
                const double gap = std::abs(v - double(hi));
                ASSERT_LE(gap, std::abs(v - double(std::nextafter(hi, 2.f)))) << v;
                ASSERT_LE(gap, std::abs(v - double(std::nextafter(hi, -2.f)))) << v;
                // hi + lo: v to the rounding of lo, half an ulp of lo (2^-25 |lo| <= 2^-49 |v|)
                ASSERT_LE(std::abs(double(hi) + double(lo) - v), std::ldexp(std::abs(v), -48))
                    << v << " (n = " << n << ")";
                nonzeroLo += lo != 0.f;
            }
        // random doubles are almost never floats: a remainder of zero is the dropped rounding
        EXPECT_EQ(nonzeroLo, 2 * n) << "n = " << n;
    }
}

TEST(FloatSplit, RoundedToFloatIsTheNearestFloatWidened) {
    for (double v : {0.1, 0.5123456789012345, -1.0 / 3.0, 1e-9, 3.3e4})
        EXPECT_EQ(roundedToFloat(v), double(float(v))) << v;
    EXPECT_NE(roundedToFloat(0.1), 0.1);
}
