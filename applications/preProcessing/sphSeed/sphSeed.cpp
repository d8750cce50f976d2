// sphSeed: seeds the fluid and boundary particles and the hydrostatic state from system/seedDict into 0/.
#include "case/CaseReaders.hpp"
#include "case/ResolveTait.hpp"
#include "io/StateFile.hpp"
#include "io/TimeDirectories.hpp"
#include "io/VtkWriter.hpp"
#include "run/CommandLine.hpp"
#include "seed/Seeder.hpp"
#include <cmath>
#include <fmt/format.h>

namespace {

template <int D> void seed(const sph::CommandLine& cmd, const sph::SeedDict& sd) {
    const auto& dir = cmd.caseDir;
    sph::TransportProperties tp = sph::readTransportProperties(dir);
    sph::Gravity g = sph::readGravity(dir);
    sph::ControlDict cd = sph::readControlDict(dir);
    double gMag = std::sqrt(g.value[0] * g.value[0] + g.value[1] * g.value[1] + g.value[2] * g.value[2]);
    sph::CaseMeta meta = sph::seedMeta(sd);
    sph::TaitParams<double> eos = sph::resolveTait(tp, g, meta);
    sph::SeedCounts counts;
    sph::ParticleSet<D> ps = sph::seedParticles<D>(sd, meta, eos, gMag, counts);
    sph::TimeState ts;
    ts.deltaT = cd.deltaT;
    sph::writeState<D>(dir / "0" / sph::kStateFileName, ps, ts, meta);
    sph::writeVtk<D>(dir / "0" / "particles.vtk", ps, eos, cd.writeFormat, 0.0);
    fmt::print("sphSeed: {}D, dx = {} m, fluid height H = {} m, c0 = {:.6g} m/s\n", D, sd.dx, meta.fluidHeight, eos.c0);
    fmt::print("  fluid particles    : {}\n  boundary particles : {}\n  total              : {}\n", counts.fluid,
               counts.boundary, ps.size());
    fmt::print("  wrote {} and {}\nEnd\n", (dir / "0" / sph::kStateFileName).string(), (dir / "0/particles.vtk").string());
}

} // namespace

int main(int argc, char** argv) {
    sph::ToolDescription tool{"sphSeed", "Seeds particles and the hydrostatic initial state into <case>/0.", {}, {}};
    return sph::runTool(argc, argv, tool, [](const sph::CommandLine& cmd) {
        sph::SeedDict sd = sph::readSeedDict(cmd.caseDir);
        if (sd.dimension == 2) seed<2>(cmd, sd);
        else seed<3>(cmd, sd);
    });
}
