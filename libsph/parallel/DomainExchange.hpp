#pragma once
// The domain decomposition of one rank: which particles it owns (those in its slab, migrated there between
// advance chunks), and the halo copies of other ranks' particles its engine reads during a rate evaluation.
//
// The halo is chosen from the positions at every evaluation, not once per chunk: rank s receives every
// particle of rank r whose coordinate along the slab axis lies within haloWidth of the extent [lo_s, hi_s] of
// s's owned particles. A neighbour of an owned particle (|x_i - x_j| < radius) always passes that test, so
// each owned particle sees exactly its serial neighbours however far it has drifted since the last migration;
// migration only keeps the halos thin and the work balanced.
#include "engines/Engine.hpp"
#include "parallel/Communicator.hpp"
#include "parallel/ParticleRecords.hpp"
#include "parallel/SlabDecomposition.hpp"

namespace sph {

template <int D> class DomainExchange final : public HaloExchange<D> {
  public:
    // haloWidth: m, the engine's interaction radius (the kernel support or the Lennard-Jones cut-off).
    DomainExchange(const Communicator& comm, SlabBounds bounds, double haloWidth);

    // HaloExchange, called by the engine: ps holds owned() owned particles (plus the previous halo, dropped).
    void refresh(ParticleSet<D>& ps) override;
    int axis() const override { return bounds_.axis; }
    int ranks() const override { return comm_.size(); }
    std::vector<HaloBand> bands(double lo, double hi, double margin) override;
    ParticleSet<D> exchange(const ParticleSet<D>& candidates) override;
    ParticleSet<D> exchangeAgain(const ParticleSet<D>& candidates) override;
    void refreshAgain(ParticleSet<D>& ps) override;
    double globalMinDeltaT(double dt) override;
    bool anyRank(bool local) override;
    unsigned anyRankEach(unsigned localFlags) override;

    std::size_t owned() const { return owned_; }
    // ps (owned particles only) becomes this rank's owned set: call after setting ps outside the engine.
    void setOwned(std::size_t n) { owned_ = n; }
    const SlabBounds& bounds() const { return bounds_; }
    void setBounds(const SlabBounds& b) { bounds_ = b; }
    std::size_t haloSize() const { return halo_; } // halo copies received at the last refresh

    // Sends every particle of ps (owned only) outside this rank's slab to its owner and takes in those sent
    // here; ps ends sorted by id. carried, if not empty, holds ps's carried rates and travels along. Returns
    // the number of particles this rank sent. Collective.
    std::size_t migrate(ParticleSet<D>& ps, CarriedState<D>* carried = nullptr);

    // Every rank's ps (owned only) on rank 0, sorted by id; other ranks get an empty set. The same for
    // carried when given (and not empty on any rank). Collective.
    ParticleSet<D> gather(const ParticleSet<D>& ps, const CarriedState<D>* carried = nullptr,
                          CarriedState<D>* carriedOut = nullptr) const;

  private:
    // The particles of `from` that the last exchange() sent, sent again with from's values; what comes back
    // (the same halo particles, in the same order). Collective.
    std::vector<ParticleRecord<D>> sendAgain(const ParticleSet<D>& from);

    const Communicator& comm_;
    SlabBounds bounds_;
    double haloWidth_;
    std::size_t owned_ = 0;
    std::size_t halo_ = 0;
    std::vector<HaloBand> bands_; // of the last bands() call, indexed by rank (this rank's: empty)
    // of the last exchange(): the candidates sent to each rank (indices), and how many candidates there were
    std::vector<std::vector<std::uint32_t>> sentTo_;
    std::size_t candidates_ = 0;
};

} // namespace sph
