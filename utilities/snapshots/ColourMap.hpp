#pragma once
// The colour map of the snapshots pictures: viridis (van der Walt & Smith, "A better default colour map for
// Matplotlib", SciPy 2015), perceptually uniform and monotone in lightness, so that a grey-scale print or a
// colour-blind reader still orders the values.
#include <array>
#include <cstdint>

namespace sph::snap {

using Rgb = std::array<std::uint8_t, 3>;

// The colour of s in [0, 1] (values outside are clamped; NaN gives the s = 0 colour).
Rgb viridis(double s);

// Relative luminance Y of an sRGB colour (IEC 61966-2-1 transfer function, Rec. 709 weights), in [0, 1].
double relativeLuminance(const Rgb& c);

} // namespace sph::snap
