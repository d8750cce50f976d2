#pragma once
// Smoothing kernels W(r, h) and their gradients, exactly normalised in 2D and 3D.
// Each kernel provides W and the factor F with grad_i W_ij = F(r) * r_ij (r_ij = x_i - x_j), which avoids
// the 1/r singularity of dW/dr * r_ij / r at r -> 0.
#include "core/HostDevice.hpp"
#include "physics/SchemeOptions.hpp"
#include <cmath>

namespace sph {

enum class KernelType { gaussian, wendlandC2, cubicSpline };

constexpr double kPi = 3.14159265358979323846;

// Parameters of one kernel at one smoothing length, precomputed once so the pair loop only multiplies.
template <class T> struct KernelParams {
    KernelType type;
    T h;
    T invH2;  // 1/h^2
    T sigma;  // normalisation constant including the h^-D factor
    T radius; // compact support: 3h (truncated Gaussian) or 2h
};

// Support radius in units of h.
constexpr double kernelSupportOverH(KernelType k) { return k == KernelType::gaussian ? 3.0 : 2.0; }

template <int D, class T> KernelParams<T> makeKernelParams(KernelType type, double h);

namespace detail {
// Gaussian truncated at q = 3 (Monaghan 1992, eq. 2.5), renormalised over the truncated support:
// 2D: int_0^3 e^{-q^2} 2 pi q dq = pi (1 - e^{-9});
// 3D: int_0^3 e^{-q^2} 4 pi q^2 dq = pi^{3/2} erf(3) - 6 pi e^{-9}.
inline double gaussianNormUnitH(int dim) {
    const double e9 = 1.2340980408667956e-4; // exp(-9)
    const double erf3 = 0.99997790950300141;  // erf(3)
    if (dim == 2) return 1.0 / (kPi * (1.0 - e9));
    return 1.0 / (5.568327996831708 * erf3 - 6.0 * kPi * e9); // pi^{3/2} = 5.5683...
}
} // namespace detail

template <int D, class T> KernelParams<T> makeKernelParams(KernelType type, double h) {
    double hD = (D == 2) ? h * h : h * h * h;
    double s = 0.0;
    switch (type) {
    case KernelType::gaussian: s = detail::gaussianNormUnitH(D); break;
    // Wendland 1995 C2; constants from Dehnen & Aly 2012, Table 1, written for support 2h.
    case KernelType::wendlandC2: s = (D == 2) ? 7.0 / (4.0 * kPi) : 21.0 / (16.0 * kPi); break;
    // M4 cubic spline, Monaghan & Lattanzio 1985 (Monaghan 1992, eq. 2.6).
    case KernelType::cubicSpline: s = (D == 2) ? 10.0 / (7.0 * kPi) : 1.0 / kPi; break;
    }
    KernelParams<T> p;
    p.type = type;
    p.h = T(h);
    p.invH2 = T(1.0 / (h * h));
    p.sigma = T(s / hD);
    p.radius = T(kernelSupportOverH(type) * h);
    return p;
}

// W and F (grad W = F * r_ij) at squared distance r2; zero outside the support.
template <class T> struct KernelValue {
    T W;
    T F;
};

// Each kernel cuts at r2 >= radius^2, the same test (and the same rounding) as the pair loops and the neighbour
// search, so W = F = 0 at and beyond the support radius for every h; a test on q alone can round below the
// cut (q2 = r2 / h^2 < 9 for r2 = (3h)^2) and leave the truncated Gaussian's sigma e^-9 at r = radius.
template <class T> SPH_HD KernelValue<T> gaussianKernel(const KernelParams<T>& k, T r2) {
    if (r2 >= k.radius * k.radius) return {T(0), T(0)};
    T q2 = r2 * k.invH2;
    T w = k.sigma * exp(-q2);
    return {w, T(-2) * w * k.invH2}; // dW/dr / r = -2 W / h^2
}

template <class T> SPH_HD KernelValue<T> wendlandC2Kernel(const KernelParams<T>& k, T r2) {
    T q = sqrt(r2 * k.invH2);
    if (q >= T(2) || r2 >= k.radius * k.radius) return {T(0), T(0)};
    T a = T(1) - T(0.5) * q;
    T a3 = a * a * a;
    // W = sigma (1 - q/2)^4 (2q + 1);  dW/dq = -5 sigma q (1 - q/2)^3
    return {k.sigma * a3 * a * (T(2) * q + T(1)), T(-5) * k.sigma * a3 * k.invH2};
}

template <class T> SPH_HD KernelValue<T> cubicSplineKernel(const KernelParams<T>& k, T r2) {
    T q = sqrt(r2 * k.invH2);
    if (q >= T(2) || r2 >= k.radius * k.radius) return {T(0), T(0)};
    if (q < T(1)) {
        T w = T(1) - T(1.5) * q * q + T(0.75) * q * q * q;
        return {k.sigma * w, k.sigma * (T(-3) + T(2.25) * q) * k.invH2};
    }
    T b = T(2) - q;
    return {k.sigma * T(0.25) * b * b * b, k.sigma * T(-0.75) * b * b / q * k.invH2};
}

template <class Scheme = RuntimeScheme, class T> SPH_HD KernelValue<T> evalKernel(const KernelParams<T>& k, T r2) {
    switch (Scheme::kernelType(k)) {
    case KernelType::gaussian: return gaussianKernel(k, r2);
    case KernelType::wendlandC2: return wendlandC2Kernel(k, r2);
    default: return cubicSplineKernel(k, r2);
    }
}

} // namespace sph
