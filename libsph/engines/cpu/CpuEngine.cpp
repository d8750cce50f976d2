#include "engines/cpu/CpuEngine.hpp"
#include "core/Error.hpp"
#include "core/FloatSplit.hpp"
#include "particles/DomainCheck.hpp"
#include "physics/NeighbourContribution.hpp"
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

namespace sph {

template <int D> CpuEngine<D>::CpuEngine(const EngineSettings<D>& s) : s_(s) {
    if (const char* f = std::getenv("SPHFOAM_CPU_FLOAT_STATE"))
        floatState_ = unsigned(std::strtoul(f, nullptr, 10)) & 31u;
}

template <int D> void CpuEngine<D>::setState(const ParticleSet<D>& ps, const TimeState& ts) {
    ps_ = ps;
    ts_ = ts;
    owned_ = ps.size();
    fluid_.clear();
    dynBound_.clear();
    const bool dynamic = s_.params.boundary == BoundaryType::dynamic;
    for (std::size_t i = 0; i < ps_.size(); ++i) {
        if (ps_.kind[i] == ParticleKind::fluid)
            fluid_.push_back(std::uint32_t(i));
        else if (dynamic)
            dynBound_.push_back(std::uint32_t(i));
    }
    setupMdbc(); // mDBC: the boundary particles and their ghosts (their densities are set, not integrated)
    ratesValid_ = false;
    importedDtPending_ = false;
}

template <int D> CarriedState<D> CpuEngine<D>::exportCarried() {
    CarriedState<D> c;
    if (!carriesStateBetweenSteps() || !ratesValid_)
        return c;
    const std::size_t n = ps_.size();
    c.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const R& r = rates_[i];
        for (int a = 0; a < D; ++a) {
            c.dvdt[a][i] = r.dvdt[a];
            c.xsph[a][i] = r.xsph[a];
        }
        c.drhodt[i] = r.drhodt;
        c.dedt[i] = r.dedt;
    }
    c.stableDeltaT = importedDtPending_ ? importedDtMin_ : minParticleDt(rates_);
    return c;
}

template <int D> void CpuEngine<D>::importCarried(const CarriedState<D>& c) {
    if (!carriesStateBetweenSteps() || c.empty())
        return;
    const std::size_t n = ps_.size();
    if (c.size() != n)
        throw Error(fmt::format("carried integrator state for {} particles given to an engine holding {}",
                                c.size(), n));
    rates_.assign(n, R::zero());
    for (std::size_t i = 0; i < n; ++i) {
        R& r = rates_[i];
        for (int a = 0; a < D; ++a) {
            r.dvdt[a] = c.dvdt[a][i];
            r.xsph[a] = c.xsph[a][i];
        }
        r.drhodt = c.drhodt[i];
        r.dedt = c.dedt[i];
    }
    ratesValid_ = true;
    importedDtPending_ = true;
    importedDtMin_ = c.stableDeltaT;
}

template <int D> std::size_t CpuEngine<D>::fluidOutsideDomain() {
    if (!hasDomain<D>(s_.meta))
        return 0;
    std::size_t count = 0;
    for (std::uint32_t i : fluid_) {
        double x[D];
        for (int a = 0; a < D; ++a)
            x[a] = ps_.x[a][i];
        count += outsideDomain<D>(s_.meta.domainMin.data(), s_.meta.domainMax.data(), x);
    }
    return count;
}

template <int D> void CpuEngine<D>::getState(ParticleSet<D>& ps, TimeState& ts) {
    ps = ps_;
    ts = ts_;
}

template <int D> typename CpuEngine<D>::K CpuEngine<D>::load(const ParticleSet<D>& p, std::size_t i) const {
    K k;
    for (int a = 0; a < D; ++a) {
        k.x[a] = p.x[a][i];
        k.v[a] = p.v[a][i];
    }
    k.drho = p.rho[i] - s_.params.eos.rho0; // exact (Sterbenz) inside the density band
    k.e = p.e[i];
    return k;
}

template <int D> void CpuEngine<D>::store(ParticleSet<D>& p, std::size_t i, const K& k) const {
    for (int a = 0; a < D; ++a) {
        p.x[a][i] = k.x[a];
        p.v[a][i] = k.v[a];
    }
    const double rho0 = s_.params.eos.rho0;
    p.rho[i] = rho0 + k.drho;
    p.e[i] = k.e;
    if (floatState_) [[unlikely]] {
        for (int a = 0; a < D; ++a) {
            if (floatState_ & 1u)
                p.x[a][i] = roundedToFloat(k.x[a]);
            if (floatState_ & 2u)
                p.v[a][i] = roundedToFloat(k.v[a]);
        }
        if (floatState_ & 4u)
            p.rho[i] = roundedToFloat(rho0 + k.drho);
        else if (floatState_ & 16u) // the density kept as a float deviation from rho0
            p.rho[i] = rho0 + roundedToFloat(k.drho);
    }
}

template <int D> void CpuEngine<D>::buildNeighbours() {
    std::array<const double*, D> x;
    for (int a = 0; a < D; ++a)
        x[a] = ps_.x[a].data();
    double radius = interactionRadius(s_.params);
    nl_.setOrderKey(halo_ ? ps_.id.data()
                          : nullptr); // -parallel: neighbours in id order, as in the serial run
    if (s_.neighbourSearch == NeighbourSearch::allPairs)
        nl_.buildAllPairs(x, ps_.size(), radius);
    else
        nl_.buildCellList(x, ps_.size(), radius, s_.meta.domainMin.data(), s_.meta.domainMax.data());
}

template <int D> void CpuEngine<D>::evaluateRates(std::vector<R>& out) {
    if (halo_)
        halo_->refresh(ps_); // current copies of the other ranks' particles within reach
    if (s_.params.boundary == BoundaryType::mdbc) { // every rank, also one that owns no boundary particle
        if (!mdbcBound_.empty())
            updateMdbcDensity(); // mDBC: boundary densities from the fluid at their ghosts
        if (halo_)
            halo_->refreshAgain(ps_); // the owners' new boundary densities to the halo copies (collective)
    }
    buildNeighbours();
    const std::size_t n = ps_.size();
    const auto& prm = s_.params;
    fluidState_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        K k = load(ps_, i);
        if (floatState_ & 8u) { // diagnostic: the forces see float positions, the state keeps double
            for (int a = 0; a < D; ++a)
                k.x[a] = roundedToFloat(k.x[a]);
        }
        fluidState_[i] = makeFluidState(prm, k.x, k.v, ps_.rho[i], ps_.m[i]);
    }
    out.assign(n, R::zero());
    const std::size_t nf = fluid_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < nf; ++f) {
        std::uint32_t i = fluid_[f];
        R r = R::zero();
        for (const std::uint32_t* j = nl_.begin(i); j != nl_.end(i); ++j)
            accumulateNeighbour(prm, fluidState_[i], fluidState_[*j], ps_.kind[*j] == ParticleKind::boundary,
                                r);
        finishRates(prm, r);
        out[i] = r;
    }
    // DBC: the density rate of the boundary particles, from their fluid neighbours (all other rates stay
    // zero)
    const std::size_t nb = dynBound_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
        std::uint32_t i = dynBound_[b];
        R r = R::zero();
        for (const std::uint32_t* j = nl_.begin(i); j != nl_.end(i); ++j)
            accumulateBoundaryDensity(prm, fluidState_[i], fluidState_[*j],
                                      ps_.kind[*j] == ParticleKind::boundary, r);
        out[i] = r;
    }
}

// DBC: the boundary particles go through the same update as the fluid (their rates hold only d rho/dt), of
// which only the density is kept.
template <int D> template <class Step> void CpuEngine<D>::advanceBoundaryDensity(Step&& step) {
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < dynBound_.size(); ++b) {
        std::uint32_t i = dynBound_[b];
        store(ps_, i, boundaryDensityOnly(load(ps_, i), step(i)));
    }
}

template <int D> double CpuEngine<D>::minParticleDt(const std::vector<R>& r) const {
    double dt = 1e30;
    // Serial min over fluid particles: order-independent, so deterministic.
    for (std::uint32_t i : fluid_) {
        double c = taitSoundSpeed(s_.params.eos, ps_.rho[i]);
        double d = particleStableDt(s_.params, c, r[i].dvdt, r[i].maxMu);
        if (!(d >= dt))
            dt = d; // also catches NaN
    }
    return dt;
}

template <int D> double CpuEngine<D>::stableDeltaT(const std::vector<R>& r) {
    if (!s_.adjustTimeStep) { // before the loop over the fluid below, which a fixed step does not need
        importedDtPending_ = false;
        return s_.deltaT;
    }
    // Imported rates have no maxMu: their stable step came with them (the one the exporting run would use).
    const double dt = importedDtPending_ ? importedDtMin_ : minParticleDt(r);
    importedDtPending_ = false;
    const double step = std::min(s_.maxCo * dt, s_.maxDeltaT);
    return halo_ ? halo_->globalMinDeltaT(step) : step;
}

// Whether the step starting now needs a rate evaluation first. -parallel, leapfrog: after setState and
// importCarried a rank that owns no particle got no rates, so it cannot tell whether the others kept theirs;
// the ranks decide together (it votes no), or it would evaluate (exchanging the halo) while the others reduce
// the step size. Later steps agree by themselves (leapfrog keeps its rates, the others never do).
template <int D> bool CpuEngine<D>::ratesToEvaluate(bool firstStepOfAdvance) {
    if (!halo_ || !carriesStateBetweenSteps() || !firstStepOfAdvance)
        return !ratesValid_;
    return halo_->anyRank(!ratesValid_ && owned_ > 0);
}

// Also the symplectic scheme: the same two evaluations and start-of-step copy, other update functions.
template <int D> void CpuEngine<D>::stepPredictorCorrector(double dt) {
    const bool symplectic = s_.integrator == IntegratorType::symplectic;
    saved_ = ps_;
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < fluid_.size(); ++f) {
        std::uint32_t i = fluid_[f];
        K s0 = load(saved_, i);
        store(ps_, i, symplectic ? symplecticPredict(s0, rates_[i], dt) : pcPredict(s0, rates_[i], dt));
    }
    advanceBoundaryDensity([&](std::uint32_t i) {
        K s0 = load(saved_, i);
        return symplectic ? symplecticPredict(s0, rates_[i], dt) : pcPredict(s0, rates_[i], dt);
    });
    evaluateRates(ratesNew_);
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < fluid_.size(); ++f) {
        std::uint32_t i = fluid_[f];
        K sHalf = load(ps_, i), s0 = load(saved_, i);
        store(ps_, i,
              symplectic ? symplecticCorrect(s0, sHalf, ratesNew_[i], dt, s_.params.eos.rho0)
                         : pcCorrect(s0, sHalf.v, ratesNew_[i], dt));
    }
    advanceBoundaryDensity([&](std::uint32_t i) {
        K sHalf = load(ps_, i), s0 = load(saved_, i);
        return symplectic ? symplecticCorrect(s0, sHalf, ratesNew_[i], dt, s_.params.eos.rho0)
                          : pcCorrect(s0, sHalf.v, ratesNew_[i], dt);
    });
    ratesValid_ = false; // the next step evaluates at the corrected state
}

template <int D> void CpuEngine<D>::stepLeapfrog(double dt) {
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < fluid_.size(); ++f) {
        std::uint32_t i = fluid_[f];
        store(ps_, i, leapfrogDriftPredict(load(ps_, i), rates_[i], dt));
    }
    advanceBoundaryDensity(
        [&](std::uint32_t i) { return leapfrogDriftPredict(load(ps_, i), rates_[i], dt); });
    evaluateRates(ratesNew_);
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < fluid_.size(); ++f) {
        std::uint32_t i = fluid_[f];
        store(ps_, i, leapfrogCorrect(load(ps_, i), rates_[i], ratesNew_[i], dt));
    }
    advanceBoundaryDensity(
        [&](std::uint32_t i) { return leapfrogCorrect(load(ps_, i), rates_[i], ratesNew_[i], dt); });
    std::swap(rates_, ratesNew_); // rates at n+1 become the start-of-step rates of the next step
}

// A non-finite value or a density outside the configured band is a numerical fault: report the first
// offending particle (lowest index, so the message is deterministic).
template <int D> bool CpuEngine<D>::checkState(AdvanceResult& res) const {
    const double lo = s_.rhoMinFactor * s_.params.eos.rho0, hi = s_.rhoMaxFactor * s_.params.eos.rho0;
    for (std::uint32_t i : fluid_) {
        K k = load(ps_, i);
        const double rho = ps_.rho[i];
        bool finite = std::isfinite(rho) && std::isfinite(k.e);
        for (int a = 0; a < D; ++a)
            finite = finite && std::isfinite(k.x[a]) && std::isfinite(k.v[a]);
        const char* what = !finite                  ? "non-finite value"
                           : (rho < lo || rho > hi) ? "density out of band"
                                                    : nullptr;
        if (!what)
            continue;
        res.fault = true;
        res.faultMessage =
            fmt::format("{} at particle id {} (x = {}, rho = {:.6g} kg/m^3, band [{:.6g}, {:.6g}])", what,
                        ps_.id[i], fmt::join(k.x.c, k.x.c + D, " "), rho, lo, hi);
        return false;
    }
    return true;
}

template <int D> AdvanceResult CpuEngine<D>::advance(double tTarget, long maxSteps, double tStop) {
    AdvanceResult res;
    const double tiny = 1e-12 * std::max(1.0, std::abs(tTarget));
    const double stopTiny = 1e-12 * std::max(1.0, std::abs(tStop));
    res.time = ts_.time;
    while (res.steps < maxSteps && ts_.time < tTarget - tiny && ts_.time < tStop - stopTiny) {
        if (ratesToEvaluate(res.steps == 0))
            evaluateRates(rates_);
        ratesValid_ = true; // evaluated now, or every rank that owns particles kept valid ones
        double dt = stableDeltaT(rates_);
        if (!(dt >= s_.minDeltaT)) {
            res.fault = true;
            res.faultMessage =
                fmt::format("time step {:.3g} s fell below the floor {:.3g} s", dt, s_.minDeltaT);
            return res;
        }
        // Shorten the last step to land on the target; avoid a sliver of a step just before it.
        double remaining = tTarget - ts_.time;
        bool lands = dt > remaining || remaining - dt < 0.01 * dt;
        if (lands)
            dt = remaining;
        if (s_.integrator == IntegratorType::leapfrog)
            stepLeapfrog(dt);
        else
            stepPredictorCorrector(dt); // predictorCorrector or symplectic
        ts_.time = lands ? tTarget : ts_.time + dt;
        ts_.step += 1;
        ts_.deltaT = dt;
        ++res.steps;
        res.time = ts_.time;
        bool ok = checkState(res);
        if (halo_ && halo_->anyRank(!ok) && ok) { // every rank stops at the same step
            res.fault = true;
            res.faultMessage = kFaultOnAnotherRank;
            ok = false;
        }
        if (!ok)
            return res;
    }
    return res;
}

template <int D> Diagnostics CpuEngine<D>::diagnostics() {
    return computeDiagnostics(ps_, s_.params.g);
}

template <int D> double CpuEngine<D>::bytesPerParticle() const {
    // state (x, v, rho, e, m, kind, id) + saved copy + two rate buffers + fluid state + neighbour list
    double state = (2 * D + 3) * 8.0 + 1 + 8;
    double rates = 2.0 * sizeof(R) + sizeof(FluidState<D, double>);
    double nl = ps_.size() ? 4.0 * double(nl_.totalPairs()) / double(ps_.size()) + 8 : 0;
    return 2 * state + rates + nl;
}

template class CpuEngine<2>;
template class CpuEngine<3>;

} // namespace sph
