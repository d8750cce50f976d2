// The fault diagnostic, moved out of the solver's time loop (Solver.cpp) unchanged in content.
#include "run/FaultReport.hpp"
#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"
#include "neighbours/NeighbourList.hpp"
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

namespace sph {

namespace fs = std::filesystem;

template <int D> void reportFault(const FaultContext<D>& c, std::ostream& log) {
    const ParticleSet<D>& bad = *c.bad;
    const ParticleSet<D>& lastGood = *c.lastGood;
    const TimeState& ts = c.badTime;
    const TimeState& lastGoodTs = c.lastGoodTime;
    const CaseMeta& meta = *c.meta;
    const AdvanceResult& r = c.result;
    const fs::path dir = c.caseDir / "postProcessing" / "fault" / timeName(ts.time);
    const double rho0 = c.settings->params.eos.rho0;
    const double lo = c.settings->rhoMinFactor * rho0, hi = c.settings->rhoMaxFactor * rho0;
    // The first offending fluid particle (lowest index), as the engines report it, and how many there are.
    std::size_t first = bad.size(), offending = 0, fastest = bad.size();
    std::string quantity;
    double vmax = -1;
    for (std::size_t i = 0; i < bad.size(); ++i) {
        if (bad.kind[i] != ParticleKind::fluid)
            continue;
        bool finite = std::isfinite(bad.rho[i]) && std::isfinite(bad.e[i]);
        double v2 = 0;
        for (int k = 0; k < D; ++k) {
            finite = finite && std::isfinite(bad.x[k][i]) && std::isfinite(bad.v[k][i]);
            v2 += bad.v[k][i] * bad.v[k][i];
        }
        if (finite && v2 > vmax) {
            vmax = v2;
            fastest = i;
        }
        const char* what = !finite                                ? "non-finite value"
                           : (bad.rho[i] < lo || bad.rho[i] > hi) ? "density out of band"
                                                                  : nullptr;
        if (!what)
            continue;
        if (offending++ == 0) {
            first = i;
            quantity = what;
        }
    }
    std::string closeNote;
    if (first == bad.size()) {
        // Every value is finite and in band, so the time step collapsed. Its usual cause is a particle
        // (nearly) on top of another, e.g. inside a wall: name the fluid particle closest to any other,
        // else the fastest one.
        NeighbourList<D> nl;
        std::array<const double*, D> x;
        for (int k = 0; k < D; ++k)
            x[k] = bad.x[k].data();
        nl.buildCellList(x, bad.size(), meta.dx, meta.domainMin.data(), meta.domainMax.data());
        double best = 1e300;
        std::size_t other = bad.size();
        for (std::size_t i = 0; i < bad.size(); ++i) {
            if (bad.kind[i] != ParticleKind::fluid)
                continue;
            for (const std::uint32_t* j = nl.begin(i); j != nl.end(i); ++j) {
                double r2 = 0;
                for (int k = 0; k < D; ++k)
                    r2 += (bad.x[k][i] - bad.x[k][*j]) * (bad.x[k][i] - bad.x[k][*j]);
                if (r2 < best) {
                    best = r2;
                    first = i;
                    other = *j;
                }
            }
        }
        if (first < bad.size()) {
            quantity = "time step below minDeltaT (the fluid particle closest to another shown)";
            closeNote = fmt::format(
                "\nclosest   : {:.6g} m (dx = {:.6g} m) from {} particle id {}", std::sqrt(best), meta.dx,
                bad.kind[other] == ParticleKind::fluid ? "fluid" : "boundary", bad.id[other]);
        } else {
            first = fastest;
            quantity = "time step below minDeltaT (the fastest fluid particle shown)";
        }
    }
    std::string particle = "none";
    if (first < bad.size()) {
        double x[D], v[D];
        for (int k = 0; k < D; ++k) {
            x[k] = bad.x[k][first];
            v[k] = bad.v[k][first];
        }
        particle = fmt::format("id {}\nposition  : ({:.9g}) m\nvelocity  : ({:.9g}) m/s\nrho       : {:.9g} "
                               "kg/m^3 (band [{:.6g}, {:.6g}])\ne         : {:.9g} J/kg",
                               bad.id[first], fmt::join(x, x + D, ", "), fmt::join(v, v + D, ", "),
                               bad.rho[first], lo, hi, bad.e[first]) +
                   closeNote;
        // the same particle at the last good write, found by id
        for (std::size_t i = 0; i < lastGood.size(); ++i)
            if (lastGood.id[i] == bad.id[first]) {
                for (int k = 0; k < D; ++k)
                    x[k] = lastGood.x[k][i];
                particle += fmt::format("\nat the last good time: position ({:.9g}) m, rho {:.9g} kg/m^3",
                                        fmt::join(x, x + D, ", "), lastGood.rho[i]);
                break;
            }
    }
    const fs::path good = c.caseDir / timeName(lastGoodTs.time) / kStateFileName;
    const std::string text = fmt::format("# sphFoam numerical fault\nmessage   : {}\nstep      : {}\ntime    "
                                         "  : {:.12g} s\ndeltaT    : {:.6g} s\n"
                                         "quantity  : {}\nparticle  : {}\noffending : {} fluid particles "
                                         "non-finite or out of the density band\n"
                                         "lastGood  : time {} s, step {}: {}\nfaulty    : {}\n",
                                         r.faultMessage, ts.step, ts.time, ts.deltaT, quantity, particle,
                                         offending, timeName(lastGoodTs.time), lastGoodTs.step, good.string(),
                                         (dir / kStateFileName).string());
    std::string written;
    try {
        writeFileAtomically(
            dir / "fault.txt", [&](std::ostream& os) { os << text; }, false);
        writeState<D>(dir / kStateFileName, bad, ts, meta);
        written = "; diagnostic and faulty state in " + dir.string();
        writeVtk<D>(dir / "particles.vtk", bad, c.settings->params.eos, WriteFormat::ascii, ts.time);
    } catch (const std::exception& e) {
        written += std::string("; writing the diagnostic failed: ") + e.what();
    }
    fmt::print(log, "\n--> numerical fault at step {} (time {:.6g} s): {}\n{}", ts.step, ts.time,
               r.faultMessage, text);
    throw Error(fmt::format("numerical fault at step {}, time {:.6g} s: {}; the last good state is time {} "
                            "({}){}",
                            ts.step, ts.time, r.faultMessage, timeName(lastGoodTs.time), good.string(),
                            written));
}

template void reportFault<2>(const FaultContext<2>&, std::ostream&);
template void reportFault<3>(const FaultContext<3>&, std::ostream&);

} // namespace sph
