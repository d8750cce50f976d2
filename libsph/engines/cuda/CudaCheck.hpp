#pragma once
// Every CUDA call and launch is checked; a failure throws sph::Error naming the call, the place and the step.
#include "core/Error.hpp"
#include <cuda_runtime.h>
#include <string>

namespace sph {

inline void cudaCheck(cudaError_t e, const char* what, const char* file, int line, long long step) {
    if (e == cudaSuccess) return;
    std::string msg = std::string("CUDA error in ") + what + " (" + file + ":" + std::to_string(line) + ")";
    if (step >= 0) msg += " at step " + std::to_string(step);
    throw Error(msg + ": " + cudaGetErrorName(e) + ": " + cudaGetErrorString(e));
}

} // namespace sph

// SPH_CUDA(call) inside the engine uses its member step counter; SPH_CUDA_NOSTEP outside a run.
#define SPH_CUDA(call) ::sph::cudaCheck((call), #call, __FILE__, __LINE__, hostStep_)
#define SPH_CUDA_NOSTEP(call) ::sph::cudaCheck((call), #call, __FILE__, __LINE__, -1)
#define SPH_CUDA_LAUNCH(what) ::sph::cudaCheck(cudaGetLastError(), what, __FILE__, __LINE__, hostStep_)
