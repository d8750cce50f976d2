// Readers of the small dictionaries; seedDict, the largest, is in ReadSeedDict.cpp.
#include "case/CaseReaders.hpp"
#include "case/Dictionary.hpp"
#include <cmath>
#include <fmt/format.h>

namespace sph {
namespace fs = std::filesystem;

TransportProperties readTransportProperties(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "constant" / "transportProperties");
    d.allowKeys({"rho0", "gamma", "c0", "B", "c0Factor", "alpha", "beta", "viscosityModel", "nu"});
    TransportProperties t;
    t.rho0 = d.number("rho0", Range::positive());
    t.gamma = d.number("gamma", t.gamma, Range::atLeast(1));
    t.c0 = d.optionalNumber("c0", Range::positive());
    t.B = d.optionalNumber("B", Range::positive());
    if (t.c0 && t.B) {
        // Blame the one given last: the user most likely added it without removing the other.
        const char* second = d.lineOf("c0") > d.lineOf("B") ? "c0" : "B";
        throw d.error(second, "c0 and B are both given; give only one (B = rho0 c0^2 / gamma)");
    }
    t.c0Factor = d.number("c0Factor", t.c0Factor, Range::positive());
    t.alpha = d.number("alpha", t.alpha, Range::nonNegative());
    t.beta = d.number("beta", t.beta, Range::nonNegative());
    t.viscosityModel =
        d.choice("viscosityModel", t.viscosityModel,
                 {{"artificial", ViscosityModel::artificial}, {"laminar", ViscosityModel::laminar}});
    t.nu = d.number("nu", t.nu, Range::nonNegative());
    d.finish();
    return t;
}

Gravity readGravity(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "constant" / "g");
    d.allowKeys({"value"});
    Gravity g;
    // Three components even in 2D, so a 2D case cannot silently drop a z component someone meant.
    g.value = d.point("value", 3);
    d.finish();
    return g;
}

namespace {

// controlDict writeSteps: a list of step numbers, each a whole number > 0, strictly increasing
// (a repeated or unordered list is more likely a typo than a wish).
std::vector<long> readWriteSteps(Dictionary& d) {
    std::vector<long> steps;
    const int line = d.lineOf("writeSteps");
    const auto items = d.sequence("writeSteps");
    for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string key = fmt::format("writeSteps[{}]", i);
        const int at = Dictionary::lineOf(items[i], line);
        const double x = d.toNumber(items[i], key, at);
        if (x < 1 || x != std::floor(x) || x > 1e15)
            throw d.errorAt(at, key, fmt::format("{}: expected a whole number of steps >= 1", x));
        if (!steps.empty() && long(x) <= steps.back())
            throw d.errorAt(at, key,
                            fmt::format("{} after {}: the steps must be listed in increasing order", long(x),
                                        steps.back()));
        steps.push_back(long(x));
    }
    return steps;
}

} // namespace

ControlDict readControlDict(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "system" / "controlDict");
    d.allowKeys({"engine", "startFrom", "endTime", "deltaT", "adjustTimeStep", "maxCo", "maxDeltaT",
                 "writeInterval", "writeFormat", "maxSteps", "rhoMinFactor", "rhoMaxFactor", "minDeltaT",
                 "maxOutOfDomainFraction", "writeSteps", "probeInterval"});
    ControlDict c;
    c.engine = d.choice(
        "engine", c.engine,
        {{"auto", EngineChoice::automatic}, {"cpu", EngineChoice::cpu}, {"cuda", EngineChoice::cuda}});
    c.startFrom = d.choice("startFrom", c.startFrom,
                           {{"startTime", StartFrom::startTime}, {"latestTime", StartFrom::latestTime}});
    c.endTime = d.number("endTime", Range::positive());
    c.deltaT = d.number("deltaT", Range::positive());
    c.adjustTimeStep = d.boolean("adjustTimeStep", c.adjustTimeStep);
    c.maxCo = d.number("maxCo", c.maxCo, Range::leftOpen(0, 1));
    c.maxDeltaT = d.number("maxDeltaT", c.maxDeltaT, Range::positive());
    c.writeInterval = d.number("writeInterval", Range::positive());
    c.writeFormat = d.choice("writeFormat", c.writeFormat,
                             {{"binary", WriteFormat::binary}, {"ascii", WriteFormat::ascii}});
    c.maxSteps = d.optionalInteger("maxSteps", Range::positive());
    c.writeSteps = readWriteSteps(d);
    c.rhoMinFactor = d.number("rhoMinFactor", c.rhoMinFactor, Range{0, 1, true, true, true, true});
    c.rhoMaxFactor = d.number("rhoMaxFactor", c.rhoMaxFactor, Range{1, 0, true, false, true, false});
    c.minDeltaT = d.number("minDeltaT", c.minDeltaT, Range::positive());
    if (c.minDeltaT > c.deltaT)
        throw d.error(d.has("minDeltaT") ? "minDeltaT" : "deltaT",
                      "minDeltaT must not exceed deltaT (the first step would already be a fault)");
    c.maxOutOfDomainFraction =
        d.number("maxOutOfDomainFraction", c.maxOutOfDomainFraction, Range::closed(0, 1));
    c.probeInterval = d.number("probeInterval", c.probeInterval, Range::nonNegative());
    if (c.probeInterval > 0 && !fs::exists(caseDir / "system" / "probesDict"))
        throw d.error("probeInterval", "samples the probes of system/probesDict during the run, but " +
                                           (caseDir / "system" / "probesDict").string() + " does not exist");
    d.finish();
    return c;
}

SphSchemes readSphSchemes(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "system" / "sphSchemes");
    d.allowKeys({"kernel", "hOverDx", "neighbourSearch", "integrator", "xsph", "boundaryForce", "gpu",
                 "densityDiffusion"});
    SphSchemes s;
    s.kernel = d.choice("kernel", s.kernel,
                        {{"gaussian", KernelType::gaussian},
                         {"wendlandC2", KernelType::wendlandC2},
                         {"cubicSpline", KernelType::cubicSpline}});
    // h < dx leaves too few neighbours inside the support for the summations to mean anything.
    s.hOverDx = d.number("hOverDx", s.hOverDx, Range::atLeast(1));
    s.neighbourSearch =
        d.choice("neighbourSearch", s.neighbourSearch,
                 {{"cellList", NeighbourSearch::cellList}, {"allPairs", NeighbourSearch::allPairs}});
    s.integrator = d.choice("integrator", s.integrator,
                            {{"predictorCorrector", IntegratorType::predictorCorrector},
                             {"leapfrog", IntegratorType::leapfrog},
                             {"symplectic", IntegratorType::symplectic}});

    Dictionary xsph = d.subDict("xsph");
    xsph.allowKeys({"epsilon"});
    s.xsphEpsilon = xsph.number("epsilon", s.xsphEpsilon, Range::closed(0, 1));
    xsph.finish();

    Dictionary bf = d.subDict("boundaryForce");
    bf.allowKeys({"type", "D", "p1", "p2", "r0", "determinantLimit", "kernelSumLimit"});
    // lennardJones (Monaghan 1994), dynamic boundary particles (DBC, Crespo et al. 2007) or modified dynamic
    // boundary particles (mDBC, English et al. 2022); D, p1, p2, r0 are read (and checked) either way, and
    // used only by lennardJones; determinantLimit and kernelSumLimit likewise, used only by mdbc.
    s.boundaryType = bf.choice("type", s.boundaryType,
                               {{"lennardJones", BoundaryType::lennardJones},
                                {"dynamic", BoundaryType::dynamic},
                                {"mdbc", BoundaryType::mdbc}});
    s.mdbcDeterminantLimit = bf.number("determinantLimit", s.mdbcDeterminantLimit, Range::nonNegative());
    s.mdbcKernelSumLimit = bf.number("kernelSumLimit", s.mdbcKernelSumLimit, Range::closed(0, 1));
    s.ljD = bf.number("D", s.ljD, Range::nonNegative());
    // The upper bound only keeps the exponents in an int; physical choices are (12, 4) or (4, 2).
    s.ljP1 = static_cast<int>(bf.integer("p1", s.ljP1, Range::leftOpen(0, 1000)));
    s.ljP2 = static_cast<int>(bf.integer("p2", s.ljP2, Range::leftOpen(0, 1000)));
    if (s.ljP1 <= s.ljP2) {
        // The force must be repulsive at short range, which needs the first exponent to dominate.
        const char* key = bf.has("p2") ? "p2" : "p1";
        throw bf.error(key, "p1 must be greater than p2 (p1 = " + std::to_string(s.ljP1) +
                                ", p2 = " + std::to_string(s.ljP2) + ")");
    }
    s.ljR0 = bf.optionalNumber("r0", Range::positive());
    bf.finish();

    Dictionary dd = d.subDict("densityDiffusion");
    dd.allowKeys({"type", "delta"});
    s.densityDiffusion = dd.choice("type", s.densityDiffusion,
                                   {{"none", DensityDiffusionType::none},
                                    {"molteni2009", DensityDiffusionType::molteni2009},
                                    {"fourtakas2019", DensityDiffusionType::fourtakas2019}});
    s.densityDiffusionDelta = dd.number("delta", s.densityDiffusionDelta, Range::closed(0, 1));
    dd.finish();

    Dictionary gpu = d.subDict("gpu");
    gpu.allowKeys({"verletSkin", "positions"});
    s.verletSkin = gpu.number("verletSkin", s.verletSkin, Range::closed(0, 1));
    s.compensatedPositions =
        gpu.choice("positions", s.compensatedPositions, {{"float", false}, {"compensated", true}});
    gpu.finish();

    d.finish();
    return s;
}

SurgeFrontDict readSurgeFrontDict(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "system" / "surgeFrontDict");
    d.allowKeys({"columnWidth", "originX", "floorBand", "maxGap", "minDepth"});
    SurgeFrontDict s;
    s.columnWidth = d.number("columnWidth", Range::positive());
    s.originX = d.number("originX", s.originX, Range::any());
    s.floorBand = d.number("floorBand", s.floorBand, Range::nonNegative());
    s.maxGap = d.number("maxGap", s.maxGap, Range::nonNegative());
    s.minDepth = d.number("minDepth", s.minDepth, Range::nonNegative());
    d.finish();
    return s;
}

} // namespace sph
