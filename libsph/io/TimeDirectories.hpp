#pragma once
// OpenFOAM-style time directories: <case>/0, <case>/0.05, ... each holding the state file "particles".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sph {

// The directory name of a time, as OpenFOAM writes it: shortest decimal form that round-trips to 1e-12 s
// (0, 0.05, 1.25, ...).
std::string timeName(double t);

struct TimeDirectory {
    double time;
    std::filesystem::path path; // <case>/<timeName>
};

// Every <case>/<number>/ directory holding a "particles" state file, sorted by time.
std::vector<TimeDirectory> listTimeDirectories(const std::filesystem::path& caseDir);

inline constexpr const char* kStateFileName = "particles";

} // namespace sph
