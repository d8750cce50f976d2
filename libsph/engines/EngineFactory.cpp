#include "core/Error.hpp"
#include "engines/Engine.hpp"
#include "engines/cpu/CpuEngine.hpp"
#ifdef SPHFOAM_HAVE_CUDA
#include "engines/cuda/CudaEngineFactory.hpp"
#endif

namespace sph {

bool cudaEngineAvailable(std::string& why) {
#ifdef SPHFOAM_HAVE_CUDA
    return cudaDeviceUsable(why);
#else
    why = "this sphFoam was built without CUDA (nvcc was not found at configure time)";
    return false;
#endif
}

std::string selectCudaDeviceForRank(int localRank) {
#ifdef SPHFOAM_HAVE_CUDA
    return cudaSelectDevice(localRank);
#else
    (void)localRank;
    return "";
#endif
}

std::string cudaDeviceName() {
    std::string why;
    if (!cudaEngineAvailable(why))
        return "none (" + why + ")";
#ifdef SPHFOAM_HAVE_CUDA
    return cudaDeviceDescription();
#else
    return why;
#endif
}

#ifndef SPHFOAM_HAVE_CUDA
std::size_t cudaOverlappedHaloEvaluations() {
    return 0;
}
#endif

template <int D>
std::unique_ptr<Engine<D>> makeEngine(EngineChoice choice, const EngineSettings<D>& s, std::string& log) {
    if (choice == EngineChoice::cpu)
        return std::make_unique<CpuEngine<D>>(s);
    std::string why;
    bool gpu = cudaEngineAvailable(why);
    if (choice == EngineChoice::cuda && !gpu)
        throw Error("engine cuda requested but " + why);
    if (!gpu) {
        log += "engine auto: no usable CUDA device (" + why + "); falling back to the CPU engine\n";
        return std::make_unique<CpuEngine<D>>(s);
    }
#ifdef SPHFOAM_HAVE_CUDA
    return makeCudaEngine<D>(s);
#else
    return nullptr; // unreachable: gpu is false without CUDA
#endif
}

template std::unique_ptr<Engine<2>> makeEngine<2>(EngineChoice, const EngineSettings<2>&, std::string&);
template std::unique_ptr<Engine<3>> makeEngine<3>(EngineChoice, const EngineSettings<3>&, std::string&);

} // namespace sph
