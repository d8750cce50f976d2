#pragma once
// Tait equation of state for weakly compressible SPH (Monaghan 1994, eq. 3.3 / Batchelor 1967):
//   P = B [ (rho/rho0)^gamma - 1 ],  B = rho0 c0^2 / gamma,
// with c0 chosen so that the Mach number stays below 0.1 (c0^2 = 200 g H in Monaghan 1994, sec. 3).
#include "core/HostDevice.hpp"
#include <cmath>

namespace sph {

template <class T> struct TaitParams {
    T rho0;
    T B;
    T gamma;
    T c0;
};

// The pressure from the density deviation drho = rho - rho0 (the form both engines store; Integrators.hpp):
// P = B [(1 + s)^gamma - 1], s = drho / rho0. gamma = 7 (water, Monaghan 1994) is the expanded binomial in
// Horner form, (1 + s)^7 - 1 = s (7 + s (21 + s (35 + s (35 + s (21 + s (7 + s)))))): exact algebra, no pow,
// and no cancellation of r^7 against 1, so a float s of a few 1e-3 gives P to float's relative precision
// where r^7 - 1 from a float r = rho/rho0 (ulp 6e-8) loses three digits (0.03 Pa at c0 = 22 m/s). Any other
// gamma goes through expm1(gamma log1p(s)), which has no cancellation either.
template <class T> SPH_HD T taitPressureOfDeviation(const TaitParams<T>& e, T drho) {
    const T s = drho / e.rho0;
    if (e.gamma == T(7))
        return e.B * (s * (T(7) + s * (T(21) + s * (T(35) + s * (T(35) + s * (T(21) + s * (T(7) + s)))))));
    return e.B * expm1(e.gamma * log1p(s));
}

// The same from the density itself; rho - rho0 is exact in floating point for rho within [rho0/2, 2 rho0]
// (Sterbenz), which the density band keeps.
template <class T> SPH_HD T taitPressure(const TaitParams<T>& e, T rho) {
    return taitPressureOfDeviation(e, rho - e.rho0);
}

// c^2 = dP/drho = c0^2 (rho/rho0)^(gamma - 1)
template <class T> SPH_HD T taitSoundSpeed(const TaitParams<T>& e, T rho) {
    T r = rho / e.rho0;
    if (e.gamma == T(7))
        return e.c0 * r * r * r;
    return e.c0 * pow(r, T(0.5) * (e.gamma - T(1)));
}

// Inverse of the Tait equation: rho = rho0 (1 + P/B)^(1/gamma). Used by the hydrostatic start.
template <class T> SPH_HD T taitDensity(const TaitParams<T>& e, T p) {
    return e.rho0 * pow(T(1) + p / e.B, T(1) / e.gamma);
}

// (1 + u)^(1/gamma) - 1 = rho(P + u (B + P)) / rho(P) - 1: the relative density change of a pressure step,
// u = dP / (B + P) (the inverse Tait equation above). For |u| < 1e-2, the binomial series in Horner form, to
// u^6 in double and to u^3 in float: the first term left out, |C(1/gamma, 7) u^7| < 2e-16 and |C(1/gamma, 4)
// u^4| < 4e-10 there (gamma >= 1), each below its type's rounding (1.1e-16, 6e-8), so float loses nothing by
// the shorter sum and the GPU pair loop saves three multiply-adds per pair. pow beyond, with u >= -1 (where
// 1 + P/B reaches 0).
template <class T> SPH_HD T taitDensityRatioMinusOne(const TaitParams<T>& e, T u) {
    const T a = T(1) / e.gamma;
    constexpr int kTerms = sizeof(T) >= 8 ? 6 : 3;
    if (u > T(-1e-2) && u < T(1e-2)) {
        T s = T(0); // (1 + u)^a - 1 = a u (1 + (a - 1)/2 u (1 + (a - 2)/3 u (1 + ...)))
        for (int k = kTerms; k >= 1; --k)
            s = (a - T(k - 1)) / T(k) * u * (T(1) + s);
        return s;
    }
    return pow(u > T(-1) ? T(1) + u : T(0), a) - T(1);
}

// Hydrostatic pressure at depth (surface - y) below the free surface: P = rho0 g (H - y) (Monaghan 1994, sec.
// 3).
template <class T> SPH_HD T hydrostaticPressure(T rho0, T gMagnitude, T depth) {
    return rho0 * gMagnitude * depth;
}

} // namespace sph
