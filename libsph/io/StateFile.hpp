#pragma once
// The restart state of one time directory: <case>/<time>/particles, a binary file holding every field of the
// particle set, the time-stepping position, the case metadata and (version 2) what the integrator carries
// between steps, so that startFrom latestTime continues exactly. Written atomically (temporary name, then
// rename). Version 1 files (no carried state) are still read.
#include "case/CaseConfig.hpp"
#include "particles/CarriedState.hpp"
#include "particles/ParticleSet.hpp"
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace sph {

inline constexpr std::uint32_t kStateFileVersion = 2; // the version writeState writes

struct StateHeader {
    int dimension = 0;
    std::uint64_t count = 0;
    TimeState time;
    CaseMeta meta;
    std::uint32_t version = 0;
    bool hasCarried = false; // the file holds the integrator's carried state (leapfrog rates)
};

// carried: the integrator's carried state (Engine::exportCarried), or null / empty for none; its size must
// match the particle set.
template <int D>
void writeState(const std::filesystem::path& file, const ParticleSet<D>& ps, const TimeState& ts,
                const CaseMeta& meta, const CarriedState<D>* carried = nullptr);

// Reads only the header (throws InputError on a missing, truncated or foreign file).
StateHeader readStateHeader(const std::filesystem::path& file);

// Throws InputError if the file's dimension differs from D, or on any corruption. carried, if given, receives
// the carried state, or is cleared when the file has none (version 1, or written without).
template <int D>
void readState(const std::filesystem::path& file, ParticleSet<D>& ps, TimeState& ts, CaseMeta& meta,
               CarriedState<D>* carried = nullptr);

// readState on bytes already in memory (the whole file); `name` stands for the file in errors. The outputs
// are touched only when everything was read and validated.
template <int D>
void parseState(const std::string& name, const unsigned char* data, std::size_t size, ParticleSet<D>& ps,
                TimeState& ts, CaseMeta& meta, CarriedState<D>* carried = nullptr);

} // namespace sph
