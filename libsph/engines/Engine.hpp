#pragma once
// The engine interface: one call advances the whole particle system by many steps. Engines own the device
// (or host) arrays, the neighbour search and the reductions; the physics they call lives in libsph/physics.
#include "case/CaseConfig.hpp"
#include "core/Error.hpp"
#include "particles/BoundaryGhosts.hpp"
#include "particles/CarriedState.hpp"
#include "particles/ParticleSet.hpp"
#include "physics/SphParams.hpp"
#include <memory>
#include <string>
#include <utility>

namespace sph {

template <int D> struct EngineSettings {
    SphParams<D, double> params; // converted to float by the CUDA engine
    IntegratorType integrator = IntegratorType::predictorCorrector;
    NeighbourSearch neighbourSearch = NeighbourSearch::cellList;
    bool adjustTimeStep = true;
    double maxCo = 0.2;                // -, CFL number
    double deltaT = 1e-4;              // s, fixed step (or the first one when adjusting)
    double maxDeltaT = 1e30;           // s
    double minDeltaT = 1e-12;          // s, a step below this is a numerical fault
    double rhoMinFactor = 0.5;         // fault when rho < rhoMinFactor * rho0 ...
    double rhoMaxFactor = 2.0;         // ... or rho > rhoMaxFactor * rho0
    double verletSkin = 0.05;          // -, skin as a fraction of the kernel radius (CUDA engine)
    bool compensatedPositions = false; // CUDA engine: float positions with float low parts (gpu.positions)
    CaseMeta meta;                     // domain used for the cell grid
    // mDBC (params.boundary == BoundaryType::mdbc): the ghost node of every boundary particle, by id
    // (seed/GhostNodes.hpp; run/CaseSetup attaches it). Null otherwise; an engine throws at setState when a
    // boundary particle has none.
    std::shared_ptr<const BoundaryGhosts<D>> ghosts;
};

// advance()'s tStop when there is none (finite: the CUDA kernels are built with fast math).
inline constexpr double kNoStopTime = 1e300;

struct AdvanceResult {
    long steps = 0;     // steps taken by this call
    double time = 0;    // s, the time reached
    bool fault = false; // a NaN/Inf, density out of band or collapsing step was detected
    std::string faultMessage;
};

struct Diagnostics {
    double fluidMass = 0; // kg (2D: kg/m)
    double momentum[3] = {0, 0, 0};
    double kineticEnergy = 0;   // J
    double internalEnergy = 0;  // J
    double potentialEnergy = 0; // J, -m g.x
    double totalEnergy() const { return kineticEnergy + internalEnergy + potentialEnergy; }
    double minRho = 0, maxRho = 0;
    double maxSpeed = 0;
};

// The hook of the domain decomposition (libsph/parallel, sphFoam -parallel). An engine given one integrates
// the particles passed to setState (this rank's own) and, before every rate evaluation, lets refresh() append
// halo copies of other ranks' particles behind them, which it reads as neighbours but never integrates, and
// makes the step size, the fault test and the choice to evaluate rates at the start of a step global (every
// rank then makes the same collective calls, also one that owns no particle). The CPU engine sums each
// particle's neighbours in increasing id order (the serial order: bit-identical runs); the CUDA engine in
// cell order, a cell's own particles before its halo copies (round-off agreement). Serial runs set none.
//
// refresh() is bands() then exchange() on every particle; an engine that holds its particles elsewhere (the
// CUDA engine) calls the two phases itself and hands exchange() only the particles inside some band. It
// also keeps its halo list for several evaluations (a Verlet skin, as its cell list): bands() widened by the
// skin, then exchangeAgain() with the current values of the same candidates until the skin is used up.
struct HaloBand {
    double lo, hi; // m, along the slab axis: another rank needs the particles with lo <= x[axis] <= hi
};
template <int D> class HaloExchange {
  public:
    virtual ~HaloExchange() = default;
    virtual void refresh(ParticleSet<D>& ps) = 0; // ps: the setState particles first; resized
    virtual int axis() const = 0;                 // the slab axis
    virtual int ranks() const = 0;                // how many ranks share the exchange
    // Phase 1 (collective): this rank's owned extent [lo, hi] along the axis (lo > hi when it owns none);
    // returns the bands the other ranks need from it, one per other rank, each wider than the interaction
    // radius by margin (m; 0 for a halo of this evaluation only).
    virtual std::vector<HaloBand> bands(double lo, double hi, double margin) = 0;
    // Phase 2 (collective): sends each of candidates (owned particles, in owned order, a superset of those
    // inside the bands of phase 1) to every rank whose band holds it; returns the copies received, in the
    // order refresh() appends them.
    virtual ParticleSet<D> exchange(const ParticleSet<D>& candidates) = 0;
    // Phase 2 again without phase 1 (collective): candidates are those of the last exchange(), in the same
    // order, with current values; each goes to the ranks it went to then. Returns the same halo particles in
    // the same order, with their owners' current values.
    virtual ParticleSet<D> exchangeAgain(const ParticleSet<D>& candidates) = 0;
    // After refresh(ps) and changes to ps's owned particles (collective): the halo behind them gets their
    // owners' current values, the same particles in the same order (mDBC's boundary densities, set after the
    // refresh from the halo's fluid).
    virtual void refreshAgain(ParticleSet<D>& ps) = 0;
    virtual double globalMinDeltaT(double dt) = 0; // s, min over ranks; NaN when any rank's is NaN
    virtual bool anyRank(bool local) = 0;          // whether local is true on any rank
    // anyRank for each of the low kAnyRankBits bits of localFlags, in one collective (the step loop's votes)
    static constexpr int kAnyRankBits = 8;
    virtual unsigned anyRankEach(unsigned localFlags) = 0;
};
// AdvanceResult::faultMessage on the ranks that stopped for another rank's fault.
inline constexpr const char* kFaultOnAnotherRank = "numerical fault on another rank";

// The state of an engine at one moment, taken without waiting for it to reach the host: the solver takes one
// at every write time and hands it to its writer thread, which collects it while the engine goes on with the
// next steps (issue 3: output overlapped with the steps). The time is known at once; collect() waits for the
// particle data and may be called from another thread, once.
template <int D> class StateCapture {
  public:
    explicit StateCapture(const TimeState& ts) : ts_(ts) {}
    virtual ~StateCapture() = default;
    const TimeState& timeState() const { return ts_; }
    // The particles, in the particle order of setState (ids are carried).
    virtual void collect(ParticleSet<D>& ps) = 0;

  private:
    TimeState ts_;
};

// A capture that already holds its state (engines whose state is in host memory).
template <int D> class HostStateCapture final : public StateCapture<D> {
  public:
    HostStateCapture(ParticleSet<D> ps, const TimeState& ts) : StateCapture<D>(ts), ps_(std::move(ps)) {}
    void collect(ParticleSet<D>& ps) override {
        if (collected_)
            throw Error("internal: a state capture was collected twice");
        ps = std::move(ps_);
        collected_ = true;
    }

  private:
    ParticleSet<D> ps_;
    bool collected_ = false;
};

template <int D> class Engine {
  public:
    virtual ~Engine() = default;
    virtual std::string name() const = 0;
    virtual void setState(const ParticleSet<D>& ps, const TimeState& ts) = 0;
    // Copies the current state to the host, in the particle order of setState (ids are carried).
    virtual void getState(ParticleSet<D>& ps, TimeState& ts) = 0;
    // The current state as a capture to collect later (see StateCapture). The default downloads it now; the
    // CUDA engine copies it on the device and to pinned host memory on a second stream, and returns at once.
    // The engine may be advanced, and even destroyed, before the capture is collected.
    virtual std::unique_ptr<StateCapture<D>> captureState() {
        ParticleSet<D> ps;
        TimeState ts;
        getState(ps, ts);
        return std::make_unique<HostStateCapture<D>>(std::move(ps), ts);
    }
    // Advances until the time reaches tTarget (the last step is shortened to land on it exactly) or maxSteps
    // steps were taken, whichever comes first; also stops after the first step that ends at or after tStop,
    // which is not shortened (the solver's run-time probes: a sample never changes the steps).
    virtual AdvanceResult advance(double tTarget, long maxSteps, double tStop = kNoStopTime) = 0;
    virtual Diagnostics diagnostics() = 0;
    // Whether the integrator carries state from one step into the next beyond the particle set (leapfrog:
    // the rates of its last evaluation). A restart without it is close to, but not bit-identical with, an
    // uninterrupted run.
    virtual bool carriesStateBetweenSteps() const = 0;
    // That carried state, in the particle order of setState; empty when nothing is carried (yet).
    virtual CarriedState<D> exportCarried() = 0;
    // Restores what exportCarried gave, after setState with the same particles in the same order. An empty
    // c leaves the engine as setState did (the rates are evaluated afresh); it is ignored by integrators that
    // carry nothing. Throws Error when the size does not match.
    virtual void importCarried(const CarriedState<D>& c) = 0;
    // The number of fluid particles outside EngineSettings::meta's domain now: cheap (no state download), so
    // the solver can check between writes and remove them (getState, setState) only when there are any.
    virtual std::size_t fluidOutsideDomain() = 0;
    // Approximate device/host bytes held per particle, for the benchmark report.
    virtual double bytesPerParticle() const = 0;
    // The kernel variants chosen at run time for the state given to setState (the CUDA engine: lanes per
    // particle, neighbour list, position update, integrator step layout), for the log and the tests; empty
    // where an engine has none.
    virtual std::string kernelChoices() const { return {}; }
    // Runs this engine as one rank of a decomposition (null: serial). Engines without support throw.
    virtual void setHaloExchange(HaloExchange<D>* h) {
        if (h)
            throw Error("the " + name() + " engine does not run with -parallel yet (use engine cpu)");
    }
};

// Whole-system diagnostics from a host particle set; both engines report through this so the numbers are
// defined once.
template <int D> Diagnostics computeDiagnostics(const ParticleSet<D>& ps, const Vec<D, double>& g);

// Creates the engine named by choice. automatic picks CUDA when a device is usable and otherwise the CPU,
// appending the reason to log. cuda without a usable device throws.
template <int D>
std::unique_ptr<Engine<D>> makeEngine(EngineChoice choice, const EngineSettings<D>& s, std::string& log);

// Whether this build has the CUDA engine and a usable device; why explains a "no".
bool cudaEngineAvailable(std::string& why);
// -parallel: makes device localRank % (devices on the node) current for this process, before its engine is
// made, and says which ("GPU 1 of 4"); "" where there is no usable device.
std::string selectCudaDeviceForRank(int localRank);
// "NVIDIA H100 80GB HBM3, sm_90, 132 SMs, 79.2 GiB", or why there is none.
std::string cudaDeviceName();
// -parallel: rate evaluations of this process's CUDA engines whose halo exchange overlapped their interior
// forces (SPHFOAM_HALO_OVERLAP); 0 without CUDA.
std::size_t cudaOverlappedHaloEvaluations();

} // namespace sph
