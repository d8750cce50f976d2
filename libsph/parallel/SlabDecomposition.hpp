#pragma once
// Slabs along one axis. A bound is a coordinate plus, for particles exactly on it, an id threshold: rank k
// owns the particles whose (x[axis], id) lies at or above bound k-1 and below bound k, lexicographically (the
// first and the last slab are open-ended, so every particle has exactly one owner, also outside the domain).
// The id part lets a balanced bound split a lattice plane of particles sharing one coordinate.
#include "parallel/Communicator.hpp"
#include <cstdint>
#include <limits>
#include <vector>

namespace sph {

struct SlabBounds {
    static constexpr std::int64_t kWholePlane = std::numeric_limits<std::int64_t>::min(); // x == cut goes up

    int axis = 0;
    std::vector<double> cuts;         // m, ascending, one fewer than ranks
    std::vector<std::int64_t> cutIds; // per cut: particles at x == cut with id >= cutId are above it

    int ranks() const { return int(cuts.size()) + 1; }
    int owner(double x, std::int64_t id) const; // the rank whose slab holds the particle
};

// Equal-width slabs of [lo, hi] (method simple).
SlabBounds equalWidthSlabs(int ranks, int axis, double lo, double hi);

// Bounds that split the particles (each rank passes its coordinates and ids) into comm.size() groups of
// equal count, to within one particle. Collective: bisections on the global count below each bound, O(ranks)
// numbers per reduction, so it scales with the particle count.
SlabBounds equalCountSlabs(const Communicator& comm, int axis, const std::vector<double>& coords,
                           const std::vector<std::int64_t>& ids);

// max / mean - 1 of the counts (0 when perfectly even or all empty).
double countImbalance(const std::vector<long long>& counts);

} // namespace sph
