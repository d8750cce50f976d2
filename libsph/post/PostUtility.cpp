#include "post/PostUtility.hpp"

#include <fmt/format.h>
#include <iostream>
#include <iterator>

namespace sph {

UtilityArgs parseUtilityArgs(int argc, char** argv) {
    UtilityArgs a;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-help" || arg == "--help") {
            a.help = true;
        } else if (arg == "-case") {
            if (i + 1 >= argc)
                throw Error("option -case needs a directory");
            a.caseDir = argv[++i];
        } else {
            throw Error("unknown option '" + arg + "' (see -help)");
        }
    }
    return a;
}

std::string probesTableHeader(const std::vector<Point3>& positions, const std::vector<std::string>& notes) {
    std::string out;
    auto it = std::back_inserter(out);
    for (const auto& n : notes)
        fmt::format_to(it, "# {}\n", n);
    for (std::size_t i = 0; i < positions.size(); ++i)
        fmt::format_to(it, "# Probe {} ({} {} {})\n", i, positions[i][0], positions[i][1], positions[i][2]);
    fmt::format_to(it, "# {:>14}", "Time");
    for (std::size_t i = 0; i < positions.size(); ++i)
        fmt::format_to(it, " {:>15}", i);
    out += '\n';
    return out;
}

std::string probesTableRow(double time, const std::vector<double>& values) {
    std::string out;
    auto it = std::back_inserter(out);
    fmt::format_to(it, "{:>16.10g}", time);
    for (double v : values)
        fmt::format_to(it, " {:>15.8g}", v);
    out += '\n';
    return out;
}

std::string probesTable(const std::vector<Point3>& positions, const std::vector<double>& times,
                        const std::vector<std::vector<double>>& rows, const std::vector<std::string>& notes) {
    std::string out = probesTableHeader(positions, notes);
    for (std::size_t r = 0; r < times.size(); ++r)
        out += probesTableRow(times[r], rows[r]);
    return out;
}

void printFatalError(const std::string& message) {
    std::cerr << "--> sphFoam FATAL ERROR: " << message << '\n';
}

} // namespace sph
