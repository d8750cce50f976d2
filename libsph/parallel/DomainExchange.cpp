#include "parallel/DomainExchange.hpp"
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace sph {

namespace {
template <int D> double carriedStableDeltaT(const CarriedState<D>* c) {
    return c && !c->empty() ? c->stableDeltaT : std::numeric_limits<double>::infinity();
}
} // namespace

template <int D>
DomainExchange<D>::DomainExchange(const Communicator& comm, SlabBounds bounds, double haloWidth)
    : comm_(comm), bounds_(std::move(bounds)), haloWidth_(haloWidth) {}

template <int D> void DomainExchange<D>::refresh(ParticleSet<D>& ps) {
    ps.resize(owned_);
    const auto& c = ps.x[bounds_.axis];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < owned_; ++i) {
        lo = std::min(lo, c[i]);
        hi = std::max(hi, c[i]);
    }
    bands(lo, hi, 0.0);
    const ParticleSet<D> in = exchange(ps);
    const std::size_t n0 = ps.size();
    ps.resize(n0 + in.size());
    for (std::size_t j = 0; j < in.size(); ++j)
        storeParticle(ps, n0 + j, packParticle(in, j));
}

template <int D> std::vector<HaloBand> DomainExchange<D>::bands(double lo, double hi, double margin) {
    const int me = comm_.rank(), ranks = comm_.size();
    const std::vector<double> los = comm_.allgather(lo), his = comm_.allgather(hi);
    // Wider than the radius by more than float rounding (the CUDA engine tests distances in float, which
    // may accept a pair up to ~2e-7 relative beyond the radius), so such a pair is never left out; a particle
    // too many costs a copy, never a change in the result (the engine tests the distance itself).
    const double w = haloWidth_ * (1 + 1e-5) + std::max(margin, 0.0) + 1e-300;
    bands_.assign(
        ranks, HaloBand{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
    std::vector<HaloBand> out;
    for (int s = 0; s < ranks; ++s)
        if (s != me) {
            bands_[s] = {los[s] - w, his[s] + w}; // an empty rank's (lo = inf, hi = -inf) holds nothing
            out.push_back(bands_[s]);
        }
    return out;
}

template <int D> ParticleSet<D> DomainExchange<D>::exchange(const ParticleSet<D>& candidates) {
    const int ranks = comm_.size();
    const auto& c = candidates.x[bounds_.axis];
    std::vector<std::vector<ParticleRecord<D>>> sendTo(ranks);
    sentTo_.assign(ranks, {});
    candidates_ = candidates.size();
    for (std::size_t i = 0; i < candidates.size(); ++i)
        for (int s = 0; s < ranks; ++s)
            if (c[i] >= bands_[s].lo && c[i] <= bands_[s].hi) {
                sendTo[s].push_back(packParticle(candidates, i));
                sentTo_[s].push_back(std::uint32_t(i));
            }
    const auto in = comm_.exchange(sendTo);
    ParticleSet<D> out;
    appendParticles(out, in);
    halo_ = in.size();
    return out;
}

template <int D> ParticleSet<D> DomainExchange<D>::exchangeAgain(const ParticleSet<D>& candidates) {
    if (candidates.size() != candidates_)
        throw Error(
            fmt::format(fmt::runtime("internal: halo exchanged again with {} candidates, last time {}"),
                        candidates.size(), candidates_));
    ParticleSet<D> out;
    appendParticles(out, sendAgain(candidates));
    return out;
}

template <int D> void DomainExchange<D>::refreshAgain(ParticleSet<D>& ps) {
    // refresh() made the owned particles the candidates and appended the halo behind them
    if (candidates_ != owned_ || ps.size() != owned_ + halo_)
        throw Error(fmt::format(fmt::runtime("internal: halo refreshed again over {} particles, the refresh "
                                             "left {} owned and {} halo"),
                                ps.size(), owned_, halo_));
    const auto in = sendAgain(ps); // reads only the owned particles (the indices sent last time)
    for (std::size_t j = 0; j < in.size(); ++j)
        storeParticle(ps, owned_ + j, in[j]);
}

template <int D> std::vector<ParticleRecord<D>> DomainExchange<D>::sendAgain(const ParticleSet<D>& from) {
    const int ranks = comm_.size();
    if (int(sentTo_.size()) != ranks)
        throw Error("internal: halo exchanged again before any exchange");
    std::vector<std::vector<ParticleRecord<D>>> sendTo(ranks);
    for (int s = 0; s < ranks; ++s) {
        sendTo[s].reserve(sentTo_[s].size());
        for (const std::uint32_t i : sentTo_[s])
            sendTo[s].push_back(packParticle(from, i));
    }
    auto in = comm_.exchange(sendTo); // in rank order, each rank's in its order: as last time
    if (in.size() != halo_)
        throw Error(
            fmt::format(fmt::runtime("internal: halo exchanged again brought {} particles, last time {}"),
                        in.size(), halo_));
    return in;
}

template <int D> double DomainExchange<D>::globalMinDeltaT(double dt) {
    // MPI's min of a NaN is undefined: carry "some rank has NaN" as a second, negated flag.
    const bool nan = std::isnan(dt);
    double v[2] = {nan ? std::numeric_limits<double>::infinity() : dt, nan ? -1.0 : 0.0};
    comm_.minInPlace(v, 2);
    return v[1] < 0 ? std::numeric_limits<double>::quiet_NaN() : v[0];
}

template <int D> bool DomainExchange<D>::anyRank(bool local) {
    return comm_.max(local ? 1.0 : 0.0) > 0;
}

template <int D> unsigned DomainExchange<D>::anyRankEach(unsigned localFlags) {
    constexpr int n = HaloExchange<D>::kAnyRankBits;
    double v[n]; // -1 where the flag is set: the min over ranks is -1 where any rank set it
    for (int k = 0; k < n; ++k)
        v[k] = (localFlags >> k) & 1u ? -1.0 : 0.0;
    comm_.minInPlace(v, n);
    unsigned any = 0;
    for (int k = 0; k < n; ++k)
        any |= v[k] < 0 ? 1u << k : 0u;
    return any;
}

template <int D> std::size_t DomainExchange<D>::migrate(ParticleSet<D>& ps, CarriedState<D>* carried) {
    const int me = comm_.rank(), ranks = comm_.size();
    const bool withCarried = comm_.max(carried && !carried->empty() ? 1.0 : 0.0) > 0;
    // each holder's stable step is the min over its own fluid; a rank without rates (one that read no state
    // file, or owns no particle) has none: +inf, not its default 0, which would stop the run
    const double stableDeltaT = withCarried ? comm_.min(carriedStableDeltaT(carried)) : 0.0;
    if (withCarried && (!carried || carried->size() != ps.size()))
        throw Error("migration: the carried rates do not match the particles on rank " + std::to_string(me));
    std::vector<std::vector<ParticleRecord<D>>> sendTo(ranks);
    std::vector<std::vector<CarriedRecord<D>>> carriedTo(ranks);
    std::size_t kept = 0, sent = 0;
    const auto& c = ps.x[bounds_.axis];
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const int to = bounds_.owner(c[i], ps.id[i]);
        if (to != me) {
            sendTo[to].push_back(packParticle(ps, i));
            if (withCarried)
                carriedTo[to].push_back(packCarried(*carried, i));
            ++sent;
            continue;
        }
        if (kept != i) {
            storeParticle(ps, kept, packParticle(ps, i));
            if (withCarried)
                carried->moveEntry(i, kept);
        }
        ++kept;
    }
    ps.resize(kept);
    appendParticles(ps, comm_.exchange(sendTo));
    if (withCarried) {
        carried->resize(kept);
        const auto in = comm_.exchange(carriedTo);
        carried->resize(kept + in.size());
        for (std::size_t j = 0; j < in.size(); ++j)
            storeCarried(*carried, kept + j, in[j]);
        carried->stableDeltaT = stableDeltaT;
    }
    const auto order = idOrder(ps);
    if (!isIdentity(order)) { // nothing arrived and the order was kept: no copy of every particle
        permuteParticles(ps, order);
        if (withCarried)
            permuteCarried(*carried, order);
    }
    owned_ = ps.size();
    return sent;
}

template <int D>
ParticleSet<D> DomainExchange<D>::gather(const ParticleSet<D>& ps, const CarriedState<D>* carried,
                                         CarriedState<D>* carriedOut) const {
    std::vector<ParticleRecord<D>> mine(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i)
        mine[i] = packParticle(ps, i);
    ParticleSet<D> all;
    appendParticles(all, comm_.gatherToRoot(mine));
    const auto order = idOrder(all);
    permuteParticles(all, order);
    if (carriedOut) {
        carriedOut->clear();
        const bool withCarried = comm_.max(carried && !carried->empty() ? 1.0 : 0.0) > 0;
        if (withCarried) {
            std::vector<CarriedRecord<D>> rec(ps.size());
            if (!carried || carried->size() != ps.size())
                throw Error("gather: the carried rates do not match the particles");
            for (std::size_t i = 0; i < ps.size(); ++i)
                rec[i] = packCarried(*carried, i);
            const auto in = comm_.gatherToRoot(rec);
            carriedOut->resize(in.size());
            for (std::size_t j = 0; j < in.size(); ++j)
                storeCarried(*carriedOut, j, in[j]);
            carriedOut->stableDeltaT = comm_.min(carriedStableDeltaT(carried)); // as in migrate
            permuteCarried(*carriedOut, order);
        }
    }
    return all;
}

template class DomainExchange<2>;
template class DomainExchange<3>;

} // namespace sph
