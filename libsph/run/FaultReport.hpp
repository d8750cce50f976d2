#pragma once
// The diagnostic of a numerical fault (docs/RELIABILITY.md): postProcessing/fault/<time>/fault.txt naming the
// step, the quantity and the first offending fluid particle (or, when the time step collapsed with every
// value in band, the fluid particle closest to another), next to the faulty state (particles, particles.vtk).
#include "engines/Engine.hpp"
#include <filesystem>
#include <ostream>

namespace sph {

template <int D> struct FaultContext {
    std::filesystem::path caseDir;
    const EngineSettings<D>* settings = nullptr; // density band, EOS
    const CaseMeta* meta = nullptr;
    const ParticleSet<D>* lastGood = nullptr; // the state of the latest time directory
    TimeState lastGoodTime;
    const ParticleSet<D>* bad = nullptr; // the engine's state at the fault
    TimeState badTime;
    AdvanceResult result; // the engine's fault message
};

// Writes the diagnostic and the faulty state, logs the diagnostic and throws one sph::Error naming the fault
// and the last good time. A failure to write the diagnostic is appended to that error, never thrown instead.
template <int D> [[noreturn]] void reportFault(const FaultContext<D>& c, std::ostream& log);

} // namespace sph
