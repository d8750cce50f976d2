#include "parallel/DecomposeParDict.hpp"
#include "case/Dictionary.hpp"
#include <fmt/format.h>

namespace sph {

std::string axisName(int axis) {
    return axis == 0 ? "x" : axis == 1 ? "y" : "z";
}

DecomposeParDict readDecomposeParDict(const std::filesystem::path& caseDir, int dimension,
                                      std::optional<int> ranks) {
    Dictionary d = Dictionary::load(caseDir / "system" / "decomposeParDict");
    d.allowKeys({"numberOfSubdomains", "method", "axis", "migrationInterval", "balancedCoeffs"});
    DecomposeParDict p;
    // The upper bound only keeps the count in an int.
    p.numberOfSubdomains = int(d.integer("numberOfSubdomains", Range::closed(1, 1 << 20)));
    if (ranks && *ranks != p.numberOfSubdomains)
        throw d.error(
            "numberOfSubdomains",
            fmt::format("is {} but sphFoam -parallel runs on {} MPI rank{}; start it with mpirun -np {} "
                        "or set numberOfSubdomains: {}",
                        p.numberOfSubdomains, *ranks, *ranks == 1 ? "" : "s", p.numberOfSubdomains, *ranks));
    p.method = d.choice<DecompositionMethod>(
        "method", {{"simple", DecompositionMethod::simple}, {"balanced", DecompositionMethod::balanced}});
    p.axis = d.choice("axis", 0, {{"x", 0}, {"y", 1}, {"z", 2}});
    if (p.axis >= dimension)
        throw d.error("axis", fmt::format("is z but the case is {}D (use x or y)", dimension));
    p.migrationIntervalGiven = d.has("migrationInterval");
    p.migrationInterval = d.integer("migrationInterval", p.migrationInterval, Range::closed(1, 1e9));
    // balancedCoeffs belongs to method balanced only: left unread otherwise, finish() reports it "not used
    // here".
    if (p.method == DecompositionMethod::balanced) {
        Dictionary b = d.subDict("balancedCoeffs");
        b.allowKeys({"rebalanceInterval"});
        p.rebalanceInterval = b.integer("rebalanceInterval", p.rebalanceInterval, Range::closed(1, 1e9));
        b.finish();
    }
    d.finish();
    return p;
}

} // namespace sph
