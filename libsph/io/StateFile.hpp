#pragma once
// The restart state of one time directory: <case>/<time>/particles, a binary file holding every field of the
// particle set plus the time-stepping position and the case metadata, so that startFrom latestTime continues
// exactly. Written atomically (temporary name, then rename).
#include "case/CaseConfig.hpp"
#include "particles/ParticleSet.hpp"
#include <filesystem>

namespace sph {

struct StateHeader {
    int dimension = 0;
    std::uint64_t count = 0;
    TimeState time;
    CaseMeta meta;
};

template <int D>
void writeState(const std::filesystem::path& file, const ParticleSet<D>& ps, const TimeState& ts,
                const CaseMeta& meta);

// Reads only the header (throws InputError on a missing, truncated or foreign file).
StateHeader readStateHeader(const std::filesystem::path& file);

// Throws InputError if the file's dimension differs from D, or on any corruption.
template <int D>
void readState(const std::filesystem::path& file, ParticleSet<D>& ps, TimeState& ts, CaseMeta& meta);

} // namespace sph
