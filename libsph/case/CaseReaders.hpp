#pragma once
// Readers for the case dictionaries. Each reads <caseDir>/<constant|system>/<name>, validates every key and
// value and returns a plain struct. Any problem throws InputError("file:line: key: what is wrong"): unknown
// keys (with the nearest valid key suggested), missing required keys, wrong types, out-of-range or inconsistent
// values, a missing file, invalid YAML.
// system/probesDict is read by readProbesSettings (post/ProbesSettings.hpp), next to the probes it sets up.
#include "case/CaseConfig.hpp"
#include "core/Error.hpp"
#include <filesystem>

namespace sph {

TransportProperties readTransportProperties(const std::filesystem::path& caseDir);
Gravity readGravity(const std::filesystem::path& caseDir);
ControlDict readControlDict(const std::filesystem::path& caseDir);
SphSchemes readSphSchemes(const std::filesystem::path& caseDir);
SeedDict readSeedDict(const std::filesystem::path& caseDir);
SurgeFrontDict readSurgeFrontDict(const std::filesystem::path& caseDir);

} // namespace sph
