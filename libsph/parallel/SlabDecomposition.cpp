#include "parallel/SlabDecomposition.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace sph {

int SlabBounds::owner(double x, std::int64_t id) const {
    int k = 0;
    while (k < int(cuts.size()) && (cuts[k] < x || (cuts[k] == x && cutIds[k] <= id)))
        ++k;
    return k;
}

SlabBounds equalWidthSlabs(int ranks, int axis, double lo, double hi) {
    SlabBounds b;
    b.axis = axis;
    for (int k = 1; k < ranks; ++k) {
        b.cuts.push_back(lo + (hi - lo) * double(k) / double(ranks));
        b.cutIds.push_back(SlabBounds::kWholePlane);
    }
    return b;
}

namespace {

// The particles of one rank sorted by (coordinate, id), with the counts the bisections ask for.
struct SortedKeys {
    std::vector<std::pair<double, std::int64_t>> keys;
    long long below(double c) const { // x < c
        return (long long)(std::lower_bound(keys.begin(), keys.end(),
                                            std::make_pair(c, SlabBounds::kWholePlane)) -
                           keys.begin());
    }
    long long belowKey(double c, std::int64_t id) const { // (x, id) < (c, id)
        return (long long)(std::lower_bound(keys.begin(), keys.end(), std::make_pair(c, id)) - keys.begin());
    }
};

} // namespace

SlabBounds equalCountSlabs(const Communicator& comm, int axis, const std::vector<double>& coords,
                           const std::vector<std::int64_t>& ids) {
    const int ranks = comm.size(), nCuts = ranks - 1;
    SortedKeys s;
    for (std::size_t i = 0; i < coords.size(); ++i)
        s.keys.emplace_back(coords[i], ids[i]);
    std::sort(s.keys.begin(), s.keys.end());
    const double inf = std::numeric_limits<double>::infinity();
    const double lo = comm.min(s.keys.empty() ? inf : s.keys.front().first);
    const double hi = comm.max(s.keys.empty() ? -inf : s.keys.back().first);
    const long long total = comm.sum((long long)s.keys.size());
    if (total == 0 || !(lo <= hi))
        return equalWidthSlabs(ranks, axis, 0, 0);
    std::vector<long long> target(nCuts);
    for (int k = 0; k < nCuts; ++k)
        target[k] = (total * (k + 1) + ranks / 2) / ranks;

    // 1. Coordinates: per cut, keep count(x < a) <= target <= count(x < b), halving [a, b].
    const double top = hi + std::max(1e-12, 1e-12 * std::abs(hi));
    std::vector<double> a(nCuts, lo), b(nCuts, top), mid(nCuts);
    std::vector<long long> countA(nCuts, 0), countB(nCuts, total), count(nCuts);
    auto unresolved = [&](int k) { return countA[k] != target[k] && countB[k] != target[k]; };
    for (int it = 0; it < 64; ++it) {
        bool open = false; // decided from global values only, so every rank leaves the loop together
        for (int k = 0; k < nCuts; ++k) {
            mid[k] = 0.5 * (a[k] + b[k]);
            count[k] = s.below(mid[k]);
            open = open || (unresolved(k) && mid[k] > a[k] && mid[k] < b[k]);
        }
        if (!open)
            break;
        comm.sumInPlace(count.data(), nCuts);
        for (int k = 0; k < nCuts; ++k) {
            if (!(unresolved(k) && mid[k] > a[k] && mid[k] < b[k]))
                continue;
            if (count[k] <= target[k]) {
                a[k] = mid[k];
                countA[k] = count[k];
            } else {
                b[k] = mid[k];
                countB[k] = count[k];
            }
        }
    }
    SlabBounds out;
    out.axis = axis;
    out.cuts.resize(nCuts);
    out.cutIds.assign(nCuts, SlabBounds::kWholePlane);
    // 2. A cut still between two counts has particles of one coordinate p in [a, b) (a lattice plane; if
    // several coordinates remain, the bisection ran out of halvings: take the nearer side). Split the plane
    // by id: count(x < p) + count(x == p, id < cutId) = target, by a bisection on the id.
    std::vector<double> pLo(nCuts), pHiNeg(nCuts);
    for (int k = 0; k < nCuts; ++k) {
        auto first =
            std::lower_bound(s.keys.begin(), s.keys.end(), std::make_pair(a[k], SlabBounds::kWholePlane));
        auto end =
            std::lower_bound(s.keys.begin(), s.keys.end(), std::make_pair(b[k], SlabBounds::kWholePlane));
        pLo[k] = first != end ? first->first : inf;
        pHiNeg[k] = first != end ? -(end - 1)->first : inf;
    }
    if (nCuts > 0) {
        comm.minInPlace(pLo.data(), nCuts);
        comm.minInPlace(pHiNeg.data(), nCuts);
    }
    std::vector<std::int64_t> idLo(nCuts, std::numeric_limits<std::int64_t>::min() + 1),
        idHi(nCuts, std::numeric_limits<std::int64_t>::max());
    std::vector<bool> plane(nCuts, false);
    for (int k = 0; k < nCuts; ++k) {
        if (!unresolved(k)) {
            out.cuts[k] = countA[k] == target[k] ? a[k] : b[k];
        } else if (pLo[k] == -pHiNeg[k]) {
            out.cuts[k] = pLo[k];
            plane[k] = true;
        } else {
            out.cuts[k] = std::llabs(countB[k] - target[k]) < std::llabs(countA[k] - target[k]) ? b[k] : a[k];
        }
    }
    // Invariant per plane cut: count(key < (p, idLo)) <= target < count(key < (p, idHi)) (idLo..idHi cover
    // every id but the extremes, which no particle carries).
    for (int it = 0; it < 66; ++it) {
        bool open = false;
        std::vector<std::int64_t> midId(nCuts);
        for (int k = 0; k < nCuts; ++k) {
            const std::uint64_t span = std::uint64_t(idHi[k]) - std::uint64_t(idLo[k]); // no signed overflow
            midId[k] = idLo[k] + std::int64_t(span / 2);
            count[k] = plane[k] ? s.belowKey(out.cuts[k], midId[k]) : 0;
            open = open || (plane[k] && span > 1);
        }
        if (!open)
            break;
        comm.sumInPlace(count.data(), nCuts);
        for (int k = 0; k < nCuts; ++k) {
            if (!plane[k] || std::uint64_t(idHi[k]) - std::uint64_t(idLo[k]) <= 1)
                continue;
            (count[k] <= target[k] ? idLo[k] : idHi[k]) = midId[k];
        }
    }
    for (int k = 0; k < nCuts; ++k)
        if (plane[k])
            out.cutIds[k] = idLo[k];
    return out;
}

double countImbalance(const std::vector<long long>& counts) {
    if (counts.empty())
        return 0;
    long long total = 0, largest = 0;
    for (long long c : counts) {
        total += c;
        largest = std::max(largest, c);
    }
    if (total == 0)
        return 0;
    return double(largest) * double(counts.size()) / double(total) - 1;
}

} // namespace sph
