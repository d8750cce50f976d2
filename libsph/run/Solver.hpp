#pragma once
// The sphFoam time loop: reads the case, picks the engine, advances from write time to write time and writes
// each time directory, VTK file and the .vtk.series index, logging OpenFOAM-style.
#include "case/CaseConfig.hpp"
#include <filesystem>
#include <optional>
#include <ostream>

namespace sph {

struct SolverOptions {
    std::filesystem::path caseDir = ".";
    std::optional<EngineChoice> engine; // overrides controlDict's engine
};

// Throws sph::Error (InputError for bad input) on any failure; a numerical fault throws after the
// diagnostic has been logged, leaving every earlier time directory untouched.
void runSolver(const SolverOptions& opt, std::ostream& log);

} // namespace sph
