// probes: pressure probes and free-surface height gauges for every written time, in OpenFOAM's probes layout.
// Input: system/probesDict, constant/transportProperties, constant/g.
// Output: postProcessing/probes/<startTime>/p (Pa) and .../height (m above the floor).
#include "case/CaseReaders.hpp"
#include "case/ResolveTait.hpp"
#include "io/AtomicFile.hpp"
#include "post/HeightGauge.hpp"
#include "post/PostUtility.hpp"
#include "post/ShepardInterpolation.hpp"

#include <fmt/format.h>
#include <iostream>
#include <optional>

namespace {

const char* kUsage = R"(Usage: probes [-case DIR] [-help]

Samples every time directory of the case and writes, in OpenFOAM's probes format,
  postProcessing/probes/<startTime>/p        Pa, Shepard-normalised SPH interpolation over fluid particles
                                             (Wendland C2, h = 1.3 dx); 0 where the probe is dry
  postProcessing/probes/<startTime>/height   m, free-surface height above the floor along a vertical line
Reads system/probesDict (pressureProbes, heightGauges), constant/transportProperties and constant/g.

Options:
  -case DIR   case directory (default: the current directory)
  -help       print this text and exit
)";

// The gauge lines of a case: 2D uses the x positions (plus the x of any (x, z) entries), 3D needs (x, z).
std::vector<sph::Point3> gaugeLines(const sph::ProbesDict& d, int dimension) {
    std::vector<sph::Point3> lines;
    if (dimension == 3 && !d.gaugeX.empty())
        throw sph::Error("probesDict: heightGauges of a 3D case need (x, z) pairs, not single x values");
    for (double x : d.gaugeX) lines.push_back({x, 0, 0});
    for (const auto& p : d.gauges) lines.push_back({p[0], 0, dimension == 3 ? p[2] : 0});
    return lines;
}

int run(const sph::UtilityArgs& args) {
    const auto dict = sph::readProbesDict(args.caseDir);
    const auto transport = sph::readTransportProperties(args.caseDir);
    const auto g = sph::readGravity(args.caseDir);

    std::optional<std::string> startTime;
    std::vector<sph::Point3> lines;
    std::vector<double> times;
    std::vector<std::vector<double>> pRows, hRows;
    std::size_t dryReadings = 0;
    double floorLevel = 0;
    sph::forEachTimeState(args.caseDir, [&](const sph::TimeDirectory& td, const auto& ps, const sph::TimeState& ts,
                                            const sph::CaseMeta& meta) {
        constexpr int D = sph::particleSetDimension<decltype(ps)>;
        if (!startTime) {
            startTime = sph::timeName(td.time);
            lines = gaugeLines(dict, D);
            floorLevel = meta.floorLevel;
        }
        const sph::FluidInterpolator<D> interp(ps, sph::kInterpolationHOverDx * meta.dx);
        const auto pressure = sph::particlePressures(ps, sph::resolveTait(transport, g, meta));

        std::vector<double> pRow;
        for (const auto& p : dict.pressureProbes) {
            std::array<double, D> x;
            for (int k = 0; k < D; ++k) x[k] = p[std::size_t(k)];
            const auto s = interp.interpolate(x, pressure);
            dryReadings += s.dry;
            pRow.push_back(s.value);
        }
        std::vector<double> hRow;
        for (const auto& l : lines) {
            sph::GaugePosition<D> pos;
            pos[0] = l[0];
            if constexpr (D == 3) pos[1] = l[2];
            hRow.push_back(sph::gaugeHeight(interp, pos, meta.floorLevel, meta.dx));
        }
        times.push_back(ts.time);
        pRows.push_back(std::move(pRow));
        hRows.push_back(std::move(hRow));
    });

    const auto dir = args.caseDir / "postProcessing" / "probes" / *startTime;
    std::vector<std::filesystem::path> written;
    if (!dict.pressureProbes.empty()) {
        written.push_back(dir / "p");
        const auto table = sph::probesTable(dict.pressureProbes, times, pRows);
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << table; });
    }
    if (!lines.empty()) {
        // The gauge's probe position is the foot of its line, on the floor.
        for (auto& l : lines) l[1] = floorLevel;
        written.push_back(dir / "height");
        const auto table = sph::probesTable(lines, times, hRows);
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << table; });
    }

    std::cout << fmt::format("probes: {} times ({} .. {} s), {} pressure probes ({} dry readings), {} height "
                             "gauges\n",
                             times.size(), times.front(), times.back(), dict.pressureProbes.size(), dryReadings,
                             lines.size());
    for (const auto& f : written) std::cout << "  written " << f.string() << '\n';
    if (written.empty()) std::cout << "  nothing to write: probesDict lists no probes\n";
    std::cout << "End\n";
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const auto args = sph::parseUtilityArgs(argc, argv);
        if (args.help) {
            std::cout << kUsage;
            return 0;
        }
        return run(args);
    } catch (const std::exception& e) {
        sph::printFatalError(e.what());
        return 1;
    }
}
