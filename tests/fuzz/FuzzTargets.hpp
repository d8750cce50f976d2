#pragma once
// What the libFuzzer targets (fuzzDictionary.cpp, fuzzStateFile.cpp) do with one input, shared with the unit
// test that replays the seed corpus and every crash input found so far
// (tests/unit/test_reliability_fuzz.cpp). The contract under test: any bytes either read successfully or give
// a clean sph::Error (InputError); any other exception escapes (libFuzzer reports it as a crash, the unit
// test as a failure), and ASan/UBSan catch memory and undefined-behaviour errors in the fuzz build.
#include "case/CaseReaders.hpp"
#include "core/Error.hpp"
#include "io/StateFile.hpp"
#include "post/ProbesSettings.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sph::fuzz {

namespace fs = std::filesystem;

struct DictionaryTarget {
    const char* dir;  // "constant" or "system"
    const char* name; // file name
    void (*read)(const fs::path& caseDir);
};

// An input's first byte picks the dictionary, (byte + 1) mod 7, so that the digits '0'..'6' the seeds start
// with are the entries of this table in order ('0' = 48); the rest is the file's text.
inline const std::array<DictionaryTarget, 7>& dictionaryTargets() {
    static const std::array<DictionaryTarget, 7> t = {{
        {"system", "seedDict", [](const fs::path& c) { (void)readSeedDict(c); }},
        {"constant", "transportProperties", [](const fs::path& c) { (void)readTransportProperties(c); }},
        {"constant", "g", [](const fs::path& c) { (void)readGravity(c); }},
        {"system", "controlDict", [](const fs::path& c) { (void)readControlDict(c); }},
        {"system", "sphSchemes", [](const fs::path& c) { (void)readSphSchemes(c); }},
        {"system", "probesDict", [](const fs::path& c) { (void)readProbesSettings(c); }},
        {"system", "surgeFrontDict", [](const fs::path& c) { (void)readSurgeFrontDict(c); }},
    }};
    return t;
}

inline const DictionaryTarget& dictionaryTargetOf(const std::uint8_t* data, std::size_t size) {
    return dictionaryTargets()[size ? (unsigned(data[0]) + 1u) % 7u : 0];
}

// Writes the input as the chosen dictionary of the case directory scratchCase and runs its reader.
// Returns true when it was accepted, false on an sph::Error; anything else propagates.
inline bool feedDictionary(const std::uint8_t* data, std::size_t size, const fs::path& scratchCase) {
    const DictionaryTarget& t = dictionaryTargetOf(data, size);
    fs::create_directories(scratchCase / t.dir);
    {
        std::ofstream os(scratchCase / t.dir / t.name, std::ios::binary | std::ios::trunc);
        if (size > 1)
            os.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
    }
    try {
        t.read(scratchCase);
        return true;
    } catch (const Error&) {
        return false;
    }
}

// FNV-1a 64 over [data, data + n): the state file's checksum (io/StateFile.cpp), so that a mutated body can
// be given a valid trailer and reach the parsing behind the checksum test.
inline std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t n) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= data[i];
        h *= 1099511628211ull;
    }
    return h;
}

template <int D> bool parseAs(const std::vector<std::uint8_t>& bytes) {
    ParticleSet<D> ps;
    TimeState ts;
    CaseMeta meta;
    CarriedState<D> carried;
    try {
        parseState<D>("fuzz-input", bytes.data(), bytes.size(), ps, ts, meta, &carried);
    } catch (const Error&) {
        return false;
    }
    // a successful read must be self-consistent
    bool ok = ps.e.size() == ps.size() && ps.id.size() == ps.size() && ps.kind.size() == ps.size();
    ok = ok && (carried.empty() || carried.size() == ps.size());
    if (!ok)
        throw std::logic_error("parseState returned arrays of different sizes");
    return true;
}

// The input as a state file, read as 2D and as 3D; then the same with the checksum fixed up (the last 16
// bytes are the trailer). Returns how many of the four reads succeeded.
inline int feedStateFile(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> bytes(data, data + size);
    int ok = int(parseAs<2>(bytes)) + int(parseAs<3>(bytes));
    if (size >= 16) {
        const std::uint64_t h = fnv1a64(bytes.data(), size - 16);
        for (int k = 0; k < 8; ++k)
            bytes[size - 16 + std::size_t(k)] = std::uint8_t(h >> (8 * k)); // little-endian
        ok += int(parseAs<2>(bytes)) + int(parseAs<3>(bytes));
    }
    return ok;
}

} // namespace sph::fuzz
