#pragma once
// Error-free addition for the float positions of the CUDA engine (bench/NOTES.md v16).
//
// A float coordinate near 0.5 m has a spacing of 6e-8 m; a particle creeping at 1e-3 m/s with dt = 1e-4 s
// moves 1e-7 m a step, so the plain update x += dx rounds away up to half of every step's motion, and a body
// of water at rest never settles (validation/REPORT.md, hydrostaticTank on the GPU). Each position is kept
// as hi + lo instead: hi is the float the kernels read, lo the part of the sum that hi could not hold
// (compensated summation, Kahan 1965, Commun. ACM 8:40), so the motion accumulates exactly.
#include "core/HostDevice.hpp"
#include "core/Vec.hpp"

namespace sph {

template <class T> struct SumAndError {
    T sum;   // fl(a + b)
    T error; // a + b - sum, exactly
};

// TwoSum (Knuth, TAOCP vol. 2, 3rd ed., sec. 4.2.2, Theorem B; Moller 1965): exact for any a and b in
// round-to-nearest arithmetic, whichever is larger (Fast2Sum needs |a| >= |b|, which fails for coordinates
// near 0). Six additions and no multiplication, so no FMA contraction can change it.
template <class T> SPH_HD SumAndError<T> twoSum(T a, T b) {
    const T s = a + b;
    const T bVirtual = s - a;
    const T aVirtual = s - bVirtual;
    return {s, (a - aVirtual) + (b - bVirtual)};
}

// hi + lo advanced by dx: returns the new hi and leaves the new lo in lo, with hi + lo = old hi + old lo + dx
// up to the rounding of dx + lo (an error of the order of ulp(dx), not of ulp(hi)).
template <int D, class T>
SPH_HD Vec<D, T> compensatedAdd(const Vec<D, T>& hi, Vec<D, T>& lo, const Vec<D, T>& dx) {
    Vec<D, T> out;
    for (int k = 0; k < D; ++k) {
        const SumAndError<T> r = twoSum(hi[k], dx[k] + lo[k]);
        out[k] = r.sum;
        lo[k] = r.error;
    }
    return out;
}

} // namespace sph
