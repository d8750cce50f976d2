#pragma once
// SPH_HD marks the physics functions that both engines call: compiled for the host by g++ and for host and
// device by nvcc, so every formula exists exactly once (the HOOMD-blue evaluator / SPH-EXA *_kern pattern).
#if defined(__CUDACC__)
#define SPH_HD __host__ __device__ __forceinline__
#else
#define SPH_HD inline
#endif
