#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/CudaEngineFactory.hpp"
#include <fmt/format.h>

namespace sph {

namespace {
__global__ void kProbe(int* out) {
    *out = 42;
}
} // namespace

bool cudaDeviceUsable(std::string& why) {
    int count = 0;
    cudaError_t e = cudaGetDeviceCount(&count);
    if (e != cudaSuccess) {
        why = std::string("no CUDA device: ") + cudaGetErrorString(e);
        cudaGetLastError();
        return false;
    }
    if (count == 0) {
        why = "no CUDA device found";
        return false;
    }
    // A launch proves this build has code the device can run (sm_90 machine code or PTX it can JIT).
    int* d = nullptr;
    if (cudaMalloc(&d, sizeof(int)) != cudaSuccess) {
        why = "cannot allocate on the CUDA device";
        cudaGetLastError();
        return false;
    }
    kProbe<<<1, 1>>>(d);
    e = cudaDeviceSynchronize();
    int v = 0;
    if (e == cudaSuccess)
        e = cudaMemcpy(&v, d, sizeof(int), cudaMemcpyDeviceToHost);
    cudaFree(d);
    if (e != cudaSuccess || v != 42) {
        why = std::string("the CUDA device cannot run this build: ") + cudaGetErrorString(e);
        cudaGetLastError();
        return false;
    }
    return true;
}

std::string cudaSelectDevice(int localRank) {
    int count = 0;
    if (cudaGetDeviceCount(&count) != cudaSuccess || count == 0) {
        cudaGetLastError();
        return "";
    }
    const int dev = localRank % count;
    if (cudaSetDevice(dev) != cudaSuccess) {
        cudaGetLastError();
        return "";
    }
    return fmt::format(fmt::runtime("GPU {} of {}"), dev, count);
}

std::string cudaDeviceDescription() {
    int dev = 0;
    cudaDeviceProp p{};
    if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&p, dev) != cudaSuccess)
        return "no device";
    return fmt::format(fmt::runtime("{}, sm_{}{}, {} SMs, {:.1f} GiB"), p.name, p.major, p.minor,
                       p.multiProcessorCount, double(p.totalGlobalMem) / 1073741824.0);
}

template <int D> std::unique_ptr<Engine<D>> makeCudaEngine(const EngineSettings<D>& s) {
    return std::make_unique<cuda::CudaEngine<D>>(s);
}

template <int D>
std::vector<std::vector<std::uint32_t>> cudaNeighbourSets(const EngineSettings<D>& s,
                                                          const ParticleSet<D>& ps, double radius) {
    cuda::CudaEngine<D> engine(s);
    engine.setState(ps, TimeState{});
    return engine.neighbourSets(radius);
}

template std::unique_ptr<Engine<2>> makeCudaEngine<2>(const EngineSettings<2>&);
template std::unique_ptr<Engine<3>> makeCudaEngine<3>(const EngineSettings<3>&);
template std::vector<std::vector<std::uint32_t>> cudaNeighbourSets<2>(const EngineSettings<2>&,
                                                                      const ParticleSet<2>&, double);
template std::vector<std::vector<std::uint32_t>> cudaNeighbourSets<3>(const EngineSettings<3>&,
                                                                      const ParticleSet<3>&, double);

} // namespace sph
