#pragma once
// Boundary particles of one boundary shape of the seedDict: a 2D polyline or a box (its outline in 2D, its
// faces in 3D), in one layer or in several layers a spacing apart.
//
// Several layers are what dynamic boundary particles need (DBC, Crespo et al. 2007): a fluid particle next to
// the wall must find boundary particles over its whole kernel support (radius 2h, 2.6-3 dx for h/dx
// = 1.3-1.5), or the truncated kernel sum pulls it into the wall as with a single line of Lennard-Jones
// particles.
#include "case/CaseConfig.hpp"
#include <vector>

namespace sph {

// Appends the particles of `shape` to `out` (duplicates within the shape, e.g. shared corners, are not
// produced; duplicates across shapes are removed by the caller). Throws Error when the layers do not fit
// (an inward layer of a polyline or box collapses).
void seedBoundaryShape(const BoundaryShape& shape, int dimension, std::vector<Point3>& out);

// The vertices of a polyline shape offset by distance d to its layerSide (d < 0: to the other side, the
// fluid's), with mitred corners; the layers of seedBoundaryShape lie at d = l spacing. Throws Error when the
// points coincide or turn back, or (d > 0) when the offset collapses.
std::vector<Point3> offsetPolyline(const BoundaryShape& shape, double d);

} // namespace sph
