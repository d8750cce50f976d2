#pragma once
// system/decomposeParDict: how sphFoam -parallel splits the case over its MPI ranks (OpenFOAM's name and
// numberOfSubdomains/method keys). Slabs along one axis; `simple` keeps equal-width slabs of the domain,
// `balanced` moves the slab bounds during the run so that every rank owns about as many fluid particles.
#include <filesystem>
#include <optional>
#include <string>

namespace sph {

enum class DecompositionMethod { simple, balanced };

struct DecomposeParDict {
    int numberOfSubdomains = 1; // -, must equal the number of MPI ranks
    DecompositionMethod method = DecompositionMethod::simple;
    int axis = 0; // -, 0 x, 1 y, 2 z: the normal of the slab bounds
    // -, steps between migrations across slab bounds. Not given: 20 on CPU ranks, kGpuMigrationInterval on
    // CUDA ranks (ParallelSolver decides once the engine is chosen).
    long migrationInterval = 20;
    bool migrationIntervalGiven = false;
    long rebalanceInterval = 200; // -, steps between moves of the bounds (balanced only)
};

// The default migration interval of CUDA ranks: a migration moves every particle of a rank through the host
// (84 ms at 1.15M particles on an H200, bench/NOTES.md v10), a step between migrations runs at 98 % of the
// serial engine, so a few hundred steps keep migrations below ~10 % of the run.
inline constexpr long kGpuMigrationInterval = 200;

// Reads <caseDir>/system/decomposeParDict. dimension (2 or 3) limits the axis; ranks, when given, is the MPI
// size numberOfSubdomains must equal. Throws InputError naming file, line and key for any problem.
DecomposeParDict readDecomposeParDict(const std::filesystem::path& caseDir, int dimension,
                                      std::optional<int> ranks = std::nullopt);

std::string axisName(int axis); // "x", "y", "z"

} // namespace sph
