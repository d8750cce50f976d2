// probes: pressure probes, wall pressure sensors and free-surface height gauges for every written time, in
// OpenFOAM's probes layout.
// Input: system/probesDict, constant/transportProperties, constant/g; for wall sensors with
// wallPressureMethod boundaryForce also system/sphSchemes and system/controlDict, for the solver's kernel, h
// and boundary model.
// Output: postProcessing/probes/<startTime>/p (Pa), .../pWall (Pa) and .../height (m above the floor).
#include "case/CaseReaders.hpp"
#include "case/ResolveTait.hpp"
#include "io/AtomicFile.hpp"
#include "post/HeightGauge.hpp"
#include "post/PostUtility.hpp"
#include "post/ProbesSettings.hpp"
#include "post/ShepardInterpolation.hpp"
#include "post/WallForceProbe.hpp"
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

// The gauge lines of a case: 2D uses the x positions (plus the x of any (x, z) entries), 3D needs (x, z).
std::vector<sph::Point3> gaugeLines(const sph::ProbesDict& d, int dimension) {
    std::vector<sph::Point3> lines;
    if (dimension == 3 && !d.gaugeX.empty())
        throw sph::Error("probesDict: heightGauges of a 3D case need (x, z) pairs, not single x values");
    for (double x : d.gaugeX)
        lines.push_back({x, 0, 0});
    for (const auto& p : d.gauges)
        lines.push_back({p[0], 0, dimension == 3 ? p[2] : 0});
    return lines;
}

void checkDimension(const sph::ProbesSettings& s, int dimension) {
    for (std::size_t i = 0; i < s.pressureProbeComponents.size(); ++i)
        if (s.pressureProbeComponents[i] != dimension)
            throw sph::Error(
                fmt::format("probesDict: pressureProbes[{}] has {} components but the case is {}D", i,
                            s.pressureProbeComponents[i], dimension));
    if (!s.wallProbes.empty() && s.wallProbeComponents != dimension)
        throw sph::Error(fmt::format("probesDict: wallPressureProbes have {} components but the case is {}D",
                                     s.wallProbeComponents, dimension));
}

std::string timeAveragingNote(double window) {
    return window > 0 ? fmt::format("time averaging: centred moving average over the written times within "
                                    "+-{:g} s (timeWindow {:g} s)",
                                    window / 2, window)
                      : std::string("time averaging: none (timeWindow 0), one value per written time");
}

int run(const sph::UtilityArgs& args) {
    const auto settings = sph::readProbesSettings(args.caseDir);
    const auto& dict = settings.points;
    const auto transport = sph::readTransportProperties(args.caseDir);
    const auto g = sph::readGravity(args.caseDir);
    // Each sensor's method: its own `method`, else wallPressureMethod.
    std::vector<sph::WallPressureMethod> methods;
    for (const auto& w : settings.wallProbes)
        methods.push_back(w.method.value_or(settings.wallMethod));
    const bool wallForce =
        std::find(methods.begin(), methods.end(), sph::WallPressureMethod::boundaryForce) != methods.end();
    // The solver's dictionaries, for the pair forces of the boundaryForce method: the same kernel, h,
    // equation of state and boundary model as the run (makeEngineSettings is what sphFoam uses).
    std::optional<sph::CaseDictionaries> solverDicts;
    if (wallForce)
        solverDicts = sph::readCaseDictionaries(args.caseDir);

    std::optional<std::string> startTime;
    std::vector<sph::Point3> lines;
    std::vector<double> times;
    std::vector<std::vector<double>> pRows, wRows, hRows;
    std::vector<std::string> wallNotes;
    std::vector<std::vector<sph::Point3>> patches; // sampling points of each wall probe
    std::vector<double> offsets; // m, their distance from the face (shepard, extrapolated; 0 boundaryForce)
    std::size_t dryReadings = 0;
    double floorLevel = 0;
    sph::forEachTimeState(args.caseDir, [&](const sph::TimeDirectory& td, const auto& ps,
                                            const sph::TimeState& ts, const sph::CaseMeta& meta) {
        constexpr int D = sph::particleSetDimension<decltype(ps)>;
        if (!startTime) {
            startTime = sph::timeName(td.time);
            checkDimension(settings, D);
            lines = gaugeLines(dict, D);
            floorLevel = meta.floorLevel;
            for (std::size_t n = 0; n < settings.wallProbes.size(); ++n) {
                const auto& w = settings.wallProbes[n];
                const auto method = methods[n];
                if (method == sph::WallPressureMethod::boundaryForce) {
                    const auto prm = sph::makeEngineSettings<D>(*solverDicts, meta).params;
                    const auto fp = sph::wallForceFootprint(ps, w, meta.dx, sph::interactionRadius(prm));
                    if (fp.particles.empty())
                        throw sph::Error(fmt::format(
                            "wall probe '{}': no boundary particle lies behind its face within {:g} m of the "
                            "centre; check position and normal (from the wall into the fluid)",
                            w.name, std::max(w.radius, meta.dx / 2)));
                    patches.emplace_back();
                    offsets.push_back(0);
                    wallNotes.push_back(fmt::format(
                        "wall probe {} '{}': centre ({:g} {:g} {:g}) m, normal ({:g} {:g} {:g}), {} radius "
                        "{:g} "
                        "m: normal force of the fluid on the {} boundary particles behind it ({} in the "
                        "layer "
                        "at the face, area {:g} {}) per area",
                        patches.size() - 1, w.name, w.centre[0], w.centre[1], w.centre[2], w.normal[0],
                        w.normal[1], w.normal[2], D == 2 ? "segment" : "disc", w.radius, fp.particles.size(),
                        fp.faceParticles, fp.area, D == 2 ? "m" : "m^2"));
                    continue;
                }
                // Default 2.6 dx, the interpolation support radius: no kernel reaches behind the face into
                // the gap that dynamic boundary particles keep free of fluid (WallPressureProbe.hpp).
                const double offset = w.offset.value_or(sph::defaultWallProbeOffset(meta.dx));
                // Resolution-dependent (offset, spacing dx/2): set up once, at the first time.
                std::vector<sph::Point3> pts;
                for (const auto& q : sph::wallPatchPoints<D>(w, offset, meta.dx / 2))
                    pts.push_back({q[0], q[1], D == 3 ? q[D - 1] : 0.0});
                patches.push_back(std::move(pts));
                offsets.push_back(offset);
                wallNotes.push_back(fmt::format(
                    "wall probe {} '{}': centre ({:g} {:g} {:g}) m, normal ({:g} {:g} {:g}), {} radius {:g} "
                    "m, {} sampling points {:g} m inside the fluid; pressure = mean over the points "
                    "(dry = 0) of {}",
                    patches.size() - 1, w.name, w.centre[0], w.centre[1], w.centre[2], w.normal[0],
                    w.normal[1], w.normal[2], D == 2 ? "segment" : "disc", w.radius, patches.back().size(),
                    offset,
                    method == sph::WallPressureMethod::extrapolated
                        ? "the first-order corrected linear fit at the point, extrapolated to the face"
                        : "the Shepard interpolation"));
            }
        }
        const sph::FluidInterpolator<D> interp(ps, sph::kInterpolationHOverDx * meta.dx);
        const auto pressure = sph::particlePressures(ps, sph::resolveTait(transport, g, meta));

        std::vector<double> pRow;
        for (const auto& p : dict.pressureProbes) {
            std::array<double, D> x;
            for (int k = 0; k < D; ++k)
                x[k] = p[std::size_t(k)];
            const auto s = interp.interpolate(x, pressure);
            dryReadings += s.dry;
            pRow.push_back(s.value);
        }
        std::vector<double> wRow;
        std::optional<sph::SphParams<D, double>> prm;
        std::optional<decltype(sph::wallForceNeighbourSearch(ps, *prm))> search;
        if (wallForce) {
            prm = sph::makeEngineSettings<D>(*solverDicts, meta).params;
            search.emplace(sph::wallForceNeighbourSearch(ps, *prm));
        }
        for (std::size_t n = 0; n < settings.wallProbes.size(); ++n) {
            const auto& w = settings.wallProbes[n];
            if (methods[n] == sph::WallPressureMethod::boundaryForce) {
                const auto fp = sph::wallForceFootprint(ps, w, meta.dx, sph::interactionRadius(*prm));
                wRow.push_back(sph::wallForcePressure(*prm, ps, *search, fp, w.normal).value);
                continue;
            }
            const auto& pts = patches[n];
            std::vector<std::array<double, D>> x(pts.size());
            for (std::size_t i = 0; i < pts.size(); ++i)
                for (int k = 0; k < D; ++k)
                    x[i][k] = pts[i][std::size_t(k)];
            wRow.push_back(
                methods[n] == sph::WallPressureMethod::extrapolated
                    ? sph::wallPatchPressureExtrapolated(interp, pressure, x, w.normal, offsets[n]).value
                    : sph::wallPatchPressure(interp, pressure, x).value);
        }
        std::vector<double> hRow;
        for (const auto& l : lines) {
            sph::GaugePosition<D> pos;
            pos[0] = l[0];
            if constexpr (D == 3)
                pos[1] = l[2];
            hRow.push_back(sph::gaugeHeight(interp, pos, meta.floorLevel, meta.dx, settings.heightMethod));
        }
        times.push_back(ts.time);
        pRows.push_back(std::move(pRow));
        wRows.push_back(std::move(wRow));
        hRows.push_back(std::move(hRow));
    });

    const auto dir = args.caseDir / "postProcessing" / "probes" / *startTime;
    std::vector<std::filesystem::path> written;
    const std::string timeNote = timeAveragingNote(settings.timeWindow);
    if (!dict.pressureProbes.empty()) {
        written.push_back(dir / "p");
        const auto table = sph::probesTable(
            dict.pressureProbes, times, sph::centredMovingAverage(times, pRows, settings.timeWindow),
            {"p (Pa): point probes, Shepard-normalised SPH interpolation of the "
             "fluid pressure (Wendland C2, h = 1.3 dx), 0 where dry",
             "spatial averaging: none (single points)", timeNote});
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << table; });
    }
    if (!settings.wallProbes.empty()) {
        std::vector<sph::Point3> centres;
        for (const auto& w : settings.wallProbes)
            centres.push_back(w.centre);
        // One description per method in use (a sensor may choose its own, probesDict
        // wallPressureProbes[i].method).
        const auto uses = [&](sph::WallPressureMethod m) {
            return std::find(methods.begin(), methods.end(), m) != methods.end();
        };
        std::vector<std::string> notes;
        if (uses(sph::WallPressureMethod::boundaryForce))
            notes.push_back(
                "pWall (Pa): wall pressure sensors, method boundaryForce: the normal component of the "
                "fluid-boundary pair forces of the momentum equation (the solver's kernel, h and boundary "
                "model) on the boundary particles behind each face, divided by the wall area those particles "
                "stand for (Newton's third law: the load the wall carries)");
        if (uses(sph::WallPressureMethod::extrapolated))
            notes.push_back(
                "pWall (Pa): wall pressure sensors, method extrapolated: at points of a wall patch moved "
                "offset into the fluid (default 2h = 2.6 dx), the pressure and its gradient from the "
                "first-order corrected kernel fit (Liu & Liu 2006; Wendland C2, h = 1.3 dx), extrapolated "
                "linearly back to the face, averaged over the patch (Shepard value where the fit is "
                "singular)");
        if (uses(sph::WallPressureMethod::shepard))
            notes.push_back(
                "pWall (Pa): wall pressure sensors, method shepard: Shepard-interpolated fluid pressure "
                "(Wendland C2, h = 1.3 dx) averaged over a wall patch moved offset into the fluid (default "
                "2h "
                "= 2.6 dx: no kernel reaches into the gap dynamic boundary particles keep between the wall "
                "and the fluid, where a point dx/2 off the face reads about half the load)");
        notes.insert(notes.end(), wallNotes.begin(), wallNotes.end());
        notes.push_back(timeNote);
        written.push_back(dir / "pWall");
        const auto table = sph::probesTable(
            centres, times, sph::centredMovingAverage(times, wRows, settings.timeWindow), notes);
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << table; });
    }
    if (!lines.empty()) {
        // The gauge's probe position is the foot of its line, on the floor.
        for (auto& l : lines)
            l[1] = floorLevel;
        written.push_back(dir / "height");
        const char* method =
            settings.heightMethod == sph::GaugeMethod::floorConnected
                ? "floorConnected (first crossing above the floor; splashes above a gap ignored)"
                : "highestCrossing (highest crossing)";
        const auto table = sph::probesTable(
            lines, times, hRows,
            {fmt::format(
                 "height (m above the floor y = {:g} m): fluid fraction phi = 0.5 along the vertical line, "
                 "method {}",
                 floorLevel, method),
             "time averaging: none"});
        sph::writeFileAtomically(written.back(), [&](std::ostream& os) { os << table; });
    }

    std::cout << fmt::format("probes: {} times ({} .. {} s), {} pressure probes ({} dry readings), {} wall "
                             "pressure probes, {} height gauges\n",
                             times.size(), times.front(), times.back(), dict.pressureProbes.size(),
                             dryReadings, settings.wallProbes.size(), lines.size());
    if (!settings.wallProbes.empty() || !dict.pressureProbes.empty())
        std::cout << "  " << timeNote << '\n';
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
