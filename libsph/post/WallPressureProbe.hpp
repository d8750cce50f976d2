#pragma once
// Wall pressure sensors for the probes utility: the pressure a transducer of finite size would read, i.e. the
// SPH-interpolated pressure averaged over a small patch of the wall (a segment in 2D, a disc in 3D) sampled
// just inside the fluid, and optionally averaged over a short time window.
//
// Why: a single SPH point probe on a wall is noisy (particle disorder, the acoustic noise of weakly
// compressible SPH) and depends on how far from the wall it is placed. Averaging over the sensor's face is
// what the experiment's transducer does physically; the SPHERIC and DualSPHysics validations of wall impacts
// likewise average over the sensor area and/or low-pass the signal (Crespo et al. 2015, Comput. Phys. Commun.
// 187:204, sec. 6.2; Lobovsky et al. 2014, J. Fluids Struct. 48:407, on the effect of sensor size).
#include "case/CaseConfig.hpp"
#include "post/ShepardInterpolation.hpp"

#include <array>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace sph {

// One sensor, as read from probesDict's wallPressureProbes.
struct WallPatch {
    std::string name;
    Point3 centre{0, 0, 0}; // m, centre of the sensor face on the wall surface
    Point3 normal{1, 0, 0}; // -, unit normal pointing from the wall into the fluid
    double radius = 0;      // m, half-length of the segment (2D) or radius of the disc (3D); 0: one point
    std::optional<double>
        offset; // m, distance of the sampling points from the wall along normal; default dx/2
};

// Sampling points of a patch: the centre moved `offset` along the normal, then a symmetric set in the wall's
// tangent plane: 2D, 2k + 1 equally spaced points on the segment [-radius, radius]; 3D, the points of a
// square lattice of spacing radius/k that lie in the disc. k = max(2, ceil(radius / spacing)); radius 0 gives
// the single centre point. The set is symmetric about the centre, so for a field linear along the wall the
// mean over it equals the value at the centre. normal must be a unit vector (the reader normalises it).
template <int D>
std::vector<std::array<double, D>> wallPatchPoints(const WallPatch& patch, double offset, double spacing);

struct WallPressureSample {
    double value = 0;       // Pa, mean over all patch points, dry points counting 0 (gauge pressure)
    std::size_t wet = 0;    // patch points that were wet
    std::size_t points = 0; // patch points
};

// Area average of the Shepard-interpolated pressure over the points. A dry point (no fluid within the kernel
// support, FluidInterpolator::interpolate) counts as 0: the transducer's dry part feels the ambient pressure,
// which is the zero of the Tait pressure. (D is deduced from interp only: std::array's size is not an int.)
template <int D>
WallPressureSample wallPatchPressure(const FluidInterpolator<D>& interp, const std::vector<double>& pressure,
                                     const std::type_identity_t<std::vector<std::array<double, D>>>& points);

// Centred moving average of a sampled signal: out[i] is the mean of the values[j] with
// |times[j] - times[i]| <= window / 2 (so near the ends the window is one-sided and shorter). window 0
// returns the values unchanged. times must be increasing. Each column of rows (one row per time) is averaged.
std::vector<std::vector<double>> centredMovingAverage(const std::vector<double>& times,
                                                      const std::vector<std::vector<double>>& rows,
                                                      double window);

} // namespace sph
