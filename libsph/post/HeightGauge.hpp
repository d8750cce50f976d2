#pragma once
// Free-surface height gauges: the height of the fluid above the floor along a vertical line (x in 2D, (x, z)
// in 3D; y is the vertical axis).
#include "post/ShepardInterpolation.hpp"

#include <array>

namespace sph {

// The line's horizontal position: {x} in 2D, {x, z} in 3D.
template <int D> using GaugePosition = std::array<double, D - 1>;

// Which crossing of phi = 0.5 is the free surface.
enum class GaugeMethod {
    highestCrossing, // the highest downward crossing: counts a sheet or jet above an air gap as water
    floorConnected   // the first downward crossing above the floor: the top of the water connected to the
                   // floor; a splash, jet or drop above a gap is ignored (robust to splashes). The walk must
                   // find phi >= 0.5 within one kernel radius of the floor, else the gauge reads 0 (dry).
};

// Samples the kernel fluid fraction phi(y) = sum_j V_j W(x_line(y) - x_j) (FluidInterpolator::volumeSum) at
// steps of dx/4 from floorLevel up to the top of the fluid near the line. phi ~ 1 inside the fluid and ~0.5
// on a flat free surface (half the kernel's support is filled), so the surface is the highest y with phi >=
// 0.5; the crossing is interpolated linearly between the two bracketing samples. Returns that y minus
// floorLevel, 0 if phi never reaches 0.5 (dry, or a layer thinner than about h). A lone drop cannot register:
// its peak phi is V W(0) = 7/(4 pi 1.3^2) = 0.33 in 2D. method selects the crossing (see GaugeMethod); the
// default keeps the original behaviour. Cost: O(N) to collect the particles near the line, then O(samples x
// neighbours).
template <int D>
double gaugeHeight(const FluidInterpolator<D>& interp, const GaugePosition<D>& position, double floorLevel,
                   double dx, GaugeMethod method = GaugeMethod::highestCrossing);

} // namespace sph
