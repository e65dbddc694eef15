#pragma once
// Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom: contact geometry of two angular
// poly-ellipsoids (issue 22), with ScGeom's meaning (normal unit from body 1 to body 2, depth > 0
// overlapping, contact point midway across the overlap, branches from the centroids).
//
// Depth and normal are the minimum translation distance of the two convex polytopes
// (ConvexPolytopeMtd.hpp: warm-started GJK when apart, EPA when overlapping, both exact on polytopes).
// Before it, two rejections that cost no climb: the bounding spheres (largest semi-axes) apart, then
// the circumscribing smooth poly-ellipsoids apart along the warm normal (or the centre line):
// h1(n) + h2(-n) < n . (c2 - c1) with the smooth support functions, which bound the angular ones.
// Contact point: the area centroid of the overlap of the two sections by the mid-plane normal to the
// MTD (PolytopeContactPatch.hpp). That rule keeps a particle resting on another's face stable: the
// normal is the face's (one CSO facet) and the point the patch centre, both continuous under small
// tilts, and rocking onto an edge moves the point continuously, without the witness points' jumps
// between face corners (a torque spike).
// Failure modes: those of ConvexPolytopeMtd (reported as ScGeom::converged = false, never a contact);
// where the patch has no area (depth at rounding level) the point is the witnesses' midpoint.
#include "geom/ConvexPolytopeMtd.hpp"
#include "geom/ScGeom.hpp"
#include "shape/AngularPolyEllipsoid.hpp"

namespace pe {

// What the engine keeps per pair between steps: the last normal and support vertex indices (the MTD
// solver's warm start). Default-constructed = cold.
using AngularContactWarm = PolytopeMtdWarm;

struct Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom {
    // True when the bodies overlap (penetrationDepth > 0, out fully filled). False when separated
    // (out.penetrationDepth < 0: the exact minus distance when the MTD ran, minus a lower bound of the
    // gap when a bound rejected the pair; out.normal a separating direction) or not converged
    // (out.converged = false). warm (may be nullptr) is read and updated; a rejection by the smooth
    // bound keeps its normal valid (the direction that separated the pair).
    static bool go(const AngularPolyEllipsoid& s1, const Pose& p1, const AngularPolyEllipsoid& s2,
                   const Pose& p2, AngularContactWarm* warm, const PolytopeMtdParams& prm, ScGeom& out);
    static bool go(const AngularPolyEllipsoid& s1, const Pose& p1, const AngularPolyEllipsoid& s2,
                   const Pose& p2, AngularContactWarm* warm, ScGeom& out) {
        return go(s1, p1, s2, p2, warm, PolytopeMtdParams{}, out);
    }
};

} // namespace pe
