// probes: pressure probes, wall pressure sensors and free-surface height gauges for every written time, in
// OpenFOAM's probes layout.
// Input: system/probesDict, constant/transportProperties, constant/g; for wall sensors with
// wallPressureMethod boundaryForce also system/sphSchemes and system/controlDict, for the solver's kernel, h
// and boundary model.
// Output: postProcessing/probes/<startTime>/p (Pa), .../pWall (Pa) and .../height (m above the floor).
#include "case/CaseReaders.hpp"
#include "case/ResolveTait.hpp"
#include "io/AtomicFile.hpp"
#include "post/PostUtility.hpp"
#include "post/ProbeSampler.hpp"
#include "post/ProbesSettings.hpp"
#include "post/WallPressureProbe.hpp"
#include "run/CaseSetup.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <iostream>
#include <optional>

namespace {

const char* kUsage = R"(Usage: probes [-case DIR] [-help]

Samples every time directory of the case and writes, in OpenFOAM's probes format,
  postProcessing/probes/<startTime>/p        Pa, point probes: Shepard-normalised SPH interpolation over fluid
                                             particles (Wendland C2, h = 1.3 dx); 0 where the probe is dry
  postProcessing/probes/<startTime>/pWall    Pa, wall sensors (wallPressureMethod): shepard (the default),
                                             the point interpolation averaged over a segment (2D) or disc (3D)
                                             of the wall moved offset (default 2.6 dx) into the fluid, dry
                                             points as 0; extrapolated, at the same points a first-order
                                             corrected linear fit extrapolated back to the face; boundaryForce,
                                             the normal force of the fluid on the
                                             boundary particles behind the segment or disc, per area
  postProcessing/probes/<startTime>/height   m, free-surface height above the floor along a vertical line
p and pWall are averaged over a centred time window when timeWindow > 0; each file's '#' header says how.
Reads system/probesDict, constant/transportProperties and constant/g, and for boundaryForce wall sensors
system/sphSchemes and system/controlDict (the solver's kernel, h and boundary model).

Options:
  -case DIR   case directory (default: the current directory)
  -help       print this text and exit
)";

std::string timeAveragingNote(double window) {
    return window > 0 ? fmt::format("time averaging: centred moving average over the written times within "
                                    "+-{:g} s (timeWindow {:g} s)",
                                    window / 2, window)
                      : std::string("time averaging: none (timeWindow 0), one value per written time");
}

// The readings of every written time, through the sampler sphFoam uses during the run (ProbeSampler.hpp).
struct Series {
    std::vector<double> times;
    std::vector<std::vector<double>> p, pWall, height;
    std::size_t dry = 0;
};

template <int D>
void writeTables(const sph::ProbeSampler<D>& sampler, const Series& s, const std::filesystem::path& dir,
                 std::vector<std::filesystem::path>& written) {
    const auto& settings = sampler.settings();
    const std::string timeNote = timeAveragingNote(settings.timeWindow);
    const auto table = [&](const char* name, const std::vector<sph::Point3>& positions,
                           const std::vector<std::vector<double>>& rows,
                           const std::vector<std::string>& notes) {
        written.push_back(dir / name);
        const auto text = sph::probesTable(positions, s.times, rows, notes);
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << text; });
    };
    if (!settings.points.pressureProbes.empty())
        table("p", sampler.pressurePositions(), sph::centredMovingAverage(s.times, s.p, settings.timeWindow),
              sampler.pressureNotes(timeNote));
    if (!settings.wallProbes.empty())
        table("pWall", sampler.wallPositions(),
              sph::centredMovingAverage(s.times, s.pWall, settings.timeWindow), sampler.wallNotes(timeNote));
    if (!sampler.gaugePositions().empty())
        table("height", sampler.gaugePositions(), s.height, sampler.heightNotes("time averaging: none"));
}

int run(const sph::UtilityArgs& args) {
    const auto settings = sph::readProbesSettings(args.caseDir);
    const auto transport = sph::readTransportProperties(args.caseDir);
    const auto g = sph::readGravity(args.caseDir);
    bool wallForce = false;
    for (const auto& w : settings.wallProbes)
        wallForce =
            wallForce || w.method.value_or(settings.wallMethod) == sph::WallPressureMethod::boundaryForce;
    // The solver's dictionaries, for the pair forces of the boundaryForce method: the same kernel, h,
    // equation of state and boundary model as the run (makeEngineSettings is what sphFoam uses).
    std::optional<sph::CaseDictionaries> solverDicts;
    if (wallForce)
        solverDicts = sph::readCaseDictionaries(args.caseDir);

    std::optional<std::string> startTime;
    std::optional<sph::ProbeSampler<2>> sampler2;
    std::optional<sph::ProbeSampler<3>> sampler3;
    Series series;
    sph::forEachTimeState(args.caseDir, [&](const sph::TimeDirectory& td, const auto& ps,
                                            const sph::TimeState& ts, const sph::CaseMeta& meta) {
        constexpr int D = sph::particleSetDimension<decltype(ps)>;
        auto& sampler = [&]() -> std::optional<sph::ProbeSampler<D>>& {
            if constexpr (D == 2)
                return sampler2;
            else
                return sampler3;
        }();
        if (!startTime) {
            startTime = sph::timeName(td.time);
            std::optional<sph::SphParams<D, double>> prm;
            if (wallForce)
                prm = sph::makeEngineSettings<D>(*solverDicts, meta).params;
            sampler.emplace(settings, sph::resolveTait(transport, g, meta), meta, prm, ps);
        } else if (!sampler) {
            throw sph::Error("time directory " + td.path.string() + " is " + std::to_string(D) +
                             "D but the first time directory is not");
        }
        const sph::ProbeReadings r = sampler->sample(ps);
        series.times.push_back(ts.time);
        series.p.push_back(r.p);
        series.pWall.push_back(r.pWall);
        series.height.push_back(r.height);
        series.dry += r.dry;
    });

    const auto dir = args.caseDir / "postProcessing" / "probes" / *startTime;
    std::vector<std::filesystem::path> written;
    if (sampler2)
        writeTables(*sampler2, series, dir, written);
    else
        writeTables(*sampler3, series, dir, written);
    const std::size_t lines =
        sampler2 ? sampler2->gaugePositions().size() : sampler3->gaugePositions().size();

    std::cout << fmt::format("probes: {} times ({} .. {} s), {} pressure probes ({} dry readings), {} wall "
                             "pressure probes, {} height gauges\n",
                             series.times.size(), series.times.front(), series.times.back(),
                             settings.points.pressureProbes.size(), series.dry, settings.wallProbes.size(),
                             lines);
    if (!settings.wallProbes.empty() || !settings.points.pressureProbes.empty())
        std::cout << "  " << timeAveragingNote(settings.timeWindow) << '\n';
    for (const auto& f : written)
        std::cout << "  written " << f.string() << '\n';
    if (written.empty())
        std::cout << "  nothing to write: probesDict lists no probes\n";
    std::cout << "End\n";
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    return sph::utilityMain(argc, argv, kUsage, sph::parseUtilityArgs, run);
}
