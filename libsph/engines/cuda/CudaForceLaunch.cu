// The force kernel launches of the CUDA engine: which compiled variant of the force kernel runs (lanes per
// particle, register cap, compile-time scheme; StepKernels.cuh), chosen at each launch so that a test can
// switch the environment between two engines.
#include "engines/cuda/CudaCheck.hpp"
#include "engines/cuda/CudaEngine.cuh"
#include "engines/cuda/StepKernels.cuh"
#include <cstdlib>

namespace sph::cuda {

// Register cap of the one-thread force kernel (SPHFOAM_FORCE_MINBLOCKS blocks of 128 per SM). Default 8
// (64 registers), which applies to the benchmark's and the new cases' schemes only: measured on an H100 in
// session 10, +0.6 to +0.8 % in 2D and +5.6 to +5.9 % in 3D against no cap (bench/NOTES.md v12). 1: no cap;
// 10 or 12: caps for the generic kernel (v6).
int forceMinBlocks() { // read at each launch (graph capture): a test switches it between two engines
    const char* env = std::getenv("SPHFOAM_FORCE_MINBLOCKS");
    const int b = env ? std::atoi(env) : 8;
    return b == 8 || b == 10 || b == 12 ? b : 1;
}

// SPHFOAM_FORCE_GENERIC=1: always the generic force kernel (the A/B test of the compile-time variants).
bool forceGenericOnly() {
    static const bool generic = [] {
        const char* env = std::getenv("SPHFOAM_FORCE_GENERIC");
        return env && std::atoi(env) == 1;
    }();
    return generic;
}

// Launches the force kernel of TPP lanes per particle (1: one thread per particle).
template <int D, int TPP> struct ForceLaunch {
    static void run(int n, cudaStream_t s, const DeviceView<D>& v, float4* a, float4* b, int reduce,
                    int onlyIf) {
        if constexpr (TPP == 1) {
            const auto& p = v.prm;
            const bool generic = forceGenericOnly();
            const int minBlocks = forceMinBlocks();
            if (minBlocks == 10)
                kForceThread<D, 10><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (minBlocks == 12)
                kForceThread<D, 12><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && minBlocks == 8 && BenchScheme::matches(p))
                kForceThread<D, 8, BenchScheme><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && minBlocks == 8 && DbcScheme::matches(p))
                kForceThread<D, 8, DbcScheme><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && BenchScheme::matches(p))
                kForceThread<D, 1, BenchScheme><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && BenchNoDiffusionScheme::matches(p))
                kForceThread<D, 1, BenchNoDiffusionScheme>
                    <<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && DbcScheme::matches(p))
                kForceThread<D, 1, DbcScheme><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else if (!generic && SeedScheme::matches(p))
                kForceThread<D, 1, SeedScheme><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
            else
                kForceThread<D, 1><<<rankBlocks(n), kRankBlock, 0, s>>>(v, a, b, reduce, onlyIf);
        } else
            kForce<D, TPP><<<rankBlocks((long long)n * TPP), kForceBlock, 0, s>>>(v, a, b, reduce, onlyIf);
    }
};

template <int D>
void CudaEngine<D>::enqueueForce(float4* a, float4* b, int reduceDt, int onlyIfRatesInvalid, int pass) {
    DeviceView<D> view = v_;
    view.forcePass = pass;
    view.edge = pass >= 0 ? hs_.edge : nullptr;
    const DeviceView<D>& v = view;
    switch (threadsPerParticle_) {
    case 1:
        ForceLaunch<D, 1>::run(n_, stream_, v, a, b, reduceDt, onlyIfRatesInvalid);
        break;
    case 4:
        ForceLaunch<D, 4>::run(n_, stream_, v, a, b, reduceDt, onlyIfRatesInvalid);
        break;
    case 8:
        ForceLaunch<D, 8>::run(n_, stream_, v, a, b, reduceDt, onlyIfRatesInvalid);
        break;
    case 16:
        ForceLaunch<D, 16>::run(n_, stream_, v, a, b, reduceDt, onlyIfRatesInvalid);
        break;
    default:
        ForceLaunch<D, 32>::run(n_, stream_, v, a, b, reduceDt, onlyIfRatesInvalid);
        break;
    }
    SPH_CUDA_LAUNCH("force");
}

template void CudaEngine<2>::enqueueForce(float4*, float4*, int, int, int);
template void CudaEngine<3>::enqueueForce(float4*, float4*, int, int, int);

} // namespace sph::cuda
