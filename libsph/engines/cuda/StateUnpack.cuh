#pragma once
// The CUDA engine's state as it arrives in pinned host memory (cell-sorted float4 arrays) into the double,
// setState-ordered host set: used by getState and by the captures that the writer thread collects.
#include "engines/cuda/DeviceView.cuh"
#include "particles/ParticleSet.hpp"
#include <cstddef>
#include <cstdint>
#include <cuda_runtime.h>

namespace sph::cuda {

struct PinnedState {
    const float4* A;           // x, y, z, rho - rho0
    const float4* B;           // vx, vy, vz, p/rho^2
    const float* e;            // J/kg
    const std::uint32_t* slot; // index in the setState set, bits 31/30 marking boundary/halo particles
    std::size_t n;
    double rho0;              // kg/m^3, the device's reference density: rho = rho0 + A.w
    const void* lo = nullptr; // PosLo<D>: the positions' low parts, added in double; null: none
};

// Scatters h into ps (already sized, with masses, kinds and ids): positions, velocities, densities, energies.
// The slots are distinct, so the threads write distinct particles (a migration in -parallel unpacks every
// particle of the rank: a million on a GPU rank).
template <int D> void unpackDeviceState(const PinnedState& h, ParticleSet<D>& ps) {
    const long long n = (long long)h.n;
#pragma omp parallel for schedule(static)
    for (long long k = 0; k < n; ++k) {
        if (h.slot[k] & kHaloBit)
            continue; // another rank's particle (-parallel)
        const std::size_t i = h.slot[k] & kSlotIndexMask;
        const float4 a = h.A[k], b = h.B[k];
        const float xa[3] = {a.x, a.y, a.z}, va[3] = {b.x, b.y, b.z};
        float la[3] = {0, 0, 0};
        if (h.lo) {
            const PosLo<D> l = static_cast<const PosLo<D>*>(h.lo)[k];
            la[0] = l.x;
            la[1] = l.y;
            if constexpr (D == 3)
                la[2] = l.z;
        }
        for (int d = 0; d < D; ++d) {
            ps.x[d][i] = double(xa[d]) + double(la[d]);
            ps.v[d][i] = va[d];
        }
        ps.rho[i] = h.rho0 + double(a.w);
        ps.e[i] = h.e[k];
    }
}

} // namespace sph::cuda
