#pragma once
// One snapshot picture: the particles of one time projected on the view plane, drawn as filled discs in world
// coordinates (v up), far to near, fluid coloured by the field through viridis, walls grey; a colour bar with
// numbered ticks and the field's name and unit at the right; a title line (case name, time) at the top.
#include "Image.hpp"

#include <string>
#include <vector>

namespace sph::snap {

struct SceneParticle {
    double u, v;   // m, plane coordinates (horizontal, vertical)
    double depth;  // m, towards the viewer: larger is nearer, drawn later
    double value;  // the field, SI unit (unused for walls)
    bool boundary; // drawn grey
};

struct Scene {
    std::vector<SceneParticle> particles;
    double uMin = 0, uMax = 1, vMin = 0, vMax = 1; // m, the view window
    bool vDown = false;                            // v grows downwards (a plan view seen from above)
    double diameter = 0;                           // m, disc diameter
    double lo = 0, hi = 1;                         // colour range; values outside are clamped to its ends
    std::string title;                             // e.g. "damBreak2D   t = 0.1 s"
    std::string label;                             // colour bar, e.g. "pressure (Pa)"
};

inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kWallGrey{150, 150, 150};
inline constexpr Rgb kInk{0, 0, 0};

// Where everything goes for a picture `width` pixels wide; the height follows from the view's aspect ratio.
struct Layout {
    int width = 0, height = 0;
    int scale = 1;              // pixels per font pixel
    int plotX0 = 0, plotY0 = 0; // top-left pixel of the view window
    int plotW = 0, plotH = 0;   // px
    int barX0 = 0, barX1 = 0;   // colour bar columns [barX0, barX1)
    int barY0 = 0, barY1 = 0;   // colour bar rows [barY0, barY1): top row hi, bottom row lo
    std::vector<double> ticks;  // values labelled on the bar
    std::vector<std::string> tickLabels;
    double uMin = 0, vMin = 0, vMax = 0, pixelsPerMetre = 0;
    bool vDown = false;

    // Pixel coordinates (continuous: pixel (i, j) spans [i, i+1) x [j, j+1)) of a point of the plane.
    double pixelU(double u) const { return plotX0 + (u - uMin) * pixelsPerMetre; }
    double pixelV(double v) const { return plotY0 + (vDown ? v - vMin : vMax - v) * pixelsPerMetre; }
};

Layout layoutFor(const Scene& scene, int width);
Image render(const Scene& scene, int width);

// Evenly spaced round values (1, 2 or 5 times a power of ten) within [lo, hi], about `target` of them, and
// their labels, with as many decimals as the spacing needs (scientific notation for very large or small).
std::vector<double> niceTicks(double lo, double hi, int target);
std::vector<std::string> tickLabels(const std::vector<double>& ticks);

} // namespace sph::snap
