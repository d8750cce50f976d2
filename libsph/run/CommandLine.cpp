#include "run/CommandLine.hpp"
#include "core/Error.hpp"
#include <algorithm>
#include <fmt/format.h>
#include <iostream>

namespace sph {

bool CommandLine::has(const std::string& flag) const {
    return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::string CommandLine::get(const std::string& opt, const std::string& fallback) const {
    auto it = options.find(opt);
    return it == options.end() ? fallback : it->second;
}

static void printUsage(const ToolDescription& t) {
    fmt::print("Usage: {} [OPTIONS]\n{}\n\nOptions:\n  -case DIR     case directory (default: .)\n", t.name, t.purpose);
    for (const auto& [o, d] : t.valueOptions) fmt::print("  {:<13} {}\n", o, d);
    for (const auto& [o, d] : t.flagOptions) fmt::print("  {:<13} {}\n", o, d);
    fmt::print("  -help         print this message\n");
}

CommandLine parseCommandLine(int argc, char** argv, const ToolDescription& tool) {
    CommandLine cmd;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "-help" || a == "--help" || a == "-h") {
            cmd.help = true;
            continue;
        }
        auto needsValue = [&](const std::string& name) {
            if (i + 1 >= argc) throw Error(fmt::format("{}: option {} needs a value", tool.name, name));
            return std::string(argv[++i]);
        };
        if (a == "-case") {
            cmd.caseDir = needsValue(a);
            continue;
        }
        auto isValue = [&](const auto& p) { return p.first == a; };
        if (std::any_of(tool.valueOptions.begin(), tool.valueOptions.end(), isValue)) {
            cmd.options[a] = needsValue(a);
        } else if (std::any_of(tool.flagOptions.begin(), tool.flagOptions.end(), isValue)) {
            cmd.flags.push_back(a);
        } else {
            throw Error(fmt::format("{}: unknown option '{}' (see {} -help)", tool.name, a, tool.name));
        }
    }
    return cmd;
}

int runTool(int argc, char** argv, const ToolDescription& tool, const std::function<void(const CommandLine&)>& body) {
    try {
        CommandLine cmd = parseCommandLine(argc, argv, tool);
        if (cmd.help) {
            printUsage(tool);
            return 0;
        }
        body(cmd);
        return 0;
    } catch (const std::exception& e) {
        std::cout.flush();
        std::cerr << "\n--> sphFoam FATAL ERROR (" << tool.name << ")\n    " << e.what() << "\n" << std::endl;
        return 1;
    }
}

} // namespace sph
