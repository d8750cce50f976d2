#include "post/HeightGauge.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace sph {

template <int D>
double gaugeHeight(const FluidInterpolator<D>& interp, const GaugePosition<D>& position, double floorLevel,
                   double dx, GaugeMethod method) {
    if (!(dx > 0))
        throw Error(fmt::format("height gauge: particle spacing must be positive, got {}", dx));
    const ParticleSet<D>& ps = interp.particles();
    const double r = interp.radius();

    // Fluid particles whose horizontal distance to the line is within the support: only they can contribute.
    struct Near {
        double y;
        double h2; // squared horizontal distance to the line
        double volume;
    };
    std::vector<Near> near;
    for (std::size_t j = 0; j < ps.size(); ++j) {
        if (ps.kind[j] != ParticleKind::fluid)
            continue;
        double h2 = 0;
        for (int k = 0, c = 0; k < D; ++k) {
            if (k == 1)
                continue; // y, the vertical axis
            const double d = ps.x[k][j] - position[std::size_t(c++)];
            h2 += d * d;
        }
        if (h2 < r * r && std::isfinite(ps.x[1][j]))
            near.push_back({ps.x[1][j], h2, ps.m[j] / ps.rho[j]});
    }
    if (near.empty())
        return 0;
    std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.y < b.y; });

    const KernelParams<double>& kp = interp.kernel();
    auto phi = [&](double y) {
        auto it = std::lower_bound(near.begin(), near.end(), y - r,
                                   [](const Near& n, double v) { return n.y < v; });
        double s = 0;
        for (; it != near.end() && it->y < y + r; ++it) {
            const double dy = it->y - y;
            s += it->volume * evalKernel(kp, it->h2 + dy * dy).W;
        }
        return s;
    };

    const double step = dx / 4;
    const double top = near.back().y + r; // above this phi is 0
    if (top <= floorLevel)
        return 0;
    const auto samples = std::size_t(std::ceil((top - floorLevel) / step)) + 1;
    double height = 0;
    double prev = phi(floorLevel);
    bool wetAtFloor = prev >= 0.5;
    for (std::size_t s = 1; s <= samples; ++s) {
        const double y = double(s) * step;
        const double cur = phi(floorLevel + y);
        if (method == GaugeMethod::floorConnected && !wetAtFloor) {
            // The water must start within one kernel radius of the floor (phi there is ~0.5-0.7 on a wet
            // floor, the floor's own particles not being fluid).
            if (cur >= 0.5)
                wetAtFloor = true;
            else if (y > r)
                return 0;
        } else if (prev >= 0.5 && cur < 0.5) { // a downward crossing
            height = double(s - 1) * step + (prev - 0.5) / (prev - cur) * step;
            if (method == GaugeMethod::floorConnected)
                return height; // the first one: top of the connected water
        }
        prev = cur;
    }
    return height;
}

template double gaugeHeight<2>(const FluidInterpolator<2>&, const GaugePosition<2>&, double, double,
                               GaugeMethod);
template double gaugeHeight<3>(const FluidInterpolator<3>&, const GaugePosition<3>&, double, double,
                               GaugeMethod);

} // namespace sph
