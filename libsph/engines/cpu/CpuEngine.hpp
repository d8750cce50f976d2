#pragma once
// The reference engine: double precision, OpenMP over particles, deterministic (each particle's sums are done
// by one thread in a fixed neighbour order, reductions in a fixed order).
#include "engines/Engine.hpp"
#include "neighbours/NeighbourList.hpp"
#include "physics/Integrators.hpp"

namespace sph {

template <int D> class CpuEngine final : public Engine<D> {
  public:
    explicit CpuEngine(const EngineSettings<D>& s);
    std::string name() const override { return "cpu"; }
    void setState(const ParticleSet<D>& ps, const TimeState& ts) override;
    void getState(ParticleSet<D>& ps, TimeState& ts) override;
    AdvanceResult advance(double tTarget, long maxSteps, double tStop = kNoStopTime) override;
    Diagnostics diagnostics() override;
    double bytesPerParticle() const override;
    bool carriesStateBetweenSteps() const override { return s_.integrator == IntegratorType::leapfrog; }
    CarriedState<D> exportCarried() override;
    void importCarried(const CarriedState<D>& c) override;
    std::size_t fluidOutsideDomain() override;
    void setHaloExchange(HaloExchange<D>* h) override;

    // Exposed for tests: the neighbour list of the current positions.
    const NeighbourList<D>& neighbours() {
        buildNeighbours();
        return nl_;
    }

  private:
    using K = Kinematics<D, double>;
    using R = ParticleRates<D, double>;
    void buildNeighbours();
    void evaluateRates(std::vector<R>& out);
    double minParticleDt(const std::vector<R>& r) const;
    double stableDeltaT(const std::vector<R>& r);
    bool ratesToEvaluate(bool firstStepOfAdvance);
    bool checkState(AdvanceResult& res) const;
    void stepPredictorCorrector(double dt);
    void stepLeapfrog(double dt);

    EngineSettings<D> s_;
    ParticleSet<D> ps_;
    TimeState ts_;
    std::size_t owned_ = 0; // the particles setState gave (-parallel: the halo follows them in ps_)
    std::vector<std::uint32_t> fluid_;    // indices of fluid particles (boundaries are fixed)
    std::vector<std::uint32_t> dynBound_; // DBC: indices of boundary particles, whose density is integrated
    template <class Step> void advanceBoundaryDensity(Step&& step); // DBC: step(i) -> K, density only kept
    // mDBC (CpuMdbc.cpp): the boundary particles and their ghost nodes, and the fluid binned by cell for the
    // ghosts' neighbour search; updateMdbcDensity sets the boundary densities before each rate evaluation.
    std::vector<std::uint32_t> mdbcBound_;
    std::vector<Vec<D, double>> ghost_; // ghost_[b] of particle mdbcBound_[b]
    std::vector<std::uint32_t> fluidCellStart_, fluidSorted_, fluidCell_;
    std::vector<std::uint32_t> ghostFluid_; // -parallel: the owned and halo fluid, in id order
    std::vector<std::uint32_t> haloFluid_; // -parallel: the halo fluid, sorted by id (scratch of ghostFluid_)
    void setupMdbc();
    void updateMdbcDensity();
    K load(const ParticleSet<D>& p, std::size_t i) const;
    void store(ParticleSet<D>& p, std::size_t i, const K& k) const;
    // SPHFOAM_CPU_FLOAT_STATE (a diagnostic, off by default; bench/NOTES.md, "Session 13"): store rounds the
    // state to float as the CUDA engine keeps it, bit 1 the positions, 2 the velocities, 4 the densities, 16
    // (without 4) rho - rho0; bit 8: the pair sums of the rate evaluation see the positions rounded to float
    // (mDBC's ghost sums do not) while the state keeps them in double, as in the compensated CUDA update. So
    // the effect of float storage alone (double arithmetic kept) can be measured here.
    unsigned floatState_ = 0;

    // ps_ is the state (structure of arrays); saved_ holds the start-of-step state of the
    // predictor-corrector. Rates are per-step scratch, one struct per particle.
    ParticleSet<D> saved_;
    std::vector<R> rates_, ratesNew_;
    bool ratesValid_ = false;
    // importCarried: the stable step of the imported rates (they lack maxMu), used by the next step only
    bool importedDtPending_ = false;
    double importedDtMin_ = 0;
    std::vector<FluidState<D, double>> fluidState_;
    NeighbourList<D> nl_;
    HaloExchange<D>* halo_ = nullptr; // -parallel: ps_ holds the setState particles, then halo copies
};

} // namespace sph
