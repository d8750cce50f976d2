#include "post/ShepardInterpolation.hpp"

#include "core/Error.hpp"

#include <fmt/format.h>
#include <limits>

namespace sph {

template <int D>
FluidInterpolator<D>::FluidInterpolator(const ParticleSet<D>& ps, double h)
    : ps_(ps), kernel_(makeKernelParams<D, double>(KernelType::wendlandC2, h)) {
    if (!(h > 0)) throw Error(fmt::format("interpolation smoothing length must be positive, got {}", h));
    cell_ = kernel_.radius; // cell = support radius: every neighbour is in the 3^D cells around the point

    std::vector<std::size_t> fluid;
    fluid.reserve(ps.size());
    Point lo, hi;
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < ps.size(); ++j) {
        if (ps.kind[j] != ParticleKind::fluid) continue;
        bool finite = true;
        for (int k = 0; k < D; ++k) finite = finite && std::isfinite(ps.x[k][j]);
        if (!finite) continue; // a diverged particle must not blow up the grid
        fluid.push_back(j);
        for (int k = 0; k < D; ++k) {
            lo[k] = std::min(lo[k], ps.x[k][j]);
            hi[k] = std::max(hi[k], ps.x[k][j]);
        }
    }
    if (fluid.empty()) return;

    double total = 1;
    for (int k = 0; k < D; ++k) {
        origin_[k] = lo[k];
        cells_[k] = std::int64_t(std::floor((hi[k] - lo[k]) / cell_)) + 1;
        total *= double(cells_[k]);
    }
    // Linear keys must fit 64 bits; 1e18 cells would mean particles 1e6 kernel radii apart in every direction.
    if (total > 1e18)
        throw Error(fmt::format("fluid particles span {:.3g} interpolation cells; positions are corrupt", total));

    std::vector<std::pair<std::uint64_t, std::size_t>> binned;
    binned.reserve(fluid.size());
    for (std::size_t j : fluid) {
        std::uint64_t key = 0;
        for (int k = 0; k < D; ++k) {
            std::int64_t c = std::int64_t(std::floor((ps.x[k][j] - origin_[k]) / cell_));
            c = std::clamp<std::int64_t>(c, 0, cells_[k] - 1); // guards the rounding at hi
            key = key * std::uint64_t(cells_[k]) + std::uint64_t(c);
        }
        binned.emplace_back(key, j);
    }
    std::sort(binned.begin(), binned.end());
    keys_.resize(binned.size());
    index_.resize(binned.size());
    for (std::size_t i = 0; i < binned.size(); ++i) {
        keys_[i] = binned[i].first;
        index_[i] = binned[i].second;
    }
}

template <int D> double FluidInterpolator<D>::volumeSum(const Point& x) const {
    double s = 0;
    forEachNeighbour(x, [&](std::size_t j, double w) { s += ps_.m[j] / ps_.rho[j] * w; });
    return s;
}

template <int D>
InterpolationSample FluidInterpolator<D>::interpolate(const Point& x, const std::vector<double>& field) const {
    if (field.size() != ps_.size())
        throw Error(fmt::format("interpolated field has {} values for {} particles", field.size(), ps_.size()));
    double num = 0, den = 0;
    forEachNeighbour(x, [&](std::size_t j, double w) {
        const double vw = ps_.m[j] / ps_.rho[j] * w;
        num += field[j] * vw;
        den += vw;
    });
    InterpolationSample s;
    s.volumeSum = den;
    s.dry = !(den >= kDryVolumeSum);
    s.value = s.dry ? 0.0 : num / den;
    return s;
}

template <int D> std::vector<double> particlePressures(const ParticleSet<D>& ps, const TaitParams<double>& eos) {
    std::vector<double> p(ps.size());
    for (std::size_t j = 0; j < ps.size(); ++j) p[j] = taitPressure(eos, ps.rho[j]);
    return p;
}

template class FluidInterpolator<2>;
template class FluidInterpolator<3>;
template std::vector<double> particlePressures<2>(const ParticleSet<2>&, const TaitParams<double>&);
template std::vector<double> particlePressures<3>(const ParticleSet<3>&, const TaitParams<double>&);

} // namespace sph
