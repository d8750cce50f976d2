#pragma once
// The few OpenFOAM-style options every sphFoam tool takes (-case DIR, -help) plus tool-specific ones, and the
// one place that turns an exception into "--> sphFoam FATAL ERROR" and a non-zero exit code.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace sph {

struct CommandLine {
    std::filesystem::path caseDir = ".";
    std::map<std::string, std::string> options; // "-engine" -> "cuda"
    std::vector<std::string> flags;             // "-parallel"
    bool help = false;

    bool has(const std::string& flag) const;
    std::string get(const std::string& opt, const std::string& fallback) const;
};

struct ToolDescription {
    std::string name;
    std::string purpose;
    std::vector<std::pair<std::string, std::string>> valueOptions; // {"-engine", "auto|cpu|cuda  override ..."}
    std::vector<std::pair<std::string, std::string>> flagOptions;
};

// Throws sph::Error on an unknown option or a missing value.
CommandLine parseCommandLine(int argc, char** argv, const ToolDescription& tool);

// Runs body(cmd); returns 0, or prints the error as one message to stderr and returns 1.
int runTool(int argc, char** argv, const ToolDescription& tool, const std::function<void(const CommandLine&)>& body);

} // namespace sph
