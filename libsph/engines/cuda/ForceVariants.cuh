#pragma once
// Compile-time variants of the one-thread force kernel. The shared physics (FluidPair, NeighbourContribution)
// branches at run time on the kernel type, the boundary model, the viscosity model and the density diffusion.
// On the GPU those branches cost registers even when not taken: 8 more per thread since they were added
// (bench/NOTES.md v6; 48 -> 56 in 2D, 56 -> 64 in 3D) and 10 % of the particle-steps/s. The kernel passes
// the same physics functions a FixedScheme (SphParams.hpp) for the common schemes, so that they compile
// without the other options' branches (physics once: no formula is specialised by hand). Schemes that match
// no variant run the generic kernel, which reads every option at run time.
#include "physics/SphParams.hpp"

namespace sph::cuda {

// The generic kernel: every option as the parameters say.
using AnyScheme = RuntimeScheme;

// The seed's Monaghan 1994 scheme (damBreakObstacle).
using SeedScheme = FixedScheme<KernelType::gaussian, BoundaryType::lennardJones, ViscosityModel::artificial,
                               DensityDiffusionType::none>;
// The new cases' scheme (Wendland C2, DBC, artificial viscosity, Fourtakas et al. 2019 diffusion).
using DbcScheme = FixedScheme<KernelType::wendlandC2, BoundaryType::dynamic, ViscosityModel::artificial,
                              DensityDiffusionType::fourtakas2019>;
// sphBenchmark's scaling cases, with and without density diffusion.
using BenchScheme = FixedScheme<KernelType::wendlandC2, BoundaryType::lennardJones,
                                ViscosityModel::artificial, DensityDiffusionType::fourtakas2019>;
using BenchNoDiffusionScheme = FixedScheme<KernelType::wendlandC2, BoundaryType::lennardJones,
                                           ViscosityModel::artificial, DensityDiffusionType::none>;

} // namespace sph::cuda
