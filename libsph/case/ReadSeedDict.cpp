// system/seedDict: the geometry the pre-processor seeds particles into.
#include "case/CaseReaders.hpp"
#include "case/Dictionary.hpp"
#include <fmt/format.h>

namespace sph {
namespace fs = std::filesystem;

namespace {

constexpr const char* kAxis[] = {"x", "y", "z"};

// More fluid particles than this cannot be indexed by the 32-bit counts the engines use.
constexpr double kMaxFluidParticles = 2e9;

Box readBox(Dictionary& d, const std::string& name, int dimension) {
    Box b;
    b.name = name;
    b.min = d.point("min", dimension);
    b.max = d.point("max", dimension);
    for (int k = 0; k < dimension; ++k)
        if (!(b.min[k] < b.max[k]))
            throw d.error("max",
                          fmt::format("must exceed min in every component, but {} max = {} <= min = {}",
                                      kAxis[k], formatNumber(b.max[k]), formatNumber(b.min[k])));
    return b;
}

BoundaryShape readBoundary(Dictionary& d, int dimension) {
    d.allowKeys({"name", "type", "spacing", "points", "min", "max", "layers", "layerSide", "openTop"});
    BoundaryShape s;
    s.name = d.word("name");
    s.type = d.choice<BoundaryShape::Type>(
        "type", {{"polyline", BoundaryShape::Type::polyline}, {"box", BoundaryShape::Type::box}});
    s.spacing = d.number("spacing", Range::positive());
    s.layers = static_cast<int>(d.integer("layers", 1, Range::closed(1, 1000)));
    using Side = BoundaryShape::LayerSide;
    if (s.type == BoundaryShape::Type::polyline) {
        // No default: which side is the fluid's depends on the order of the points.
        if (s.layers > 1 || d.has("layerSide"))
            s.layerSide = d.choice<Side>("layerSide", {{"left", Side::left}, {"right", Side::right}});
        if (d.has("openTop"))
            throw d.error("openTop", "belongs to type box; a polyline is open where its points end");
    } else {
        s.layerSide = d.choice<Side>("layerSide", Side::outside,
                                     {{"outside", Side::outside}, {"inside", Side::inside}});
        s.openTop = d.boolean("openTop", false);
    }
    if (s.type == BoundaryShape::Type::polyline) {
        if (dimension == 3)
            throw d.error("type", "polyline boundaries are 2D only; in 3D use type box");
        for (const char* boxKey : {"min", "max"})
            if (d.has(boxKey))
                throw d.error(boxKey, "belongs to type box; a polyline takes points");
        if (!d.has("points"))
            (void)d.value("points"); // absent: report it as missing rather than as too short
        s.points = d.pointList("points", dimension);
        if (s.points.size() < 2)
            throw d.error("points",
                          fmt::format("a polyline needs at least 2 points, got {}", s.points.size()));
    } else {
        if (d.has("points"))
            throw d.error("points", "belongs to type polyline; a box takes min and max");
        s.box = readBox(d, s.name, dimension);
    }
    d.finish();
    return s;
}

} // namespace

SeedDict readSeedDict(const fs::path& caseDir) {
    Dictionary d = Dictionary::load(caseDir / "system" / "seedDict");
    d.allowKeys({"dimension", "dx", "domain", "fluidBlocks", "boundaries", "hydrostatic"});
    SeedDict s;
    const long dimension = d.integer("dimension", s.dimension, Range::any());
    if (dimension != 2 && dimension != 3)
        throw d.error("dimension", "must be 2 or 3, got " + std::to_string(dimension));
    s.dimension = static_cast<int>(dimension);
    const int D = s.dimension;
    s.dx = d.number("dx", Range::positive());

    if (!d.has("domain"))
        (void)d.value("domain");
    Dictionary domain = d.subDict("domain");
    domain.allowKeys({"min", "max"});
    s.domain = readBox(domain, "domain", D);
    domain.finish();

    if (!d.has("fluidBlocks"))
        (void)d.value("fluidBlocks");
    auto blocks = d.dictList("fluidBlocks");
    if (blocks.empty())
        throw d.error("fluidBlocks", "at least one fluid block is required");
    double particles = 0;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        Dictionary& b = blocks[i];
        b.allowKeys({"name", "min", "max"});
        const std::string name = b.word("name", "block" + std::to_string(i));
        Box box = readBox(b, name, D);
        b.finish();
        for (int k = 0; k < D; ++k)
            if (box.min[k] < s.domain.min[k] || box.max[k] > s.domain.max[k])
                throw b.errorAt(
                    b.line(), "",
                    fmt::format("fluid block '{}' lies outside the domain ({} from {} to {}, domain "
                                "{} to {})",
                                name, kAxis[k], formatNumber(box.min[k]), formatNumber(box.max[k]),
                                formatNumber(s.domain.min[k]), formatNumber(s.domain.max[k])));
        double n = 1;
        for (int k = 0; k < D; ++k)
            n *= (box.max[k] - box.min[k]) / s.dx;
        particles += n;
        s.fluidBlocks.push_back(box);
    }
    // Checked before seeding so a wrong dx fails at once instead of after exhausting memory.
    if (particles > kMaxFluidParticles)
        throw d.error("dx",
                      fmt::format("dx = {} gives about {:.3g} fluid particles, more than the limit of 2e9",
                                  formatNumber(s.dx), particles));

    for (auto& b : d.dictList("boundaries"))
        s.boundaries.push_back(readBoundary(b, D));

    Dictionary hydro = d.subDict("hydrostatic");
    hydro.allowKeys({"enabled", "freeSurface", "boundaries"});
    s.hydrostatic = hydro.boolean("enabled", s.hydrostatic);
    s.hydrostaticBoundaries = hydro.boolean("boundaries", s.hydrostaticBoundaries);
    if (s.hydrostaticBoundaries && !s.hydrostatic)
        throw hydro.error("boundaries",
                          "needs enabled: yes (the boundary density continues the fluid's profile)");
    s.freeSurface = hydro.optionalNumber("freeSurface");
    hydro.finish();

    d.finish();
    return s;
}

} // namespace sph
