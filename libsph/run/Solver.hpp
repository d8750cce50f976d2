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
    // SIGINT/SIGTERM make the run write the current time and return normally (like OpenFOAM's writeNow);
    // the handlers are installed for the duration of runSolver only.
    bool handleSignals = true;
    // The engine advances toward each write time in chunks; a stop request is seen between chunks. The first
    // chunk has chunkSteps steps; later ones are sized from the measured step time to take about chunkSeconds
    // of wall time, between 1 and maxChunkSteps steps.
    long chunkSteps = 50;
    double chunkSeconds = 0.5;
    long maxChunkSteps = 100000;
};

// Asks the running runSolver (or the next one to start) to stop as a SIGINT/SIGTERM would: it finishes the
// current chunk, writes the current time and returns. Async-signal-safe; the request is consumed when
// runSolver returns.
void requestSolverStop(int signal = 0);

// Throws sph::Error (InputError for bad input) on any failure; a numerical fault throws after the
// diagnostic has been logged and written to postProcessing/fault/<time>/ (fault.txt and the faulty state),
// leaving every earlier time directory untouched. Fluid particles outside the case domain are removed at each
// write time and between writes, at the chunk boundaries where the engine counts any; more than controlDict's
// maxOutOfDomainFraction of the initial fluid throws after writing the current time.
void runSolver(const SolverOptions& opt, std::ostream& log);

} // namespace sph
