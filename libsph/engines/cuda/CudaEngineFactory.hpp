#pragma once
// Entry points of the CUDA engine, compiled only when nvcc is found (SPHFOAM_HAVE_CUDA).
#include "engines/Engine.hpp"
#include <cstdint>
#include <vector>

namespace sph {

// True when the CUDA runtime finds a device this build can run on; otherwise why says what is missing.
bool cudaDeviceUsable(std::string& why);
// A one-line description of the device ("NVIDIA H100 80GB HBM3, 132 SMs, 79.1 GiB").
std::string cudaDeviceDescription();
// Makes device localRank % count current; "GPU k of count", or "" when there is none.
std::string cudaSelectDevice(int localRank);

template <int D> std::unique_ptr<Engine<D>> makeCudaEngine(const EngineSettings<D>& s);

// -parallel: rate evaluations of this process's CUDA engines whose halo exchange overlapped the interior
// forces (CudaHaloOverlap.cu), all engines together.
std::size_t cudaOverlappedHaloEvaluations();

} // namespace sph

namespace sph {
// Test hook: the device's neighbour sets (indices into ps) within radius, from the engine's own cell sort and
// traversal, to compare against the CPU neighbour list.
template <int D>
std::vector<std::vector<std::uint32_t>> cudaNeighbourSets(const EngineSettings<D>& s,
                                                          const ParticleSet<D>& ps, double radius);
} // namespace sph
