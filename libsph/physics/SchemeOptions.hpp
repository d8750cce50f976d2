#pragma once
// Where the physics functions read the scheme's options (kernel type, boundary model, viscosity model,
// density diffusion) from. RuntimeScheme reads them from the parameters, as the CPU engine always does. An
// engine may pass a scheme whose options are compile-time constants instead (FixedScheme, SphParams.hpp): the
// same functions then compile without the branches of the other options. The CUDA engine's force kernel does
// that for the common schemes, because on the GPU the untaken branches cost registers (bench/NOTES.md,
// v6/v7).
#include "core/HostDevice.hpp"

namespace sph {

struct RuntimeScheme {
    static constexpr bool fixed = false;
    template <class K> SPH_HD static auto kernelType(const K& k) { return k.type; }
    template <class P> SPH_HD static auto boundary(const P& p) { return p.boundary; }
    template <class P> SPH_HD static auto viscosity(const P& p) { return p.viscosity; }
    template <class P> SPH_HD static auto densityDiffusion(const P& p) { return p.densityDiffusion; }
};

} // namespace sph
