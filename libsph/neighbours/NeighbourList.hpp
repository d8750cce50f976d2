#pragma once
// A compressed neighbour list (Cabana-style interface: numNeighbours / neighbour) of every particle within a
// radius of each particle, self excluded. Built either from a cell list (O(N)) or by testing all pairs
// (O(N^2), the seed's N-body approach, kept as the reference the tests compare against).
// Deterministic: each particle's neighbours come in increasing index order whatever the thread count.
#include "neighbours/CellGrid.hpp"
#include <array>
#include <cstdint>
#include <vector>

namespace sph {

template <int D> class NeighbourList {
  public:
    // positions: D arrays of n coordinates; domain bounds the cell grid (points outside are clamped).
    void buildCellList(const std::array<const double*, D>& x, std::size_t n, double radius,
                       const double* domainMin, const double* domainMax);
    void buildAllPairs(const std::array<const double*, D>& x, std::size_t n, double radius);
    // Later builds list each particle's neighbours in increasing key[j] (n entries, read during the build)
    // instead of increasing j; null restores index order. A rank of a decomposition passes the ids, so its
    // sums run in the serial order.
    void setOrderKey(const std::int64_t* key) { key_ = key; }

    std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
    int numNeighbours(std::size_t i) const { return int(offsets_[i + 1] - offsets_[i]); }
    std::uint32_t neighbour(std::size_t i, int k) const { return list_[offsets_[i] + k]; }
    const std::uint32_t* begin(std::size_t i) const { return list_.data() + offsets_[i]; }
    const std::uint32_t* end(std::size_t i) const { return list_.data() + offsets_[i + 1]; }
    std::size_t totalPairs() const { return list_.size(); }

  private:
    template <class Visit> void fill(std::size_t n, Visit&& visitCandidates, const std::array<const double*, D>& x,
                                     double radius);
    const std::int64_t* key_ = nullptr;
    std::vector<std::uint64_t> offsets_;
    std::vector<std::uint32_t> list_;
    // cell-list scratch, kept between builds to avoid reallocation
    std::vector<std::uint32_t> cellStart_, sorted_, cellOfParticle_;
};

} // namespace sph
