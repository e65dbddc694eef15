#pragma once
// Angular poly-ellipsoid against a YADE Wall (body 1 = wall, body 2 = particle).
//
// Exact: the particle's lowest vertex along the wall normal n (hill climbing, warm index) gives
// depth = h(-n) - n . (c - position e_axis). Side and normal as Ig2_Wall_PolyEllipsoid_ScGeom (sense
// +-1: +-e_axis; 0: the side of the smaller depth, -e_axis at a tie). Contact point: the patch rule
// (AngularContactPatch.hpp), the area centroid of the particle's section by the plane halfway
// between the wall and the lowest vertex, so a particle resting on a face gets the face patch's centre
// (continuous under tilts; the lowest vertex would jump between the face's corners). Where the section
// has no area (depth at rounding level, or separated) the lowest vertex projected on that plane.
// branch1 is measured from position e_axis, as the smooth functor.
#include "geom/ConvexPolytopeMtd.hpp"
#include "geom/ScGeom.hpp"
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/Boundaries.hpp"

namespace pe {

struct Ig2_Wall_AngularPolyEllipsoid_ScGeom {
    // Fills geom in every case (penetrationDepth < 0 when separated); true when depth >= 0. warmVertex
    // (may be nullptr): the last lowest vertex, read and updated. wall.axis must be 0..2 and wall.sense
    // -1, 0 or 1 (unchecked here).
    // rule WitnessMidpoint: the lowest vertex projected on the mid-plane, always (where the gradient
    // of the depth acts).
    static bool go(const Wall& wall, const AngularPolyEllipsoid& shape, const Pose& pose, ScGeom& geom,
                   int* warmVertex = nullptr, ContactPointRule rule = ContactPointRule::PatchCentroid);
};

} // namespace pe
