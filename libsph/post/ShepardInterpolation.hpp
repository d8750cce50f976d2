#pragma once
// SPH interpolation of particle fields at arbitrary points for the post-processors (probes, height gauges).
// Only fluid particles contribute: boundary particles carry a Lennard-Jones force, not a fluid volume.
//
// Kernel: Wendland C2 (support 2h) with h = 1.3 dx, whatever the solver used. It is compactly supported
// (cheap, no truncation error) and smooth; 1.3 dx is the usual h/dx of Monaghan 1994 and gives about
// 20 neighbours in 2D, enough for a stable Shepard sum.
#include "particles/ParticleSet.hpp"
#include "physics/EquationOfState.hpp"
#include "physics/Kernels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sph {

inline constexpr double kInterpolationHOverDx = 1.3;
// Below this Shepard sum a probe is "dry" (outside the fluid or at a lone droplet) and reports 0.
// A full neighbourhood sums to ~1; a point on a flat free surface to ~0.5.
inline constexpr double kDryVolumeSum = 0.1;

struct InterpolationSample {
    double value = 0;     // Shepard-normalised value, 0 when dry
    double volumeSum = 0; // sum_j V_j W, the Shepard denominator
    bool dry = true;
};

// Fluid particles binned into cells of the kernel radius, so a query visits 3^D cells. Cells are stored as
// sorted linear keys (not a dense grid), so memory is O(N) even when a splash flies far from the bulk.
// Holds a reference to the particle set: it must outlive the interpolator and not be resized meanwhile.
template <int D> class FluidInterpolator {
  public:
    using Point = std::array<double, D>;

    FluidInterpolator(const ParticleSet<D>& ps, double h);

    double h() const { return kernel_.h; }
    double radius() const { return kernel_.radius; }
    const KernelParams<double>& kernel() const { return kernel_; }
    const ParticleSet<D>& particles() const { return ps_; }

    // Calls f(j, W(x - x_j)) for every fluid particle j with |x - x_j| < radius.
    template <class F> void forEachNeighbour(const Point& x, F&& f) const {
        if (keys_.empty()) return;
        std::array<std::int64_t, D> c;
        for (int k = 0; k < D; ++k) {
            const double ck = std::floor((x[k] - origin_[k]) / cell_);
            if (!(ck >= -1.0 && ck <= double(cells_[k]))) return; // far outside (or NaN): no neighbours
            c[k] = std::int64_t(ck);
        }
        std::array<std::int64_t, D> o{};
        for (int k = 0; k < D; ++k) o[k] = -1;
        while (true) {
            bool inside = true;
            std::uint64_t key = 0;
            for (int k = 0; k < D; ++k) {
                const std::int64_t ck = c[k] + o[k];
                inside = inside && ck >= 0 && ck < cells_[k];
                key = key * std::uint64_t(cells_[k]) + std::uint64_t(ck);
            }
            if (inside) {
                auto range = std::equal_range(keys_.begin(), keys_.end(), key);
                for (auto it = range.first; it != range.second; ++it) {
                    const std::size_t j = index_[std::size_t(it - keys_.begin())];
                    double r2 = 0;
                    for (int k = 0; k < D; ++k) {
                        const double d = x[k] - ps_.x[k][j];
                        r2 += d * d;
                    }
                    if (r2 < kernel_.radius * kernel_.radius) f(j, evalKernel(kernel_, r2).W);
                }
            }
            int k = 0; // odometer over the 3^D offsets
            while (k < D && o[k] == 1) o[k++] = -1;
            if (k == D) break;
            ++o[k];
        }
    }

    // S(x) = sum_j V_j W(x - x_j), V_j = m_j / rho_j: the kernel estimate of the fluid fraction
    // (Monaghan 1992, eq. 2.1 with f = 1).
    double volumeSum(const Point& x) const;

    // Shepard-normalised interpolation f(x) = sum_j f_j V_j W / sum_j V_j W (Shepard 1968; Randles &
    // Libersky 1996, eq. 10): exact for constant fields and, on a symmetric neighbourhood, for linear ones.
    // field is indexed like the particle set. Dry (value 0) where the sum is below kDryVolumeSum.
    InterpolationSample interpolate(const Point& x, const std::vector<double>& field) const;

  private:
    const ParticleSet<D>& ps_;
    KernelParams<double> kernel_;
    double cell_ = 1;
    Point origin_{};
    std::array<std::int64_t, D> cells_{};
    std::vector<std::uint64_t> keys_;  // sorted cell key of each binned fluid particle
    std::vector<std::size_t> index_;   // particle index, same order as keys_
};

// Per-particle Tait pressure P_j = B[(rho_j/rho0)^gamma - 1], indexed like the particle set.
template <int D> std::vector<double> particlePressures(const ParticleSet<D>& ps, const TaitParams<double>& eos);

} // namespace sph
