#pragma once
// Turns the case dictionaries and the seeded case metadata into the engine's settings: the one place where
// defaults that depend on the case (h from h/dx, c0 from H, the Lennard-Jones strength) are resolved.
#include "case/CaseConfig.hpp"
#include "engines/Engine.hpp"
#include <filesystem>

namespace sph {

struct CaseDictionaries {
    TransportProperties transport;
    Gravity gravity;
    ControlDict control;
    SphSchemes schemes;
};

CaseDictionaries readCaseDictionaries(const std::filesystem::path& caseDir);

template <int D> EngineSettings<D> makeEngineSettings(const CaseDictionaries& dicts, const CaseMeta& meta);

// mDBC (boundaryForce type mdbc): sets settings.ghosts, the ghost node of every boundary particle of ps from
// the boundary shapes of sd (seed/GhostNodes.hpp); for other boundary types it does nothing. The overload
// reads caseDir/system/seedDict. Throws Error for a boundary particle that no shape seeds.
template <int D>
void attachBoundaryGhosts(EngineSettings<D>& settings, const SeedDict& sd, const ParticleSet<D>& ps);
template <int D>
void attachBoundaryGhosts(EngineSettings<D>& settings, const std::filesystem::path& caseDir,
                          const ParticleSet<D>& ps);

// A case seeded in memory exactly as sphSeed would seed it, with its engine settings; nothing is written.
// Used by tests and benchmarks.
template <int D> struct SeededCase {
    ParticleSet<D> particles;
    EngineSettings<D> settings;
    CaseDictionaries dicts;
    CaseMeta meta;
};
template <int D> SeededCase<D> seedCaseInMemory(const std::filesystem::path& caseDir);

} // namespace sph
