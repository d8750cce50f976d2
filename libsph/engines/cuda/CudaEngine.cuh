#pragma once
// The CUDA engine: float state in cell-sorted structure-of-arrays on the device, a counting sort re-run only
// when the Verlet skin is used up, the time step reduced and consumed on the device, and the steps between
// two host checks captured as one CUDA graph.
#include "engines/Engine.hpp"
#include "engines/cuda/DeviceView.cuh"
#include <algorithm>
#include <cuda_runtime.h>
#include <memory>
#include <vector>

namespace sph::cuda {

struct CaptureBuffers; // CudaStateCapture.cu: the snapshot and pinned buffers of captureState

// -parallel: whether CUDA ranks overlap the halo exchange with the interior forces (CudaHaloOverlap.cu).
bool haloOverlapWanted(int ranks);
// Whether the engine keeps the positions' low parts: the case's choice (gpu.positions), unless
// SPHFOAM_COMPENSATED_POSITIONS=0|1 overrides it (CudaEngine.cu).
bool compensatedPositions(bool caseWants);
// Whether the leapfrog corrector runs fused with the next drift: by default in 2D (measured faster there,
// slower in 3D), unless SPHFOAM_FUSED_LEAPFROG=0|1 overrides it (CudaEngine.cu).
bool fusedLeapfrogWanted(int dimension);

// Launch size of the rank engine's per-entry kernels (halo refresh, overlap, decomposed steps): at least one
// block, since a rank may hold no particle.
constexpr int kRankBlock = 128;
inline int rankBlocks(long long n) {
    return std::max(1, int((n + kRankBlock - 1) / kRankBlock));
}

template <int D> class CudaEngine final : public Engine<D> {
  public:
    explicit CudaEngine(const EngineSettings<D>& s);
    ~CudaEngine() override;
    std::string name() const override { return "cuda"; }
    std::string kernelChoices() const override;
    void setState(const ParticleSet<D>& ps, const TimeState& ts) override;
    void getState(ParticleSet<D>& ps, TimeState& ts) override;
    // A device-side copy of the state, then its copy to pinned memory on a second stream
    // (CudaStateCapture.cu).
    std::unique_ptr<StateCapture<D>> captureState() override;
    AdvanceResult advance(double tTarget, long maxSteps, double tStop = kNoStopTime) override;
    Diagnostics diagnostics() override;
    double bytesPerParticle() const override { return n_ ? double(deviceBytes_) / double(n_) : 0.0; }
    // Carried state and the out-of-domain count: CudaEngineCarried.cu.
    bool carriesStateBetweenSteps() const override { return s_.integrator == IntegratorType::leapfrog; }
    CarriedState<D> exportCarried() override;
    void importCarried(const CarriedState<D>& c) override;
    std::size_t fluidOutsideDomain() override;

    // -parallel (CudaEngineDecomposed.cu): this engine integrates the particles of setState, this rank's
    // own, and reads the halo copies that h appends before every rate evaluation.
    void setHaloExchange(HaloExchange<D>* h) override;

    // Test hook: the neighbours within radius of every particle (as setState indices), found by the device's
    // cell traversal after a sort.
    std::vector<std::vector<std::uint32_t>> neighbourSets(double radius);

  private:
    void release();
    // n entries in use, room for capacity (>= n: -parallel keeps room for the halo behind the owned ones).
    void allocate(int n, int capacity);
    void reuseAllocation(int n);
    void* deviceAlloc(std::size_t bytes); // device memory freed by release()
    void enqueueSort();
    // the cell table's 16-bit entries (numCells + 1, rounded up to even) as 32-bit words
    long long cellTableWords() const { return (static_cast<long long>(numCells_) + 2) / 2; }
    // The force kernel's neighbour list (CudaNeighbourList.cu): sized and allocated at setState, rebuilt by
    // every sort.
    void setupNeighbourList();
    void enqueueNeighbourList();
    // pass: -1 every entry; -parallel with the halo overlap, 0 the interior entries, 1 the edge entries
    void enqueueForce(float4* a, float4* b, int reduceDt, int onlyIfRatesInvalid, int pass = -1);
    void faultResult(const Control& c, AdvanceResult& res) const;
    // -parallel (CudaEngineDecomposed.cu): the host-driven step loop, a step at a time with the collective
    // calls of the CPU engine; the halo refresh; growing the arrays while keeping the owned entries.
    AdvanceResult advanceDecomposed(double tTarget, long maxSteps, double tStop);
    // Before every evaluation: a new halo list and a sort when fullRefreshDue_ (after setState, or once some
    // rank has used up its skin), otherwise the current values of the same halo particles
    // (refreshHaloValues).
    void refreshHalo();
    void refreshHaloValues();
    // refreshHaloValues in two halves, enqueued without waiting: the candidates' values into the pinned
    // buffers; the halo's values from the host to their sorted entries.
    void enqueueHaloCandidatesDown();
    void enqueueHaloValuesUp(const ParticleSet<D>& halo);
    // One rate evaluation of a rank (CudaHaloOverlap.cu): the halo refresh and the force kernel; with the
    // overlap, the interior entries' forces run on the device while the host exchanges the halo values.
    // storedRates: into leapfrog's stored rates (RaOld, RbOld), else into Ra, Rb. A buffer is named, not
    // passed: the refresh may grow the arrays (ensureCapacity frees and reallocates every one of them).
    void evaluateWithHalo(bool storedRates, int reduceDt);
    // After a full refresh: edge flags (hs_.edge) of the sorted entries, from the halo's slab-axis
    // coordinates.
    void enqueueEdgeMarks(const ParticleSet<D>& halo);
    // The owned entries inside some other rank's band, in owned order, as host particles (the exchange's
    // input); their setState indices stay in haloSent_.
    ParticleSet<D> haloCandidates();
    // The host particles of the owned entries with setState indices haloSent_, gathered from pinned memory.
    ParticleSet<D> candidatesFromPinned(std::size_t count);
    // The halo's rows into the pinned buffers from entry `first` on (x and rho - rho0, v, e; P/rho^2 is
    // formed on the device): both refresh paths upload them from there.
    void packHaloRows(const ParticleSet<D>& halo, std::size_t first);
    void allocateHaloScratch();
    void ensureCapacity(int entries);
    void enqueueStep();
    void buildGraph();
    // mDBC (CudaMdbc.cu): the ghost nodes of ps's boundary particles to the device; the density kernel.
    void uploadGhosts(const ParticleSet<D>& ps);
    void enqueueMdbc();
    void freeGhosts();              // v_.ghost's buffer, freed and taken out of allocations_
    std::size_t ghostCapacity_ = 0; // mDBC: ghost nodes v_.ghost has room for
    Control readControl();

    EngineSettings<D> s_;
    DeviceView<D> v_{};
    int n_ = 0;        // entries on the device: the owned particles, then (-parallel) the halo copies
    int nOwned_ = 0;   // particles given to setState
    int capacity_ = 0; // entries the per-particle arrays have room for
    HaloExchange<D>* halo_ = nullptr;
    // -parallel: device buffers of the halo selection (CudaEngineDecomposed.cu), capacity_ entries each
    struct HaloScratch {
        std::uint32_t* index = nullptr;    // 0, 1, ..., the selection's input
        std::uint8_t* flag = nullptr;      // 1: inside some band
        std::uint32_t* selected = nullptr; // the flagged indices, in order
        unsigned* count = nullptr;         // how many
        float4 *A = nullptr, *B = nullptr; // their state, gathered
        float* e = nullptr;
        unsigned* extent = nullptr; // 2: min and max of the slab-axis coordinate, as order-preserving bits
        HaloBand* bands = nullptr;  // kMaxHaloBands
        void* temp = nullptr;       // CUB's selection scratch
        std::size_t tempBytes = 0;
        std::uint32_t* ownedPos = nullptr; // since the last sort: the entry of each owned setState index
        std::uint32_t* haloPos = nullptr;  // and of each halo particle (in the exchange's order)
        std::uint8_t* edge = nullptr;      // halo overlap: 1 for the entries the edge force pass computes
        double* haloAxis = nullptr; // the halo's slab-axis coordinates at the last full refresh, sorted
    } hs_;
    bool haloOverlap_ = false;             // -parallel: SPHFOAM_HALO_OVERLAP (CudaHaloOverlap.cu)
    std::vector<double> haloAxisHost_;     // the upload's source, alive until the full refresh's sync
    cudaEvent_t candidatesDown_ = nullptr; // halo overlap: the candidates' values are in the pinned buffers
    std::vector<std::uint32_t> haloSent_;  // setState indices of the candidates of the last full refresh
    std::size_t haloSize_ = 0;             // halo particles of the last full refresh
    bool fullRefreshDue_ = true;           // a new halo list and a sort before the next evaluation
    bool inSetStateOrder_ = true; // the owned entries are at [0, nOwned_) in setState order (no sort since)
    int numCells_ = 0;
    std::size_t deviceBytes_ = 0;
    long long hostStep_ = -1;
    cudaStream_t stream_ = nullptr;
    cudaGraphExec_t graph_ = nullptr;
    int stepsPerGraph_ = 25;
    bool fusedLeapfrog_ = false; // the serial leapfrog step through FusedLeapfrogKernels.cuh
    int threadsPerParticle_ = 1;
    std::vector<void*> allocations_;
    Control* hostCtrl_ = nullptr; // pinned
    ParticleSet<D> host_;         // the set given to setState: masses, kinds, ids and the output buffers
    std::shared_ptr<const ParticleSet<D>> captureTemplate_; // the same, shared with captures in flight
    // buffer sets reused while no capture holds them (CudaStateCapture.cu)
    std::vector<std::shared_ptr<CaptureBuffers>> capturePool_;
    static constexpr std::size_t kCapturePool = 2;
    int captureFailedFor_ = -1; // the particle count for which the capture buffers did not fit
    float4 *pinA_ = nullptr, *pinB_ = nullptr;
    float* pinE_ = nullptr;
    PosLo<D>* pinLo_ = nullptr; // the positions' low parts (null without them)
    std::uint32_t* pinSlot_ = nullptr;
    double lastDt_ = 0;
    unsigned* outsideCount_ = nullptr; // device: fluidOutsideDomain's counter
};

} // namespace sph::cuda
