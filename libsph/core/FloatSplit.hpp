#pragma once
// A double split into the float nearest it and the float remainder, on the host: the CUDA engine's setState
// (its compensated positions, core/CompensatedSum.hpp) and the CPU engine's float-state emulation.
//
// Why the volatile: g++ 12.2 (Debian 12) at -O2 and -O3 with -fopenmp rewrites float(x - double(float(x)))
// inside an OpenMP loop as float(x - x) = 0, dropping the rounding (reproduced with a ten-line loop; its SLP
// vectoriser takes the widened float for x itself). The CUDA engine's setState, built with that compiler,
// uploaded low parts that were all zero (session 19 on the H100: CudaCompensated.* lost 2.9e-8 m in a
// set/get round trip), and the CPU engine's emulation had lost the rounding the same way (session 14). A
// volatile float is a value the compiler cannot assume, so the remainder is computed from the float itself.
namespace sph {

struct FloatSplit {
    float hi; // the float nearest x
    float lo; // x - hi, rounded to float: hi + lo holds x to about 48 of its 53 bits
};

inline float floatNearest(double x) {
    volatile float f = float(x);
    return f;
}

inline double roundedToFloat(double x) {
    return double(floatNearest(x));
}

inline FloatSplit splitToFloat(double x) {
    const float hi = floatNearest(x);
    return {hi, float(x - double(hi))};
}

} // namespace sph
