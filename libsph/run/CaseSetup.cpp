#include "run/CaseSetup.hpp"
#include "case/CaseReaders.hpp"
#include "case/PhysicsOptions.hpp"
#include "case/ResolveTait.hpp"
#include "core/Error.hpp"
#include "seed/GhostNodes.hpp"
#include "seed/Seeder.hpp"
#include <cmath>

namespace sph {

CaseDictionaries readCaseDictionaries(const std::filesystem::path& caseDir) {
    CaseDictionaries d;
    d.transport = readTransportProperties(caseDir);
    d.gravity = readGravity(caseDir);
    d.control = readControlDict(caseDir);
    d.schemes = readSphSchemes(caseDir);
    return d;
}

template <int D> EngineSettings<D> makeEngineSettings(const CaseDictionaries& dicts, const CaseMeta& meta) {
    if (meta.dx <= 0)
        throw Error("case metadata has no particle spacing; rerun sphSeed");
    EngineSettings<D> s;
    const double h = dicts.schemes.hOverDx * meta.dx;
    const auto& g = dicts.gravity.value;
    const double gMag = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    auto& p = s.params;
    p.kernel = makeKernelParams<D, double>(dicts.schemes.kernel, h);
    p.eos = resolveTait(dicts.transport, dicts.gravity, meta);
    p.alpha = dicts.transport.alpha;
    p.beta = dicts.transport.beta;
    p.eta2 = 0.01 * h * h; // Monaghan 1994, eq. 2.4
    p.xsphEps = dicts.schemes.xsphEpsilon;
    // Monaghan 1994, sec. 4: D of the order of the square of the largest velocity, 5 g H for a dam break.
    p.lj.D = dicts.schemes.ljD > 0 ? dicts.schemes.ljD : 5.0 * gMag * meta.fluidHeight;
    p.lj.p1 = dicts.schemes.ljP1;
    p.lj.p2 = dicts.schemes.ljP2;
    p.lj.r0 = dicts.schemes.ljR0 ? *dicts.schemes.ljR0 : meta.dx;
    for (int k = 0; k < D; ++k)
        p.g[k] = g[k];
    applyPhysicsOptions(p, dicts.schemes, dicts.transport); // density diffusion, laminar viscosity, DBC
    s.integrator = dicts.schemes.integrator;
    s.neighbourSearch = dicts.schemes.neighbourSearch;
    s.adjustTimeStep = dicts.control.adjustTimeStep;
    s.maxCo = dicts.control.maxCo;
    s.deltaT = dicts.control.deltaT;
    s.maxDeltaT = dicts.control.maxDeltaT;
    s.minDeltaT = dicts.control.minDeltaT;
    s.rhoMinFactor = dicts.control.rhoMinFactor;
    s.rhoMaxFactor = dicts.control.rhoMaxFactor;
    s.verletSkin = dicts.schemes.verletSkin;
    s.compensatedPositions = dicts.schemes.compensatedPositions;
    s.meta = meta;
    return s;
}

template <int D>
void attachBoundaryGhosts(EngineSettings<D>& settings, const SeedDict& sd, const ParticleSet<D>& ps) {
    if (settings.params.boundary != BoundaryType::mdbc)
        return;
    settings.ghosts = std::make_shared<const BoundaryGhosts<D>>(makeBoundaryGhosts<D>(sd, ps));
}

template <int D>
void attachBoundaryGhosts(EngineSettings<D>& settings, const std::filesystem::path& caseDir,
                          const ParticleSet<D>& ps) {
    if (settings.params.boundary != BoundaryType::mdbc)
        return;
    attachBoundaryGhosts<D>(settings, readSeedDict(caseDir), ps);
}

template <int D> SeededCase<D> seedCaseInMemory(const std::filesystem::path& caseDir) {
    SeededCase<D> c;
    SeedDict sd = readSeedDict(caseDir);
    if (sd.dimension != D)
        throw Error(caseDir.string() + "/system/seedDict: dimension is " + std::to_string(sd.dimension) +
                    ", expected " + std::to_string(D));
    c.dicts = readCaseDictionaries(caseDir);
    c.meta = seedMeta(sd);
    const auto& g = c.dicts.gravity.value;
    SeedCounts counts;
    c.particles = seedParticles<D>(sd, c.meta, resolveTait(c.dicts.transport, c.dicts.gravity, c.meta),
                                   std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]), counts);
    c.settings = makeEngineSettings<D>(c.dicts, c.meta);
    attachBoundaryGhosts<D>(c.settings, sd, c.particles);
    return c;
}

template SeededCase<2> seedCaseInMemory<2>(const std::filesystem::path&);
template SeededCase<3> seedCaseInMemory<3>(const std::filesystem::path&);
template void attachBoundaryGhosts<2>(EngineSettings<2>&, const SeedDict&, const ParticleSet<2>&);
template void attachBoundaryGhosts<3>(EngineSettings<3>&, const SeedDict&, const ParticleSet<3>&);
template void attachBoundaryGhosts<2>(EngineSettings<2>&, const std::filesystem::path&,
                                      const ParticleSet<2>&);
template void attachBoundaryGhosts<3>(EngineSettings<3>&, const std::filesystem::path&,
                                      const ParticleSet<3>&);
template EngineSettings<2> makeEngineSettings<2>(const CaseDictionaries&, const CaseMeta&);
template EngineSettings<3> makeEngineSettings<3>(const CaseDictionaries&, const CaseMeta&);

} // namespace sph
