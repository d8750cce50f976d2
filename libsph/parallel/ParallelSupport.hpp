#pragma once
// Pieces of the parallel time loop that are not the loop itself: the global diagnostics and the slab bounds a
// run starts with (what it shares with the serial loop is in run/SolverCommon.hpp).
#include "engines/Engine.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/DecomposeParDict.hpp"
#include "parallel/SlabDecomposition.hpp"
#include <filesystem>
#include <streambuf>
#include <string>

namespace sph {

// computeDiagnostics of every rank's owned particles, summed (mass, momentum, energies) or min/max-ed over
// the ranks with MPI_Allreduce. The sums are grouped by rank, so their last digits may differ from the
// serial run's.
template <int D>
Diagnostics globalDiagnostics(const Communicator& comm, const ParticleSet<D>& owned, const Vec<D, double>& g);

// The bounds a run starts with: simple, equal-width slabs of the domain along the axis (of the particles'
// extent when the case has no domain); balanced, equal fluid counts. ps: this rank's particles (collective).
template <int D>
SlabBounds initialBounds(const Communicator& comm, const DecomposeParDict& dict, const CaseMeta& meta,
                         const ParticleSet<D>& ps);

// Bounds with equal fluid counts of the particles the ranks hold now (collective).
template <int D> SlabBounds balancedBounds(const Communicator& comm, int axis, const ParticleSet<D>& ps);

// mDBC (boundaryForce type mdbc): rank 0, which read every particle (ps), makes the ghost table as the serial
// solver does and sends it to every rank, whose engine takes its own boundary particles' ghosts from it
// (settings.ghosts). Returns, on every rank, the largest distance between a boundary particle and its ghost
// (m), by which the halo is widened; 0 for the other boundary models. Collective.
template <int D>
double shareBoundaryGhosts(const Communicator& comm, EngineSettings<D>& settings,
                           const std::filesystem::path& caseDir, const ParticleSet<D>& ps);

// Where the ranks other than 0 write their log: nowhere.
class NullBuffer : public std::streambuf {
  protected:
    int overflow(int c) override { return c == traits_type::eof() ? 0 : c; }
    std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

} // namespace sph
