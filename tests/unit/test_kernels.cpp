// Smoothing kernels: normalisation, positivity, compact support, the gradient factor F (grad_i W_ij = F r_ij)
// against a finite difference of W, and the antisymmetry of the gradient.
#include "core/Vec.hpp"
#include "physics/Kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

using namespace sph;

namespace {

const KernelType kAllKernels[] = {KernelType::gaussian, KernelType::wendlandC2, KernelType::cubicSpline};
const double kSmoothingLengths[] = {1.0, 0.065, 0.1625, 0.013, 2.7};

std::string kernelName(KernelType k) {
    switch (k) {
    case KernelType::gaussian: return "gaussian";
    case KernelType::wendlandC2: return "wendlandC2";
    default: return "cubicSpline";
    }
}

// int_0^R W(r) S_D(r) dr with S_2 = 2 pi r, S_3 = 4 pi r^2, by the composite midpoint rule (never evaluates
// the end point, where the truncated Gaussian jumps).
template <int D> double radialIntegral(const KernelParams<double>& k, int n) {
    const double R = k.radius, dr = R / n;
    double s = 0;
    for (int i = 0; i < n; ++i) {
        const double r = (i + 0.5) * dr;
        const double shell = D == 2 ? 2 * kPi * r : 4 * kPi * r * r;
        s += evalKernel(k, r * r).W * shell * dr;
    }
    return s;
}

// sum_lattice W(x_l - x0) a^D over a lattice of spacing a = h / perH, offset from the kernel centre so that no
// lattice point sits on a symmetry axis: a cubature of the D-dimensional integral through evalKernel(r2).
template <int D> double latticeIntegral(const KernelParams<double>& k, int perH) {
    const double a = k.h / perH;
    const int n = int(std::ceil(k.radius / a)) + 1;
    const double off[3] = {0.3127 * a, 0.1713 * a, 0.4241 * a};
    double s = 0;
    const int nz = D == 3 ? n : 0;
    for (int iz = -nz; iz <= nz; ++iz)
        for (int iy = -n; iy <= n; ++iy)
            for (int ix = -n; ix <= n; ++ix) {
                const double x = ix * a + off[0], y = iy * a + off[1], z = D == 3 ? iz * a + off[2] : 0.0;
                s += evalKernel(k, x * x + y * y + z * z).W;
            }
    return s * std::pow(a, D);
}

template <int D> void checkNormalisation() {
    for (KernelType t : kAllKernels)
        for (double h : {1.0, 0.065, 2.7}) {
            SCOPED_TRACE(kernelName(t) + " D=" + std::to_string(D) + " h=" + std::to_string(h));
            const auto k = makeKernelParams<D, double>(t, h);
            EXPECT_NEAR(radialIntegral<D>(k, 200000), 1.0, 1e-6);
            EXPECT_NEAR(latticeIntegral<D>(k, D == 2 ? 40 : 12), 1.0, 1e-3);
        }
}

} // namespace

TEST(Kernels, NormalisedIn2D) { checkNormalisation<2>(); }
TEST(Kernels, NormalisedIn3D) { checkNormalisation<3>(); }

TEST(Kernels, SupportRadius) {
    for (double h : kSmoothingLengths) {
        EXPECT_DOUBLE_EQ((makeKernelParams<2, double>(KernelType::gaussian, h).radius), 3 * h);
        EXPECT_DOUBLE_EQ((makeKernelParams<3, double>(KernelType::wendlandC2, h).radius), 2 * h);
        EXPECT_DOUBLE_EQ((makeKernelParams<2, double>(KernelType::cubicSpline, h).radius), 2 * h);
    }
}

// W >= 0 everywhere; W > 0 strictly inside the support; W = F = 0 at the support radius and beyond.
template <int D> void checkSupportAndSign() {
    for (KernelType t : kAllKernels)
        for (double h : kSmoothingLengths) {
            SCOPED_TRACE(kernelName(t) + " D=" + std::to_string(D) + " h=" + std::to_string(h));
            const auto k = makeKernelParams<D, double>(t, h);
            const double R = k.radius;
            for (int i = 0; i <= 4000; ++i) {
                const double r = R * i / 4000.0 * 0.999999; // strictly inside
                const auto kv = evalKernel(k, r * r);
                ASSERT_GT(kv.W, 0.0) << "r/h = " << r / h;
                ASSERT_LE(kv.F, 0.0) << "r/h = " << r / h; // W decreases monotonically with r
            }
            // at the radius itself (as the pair loops compute it) and beyond
            for (double r2 : {R * R, std::nextafter(R * R, 1e300), 1.0000001 * R * R, 4 * R * R, 1e6 * R * R}) {
                const auto kv = evalKernel(k, r2);
                EXPECT_EQ(kv.W, 0.0) << "r2/R^2 = " << r2 / (R * R);
                EXPECT_EQ(kv.F, 0.0) << "r2/R^2 = " << r2 / (R * R);
            }
            // q exactly at the support in units of h
            const double qR = kernelSupportOverH(t);
            const auto kq = evalKernel(k, (qR * h) * (qR * h));
            EXPECT_EQ(kq.W, 0.0);
            EXPECT_EQ(kq.F, 0.0);
        }
}

TEST(Kernels, NonNegativeAndCompactlySupported2D) { checkSupportAndSign<2>(); }
TEST(Kernels, NonNegativeAndCompactlySupported3D) { checkSupportAndSign<3>(); }

// W = F = 0 at r2 = radius^2 exactly as the pair loops compute it, for any h, in double and in float (the
// CUDA engine's precision): the cut must not depend on how h^-2 and the radius happen to round.
template <class T> void checkCutAtRadius() {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> logH(-5, 2);
    for (KernelType t : kAllKernels) {
        int nonzero = 0;
        for (int n = 0; n < 20000; ++n) {
            const double h = std::pow(10.0, logH(rng));
            const auto k = makeKernelParams<2, T>(t, h);
            const T r2 = k.radius * k.radius;
            for (T x : {r2, std::nextafter(r2, T(1e30))}) {
                const auto kv = evalKernel(k, x);
                nonzero += kv.W != T(0) || kv.F != T(0);
            }
            // just inside, the kernel is still positive (no premature cut)
            const T inside = T(0.999) * r2;
            EXPECT_GT(evalKernel(k, inside).W, T(0));
        }
        EXPECT_EQ(nonzero, 0) << kernelName(t);
    }
}
TEST(Kernels, ZeroExactlyAtTheRadiusDouble) { checkCutAtRadius<double>(); }
TEST(Kernels, ZeroExactlyAtTheRadiusFloat) { checkCutAtRadius<float>(); }

// grad W = F r_ij against a central difference of W along each axis, at random points inside the support
// (away from the kinks: q = 1 for the cubic spline, the support edge for all).
template <int D> void checkGradient() {
    std::mt19937_64 rng(12345 + D);
    std::uniform_real_distribution<double> u(-1, 1);
    for (KernelType t : kAllKernels)
        for (double h : {1.0, 0.065}) {
            SCOPED_TRACE(kernelName(t) + " D=" + std::to_string(D) + " h=" + std::to_string(h));
            const auto k = makeKernelParams<D, double>(t, h);
            const double R = k.radius;
            int tested = 0;
            for (int trial = 0; trial < 2000 && tested < 300; ++trial) {
                double x[3] = {0, 0, 0}, r2 = 0;
                for (int a = 0; a < D; ++a) {
                    x[a] = u(rng) * R;
                    r2 += x[a] * x[a];
                }
                const double q = std::sqrt(r2) / h;
                if (q > kernelSupportOverH(t) - 0.01 || q < 0.01 || std::abs(q - 1) < 0.01) continue;
                ++tested;
                const double F = evalKernel(k, r2).F;
                const double eps = 1e-5 * h;
                double gradScale = 0;
                for (int a = 0; a < D; ++a) gradScale = std::max(gradScale, std::abs(F * x[a]));
                gradScale = std::max(gradScale, k.sigma / h * 1e-3);
                for (int a = 0; a < D; ++a) {
                    double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
                    xp[a] += eps;
                    xm[a] -= eps;
                    auto r2of = [](const double* y) { return y[0] * y[0] + y[1] * y[1] + y[2] * y[2]; };
                    const double fd = (evalKernel(k, r2of(xp)).W - evalKernel(k, r2of(xm)).W) / (2 * eps);
                    EXPECT_NEAR(F * x[a], fd, 1e-6 * gradScale) << "q = " << q << " axis " << a;
                }
            }
            EXPECT_GE(tested, 300);
        }
}

TEST(Kernels, GradientMatchesFiniteDifference2D) { checkGradient<2>(); }
TEST(Kernels, GradientMatchesFiniteDifference3D) { checkGradient<3>(); }

// grad_i W_ij = F(|r_ij|) r_ij must equal -grad_j W_ji = -F(|r_ji|) r_ji, bit for bit, with r_ji computed as
// x_j - x_i like the pair loops do.
TEST(Kernels, GradientAntisymmetric) {
    std::mt19937_64 rng(777);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (KernelType t : kAllKernels) {
        const auto k = makeKernelParams<3, double>(t, 0.1);
        int inside = 0;
        for (int n = 0; n < 2000; ++n) {
            Vec<3, double> xi{{u(rng), u(rng), u(rng)}}, xj{{u(rng), u(rng), u(rng)}};
            const Vec<3, double> rij = xi - xj, rji = xj - xi;
            const auto kij = evalKernel(k, norm2(rij)), kji = evalKernel(k, norm2(rji));
            const Vec<3, double> gi = kij.F * rij, gj = kji.F * rji;
            inside += kij.F != 0;
            EXPECT_EQ(kij.W, kji.W);
            for (int a = 0; a < 3; ++a) EXPECT_EQ(gi[a], -gj[a]) << kernelName(t);
            // and the gradient points from j towards i times a negative F: W decreases away from j
            EXPECT_LE(dot(gi, rij), 0.0);
        }
        EXPECT_GT(inside, 100) << kernelName(t); // the sample really probed the support
    }
}

// Spot values against the closed forms at q = 0.5 and q = 1.5 (h = 1, 2D), so a wrong branch or constant is
// caught even where the integral might hide it.
TEST(Kernels, ClosedFormValues2D) {
    const double h = 1.0;
    {
        const auto k = makeKernelParams<2, double>(KernelType::cubicSpline, h);
        const double s = 10.0 / (7.0 * kPi);
        EXPECT_NEAR(evalKernel(k, 0.25).W, s * (1 - 1.5 * 0.25 + 0.75 * 0.125), 1e-15);
        EXPECT_NEAR(evalKernel(k, 2.25).W, s * 0.25 * 0.125, 1e-15);
        EXPECT_NEAR(evalKernel(k, 0.0).W, s, 1e-15);
    }
    {
        const auto k = makeKernelParams<2, double>(KernelType::wendlandC2, h);
        const double s = 7.0 / (4.0 * kPi);
        EXPECT_NEAR(evalKernel(k, 0.25).W, s * std::pow(0.75, 4) * 2.0, 1e-15);
        EXPECT_NEAR(evalKernel(k, 2.25).W, s * std::pow(0.25, 4) * 4.0, 1e-15);
    }
    {
        const auto k = makeKernelParams<2, double>(KernelType::gaussian, h);
        const double s = 1.0 / (kPi * (1 - std::exp(-9.0)));
        EXPECT_NEAR(evalKernel(k, 0.25).W, s * std::exp(-0.25), 1e-15);
        EXPECT_NEAR(evalKernel(k, 2.25).W, s * std::exp(-2.25), 1e-15);
    }
}
