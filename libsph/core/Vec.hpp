#pragma once
// A small fixed-size vector templated on the dimension D (2 or 3) and the scalar T (double on the CPU
// reference engine, float on the GPU). Plain aggregate so it can live in registers on the device.
#include "core/HostDevice.hpp"

namespace sph {

template <int D, class T> struct Vec {
    static_assert(D == 2 || D == 3, "sphFoam supports 2D and 3D");
    T c[D];

    SPH_HD T& operator[](int k) { return c[k]; }
    SPH_HD const T& operator[](int k) const { return c[k]; }

    SPH_HD static Vec zero() {
        Vec r;
        for (int k = 0; k < D; ++k) r.c[k] = T(0);
        return r;
    }
    SPH_HD Vec& operator+=(const Vec& o) {
        for (int k = 0; k < D; ++k) c[k] += o.c[k];
        return *this;
    }
    SPH_HD Vec& operator-=(const Vec& o) {
        for (int k = 0; k < D; ++k) c[k] -= o.c[k];
        return *this;
    }
    SPH_HD Vec& operator*=(T s) {
        for (int k = 0; k < D; ++k) c[k] *= s;
        return *this;
    }
};

template <int D, class T> SPH_HD Vec<D, T> operator+(Vec<D, T> a, const Vec<D, T>& b) { return a += b; }
template <int D, class T> SPH_HD Vec<D, T> operator-(Vec<D, T> a, const Vec<D, T>& b) { return a -= b; }
template <int D, class T> SPH_HD Vec<D, T> operator*(Vec<D, T> a, T s) { return a *= s; }
template <int D, class T> SPH_HD Vec<D, T> operator*(T s, Vec<D, T> a) { return a *= s; }

template <int D, class T> SPH_HD T dot(const Vec<D, T>& a, const Vec<D, T>& b) {
    T s = T(0);
    for (int k = 0; k < D; ++k) s += a.c[k] * b.c[k];
    return s;
}
template <int D, class T> SPH_HD T norm2(const Vec<D, T>& a) { return dot(a, a); }

} // namespace sph
