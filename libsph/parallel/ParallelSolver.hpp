#pragma once
// sphFoam -parallel: the time loop of run/Solver.hpp on MPI ranks (mpirun -np N sphFoam -parallel), one slab
// of system/decomposeParDict per rank, each advancing its particles with its own CPU engine and halo copies
// of its neighbours' particles. Rank 0 gathers every write time and writes the ordinary serial output (time
// directories, VTK files, the .vtk.series index) and the log, so probes, surgeFront and a restart on any
// number of ranks (or serially) read it unchanged.
#include "run/Solver.hpp"
#include <ostream>

namespace sph {

// Initialises MPI (unless already done), runs the case and finalises. log is written by rank 0 only. Errors
// every rank sees (bad input, a numerical fault, a failed write) are thrown on rank 0 only as sph::Error,
// after the other ranks were told and MPI was finalised (they return normally, so mpirun reports one failure
// and one message); an error on one rank only ends all ranks through MPI_Abort, after printing it with its
// rank.
void runParallelSolver(const SolverOptions& opt, std::ostream& log);

} // namespace sph
