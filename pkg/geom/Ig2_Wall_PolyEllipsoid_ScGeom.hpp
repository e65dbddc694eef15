#pragma once
// Poly-ellipsoid against a YADE Wall (body 1 = wall, body 2 = particle, as Ig2_Wall_Sphere_ScGeom).
//
// Closed form from the support function: along the wall normal n the particle reaches down to
// n.c - h(-R^T n), so depth = h(-R^T n) - n.(c - position e_axis); exact, no iteration.
// Conventions are YADE's Ig2_Wall_Sphere_ScGeom:
//   - normal +e_axis for sense +1, -e_axis for sense -1; for sense 0 the side giving the smaller
//     depth (for a sphere: the side of its centre; at a tie -e_axis, as YADE);
//   - contactPoint is the particle's deepest point projected onto the wall plane (YADE: the
//     sphere's centre projected onto the plane), not the middle of the overlap.
// One difference: YADE's sphere depth is r - |dist| whatever side the centre is on, which shrinks
// again once the centre has crossed a one-sided wall; here the depth keeps growing (it is the
// translation along n that separates). Both agree while the centre is on the interacting side.
// branch1 is measured from position e_axis, the point where the plane crosses the global axis:
// Wall holds no in-plane position (an engine that has the wall body's position should use
// contactPoint - thatPosition; walls rarely rotate, so torque on them is rarely used).
#include "geom/ScGeom.hpp"
#include "shape/Boundaries.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct Ig2_Wall_PolyEllipsoid_ScGeom {
    // Fills geom in every case (penetrationDepth < 0 when separated); true when depth >= 0.
    // wall.axis must be 0..2 and wall.sense -1, 0 or 1 (unchecked here; the bindings check).
    static bool go(const Wall& wall, const PolyEllipsoid& shape, const Pose& pose, ScGeom& geom);
};

} // namespace pe
