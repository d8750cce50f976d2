#pragma once
// What the post-processing utilities (surgeFront, probes) share: the OpenFOAM-style command line, the loop
// over every written time and the OpenFOAM probes file layout.
#include "case/CaseConfig.hpp"
#include "core/Error.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

struct UtilityArgs {
    std::filesystem::path caseDir = ".";
    bool help = false;
};

// Accepts "-case DIR" and "-help" (also "--help"); throws sph::Error on anything else.
UtilityArgs parseUtilityArgs(int argc, char** argv);

// The D of a ParticleSet<D> type, for the generic lambdas given to forEachTimeState.
template <class PS> struct ParticleSetDimension;
template <int D> struct ParticleSetDimension<ParticleSet<D>> { static constexpr int value = D; };
template <class PS>
inline constexpr int particleSetDimension = ParticleSetDimension<std::remove_cvref_t<PS>>::value;

// Calls f(timeDir, ps, ts, meta) for every time directory in time order, with ps a ParticleSet<2> or
// ParticleSet<3> according to the state file (so f is a generic lambda). Throws sph::Error when the case has
// no time directory, and InputError for an unreadable state. Returns the number of times visited.
template <class F> std::size_t forEachTimeState(const std::filesystem::path& caseDir, F&& f) {
    const auto times = listTimeDirectories(caseDir);
    if (times.empty())
        throw Error("no time directories with a '" + std::string(kStateFileName) + "' state file in " +
                    caseDir.string());
    for (const TimeDirectory& td : times) {
        const auto file = td.path / kStateFileName;
        const StateHeader h = readStateHeader(file);
        TimeState ts;
        CaseMeta meta;
        if (h.dimension == 2) {
            ParticleSet<2> ps;
            readState<2>(file, ps, ts, meta);
            f(td, ps, ts, meta);
        } else {
            ParticleSet<3> ps;
            readState<3>(file, ps, ts, meta);
            f(td, ps, ts, meta);
        }
    }
    return times.size();
}

// An OpenFOAM probes file (postProcessing/probes/<startTime>/<field>):
//   # Probe 0 (x y z)
//   ...
//   #       Time       0       1 ...
//   <time> <value of probe 0> <value of probe 1> ...
// rows[i] holds one value per probe for times[i]. Each of `notes` is written first as a "# <note>" line (what
// was sampled and how it was averaged); readers of the OpenFOAM format skip '#' lines.
std::string probesTable(const std::vector<Point3>& positions, const std::vector<double>& times,
                        const std::vector<std::vector<double>>& rows,
                        const std::vector<std::string>& notes = {});

// The two parts of probesTable: the '#' lines, and one row (for files appended to during a run).
std::string probesTableHeader(const std::vector<Point3>& positions, const std::vector<std::string>& notes);
std::string probesTableRow(double time, const std::vector<double>& values);

// Prints "--> sphFoam FATAL ERROR: <message>" to stderr (the one place errors reach the user).
void printFatalError(const std::string& message);

// The main of a post-processing utility: parse(argc, argv) gives arguments with a `help` flag; -help prints
// `usage` and exits 0, otherwise run(args) gives the exit code. Every error thrown reaches the user as one
// FATAL ERROR line and exit code 1 (only main exits: the library throws).
template <class Parse, class Run>
int utilityMain(int argc, char** argv, const char* usage, Parse&& parse, Run&& run) {
    try {
        const auto args = parse(argc, argv);
        if (args.help) {
            std::cout << usage;
            return 0;
        }
        return run(args);
    } catch (const std::exception& e) {
        printFatalError(e.what());
        return 1;
    }
}

} // namespace sph
