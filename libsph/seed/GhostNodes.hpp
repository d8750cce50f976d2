#pragma once
// Ghost nodes of the boundary particles for mDBC (English et al. 2022, Comp. Part. Mech. 9:1, sec. 2.2): the
// mirror image x_g = 2 p - x_b of boundary particle x_b through the nearest point p of the boundary
// interface. The interface is the wall surface of each seedDict shape, half a spacing from its innermost
// layer toward the fluid (the fluid's first row lies half a spacing beyond it):
//  - box, layerSide outside (a tank): the box shrunk by half a lattice spacing, without its top face when
//    openTop; the particles lie outside it, p is the nearest point of the box (x_b clamped into it), so the
//    particles of a corner (outside two faces) mirror through the corner;
//  - box, layerSide inside (an obstacle): the box grown by half a lattice spacing; the particles lie inside
//  it,
//    p is the projection onto the nearest face, and onto every face at the same distance (to 1e-6 spacing),
//    so a particle on the diagonal of a corner mirrors through the corner (edge, in 3D);
//  - polyline: the points offset by half a spacing away from layerSide, p the nearest point of its segments.
#include "case/CaseConfig.hpp"
#include "particles/BoundaryGhosts.hpp"
#include "particles/ParticleSet.hpp"

namespace sph {

// The ghost of the boundary particle at x of shape. Throws Error for a polyline without layerSide (then the
// fluid's side is unknown).
Point3 ghostNode(const BoundaryShape& shape, int dimension, const Point3& x);

// The ghosts of every boundary particle of ps: each is matched to the shape of sd that seeds a particle at
// its position (the first such shape, as sphSeed keeps the first of coincident points). Throws Error for a
// boundary particle that no shape seeds (a state from another seedDict).
template <int D> BoundaryGhosts<D> makeBoundaryGhosts(const SeedDict& sd, const ParticleSet<D>& ps);

} // namespace sph
