#pragma once
// Poly-ellipsoid against a YADE Sphere or GridNode (body 1 = sphere, body 2 = particle).
//
// The overlap along n, g(n) = r + h_pe(-n) - n.(c_pe - c_sph), is minimised over unit n; the
// minimum is the depth (r minus the signed distance from the sphere's centre to the particle's
// surface) and its minimiser the normal. Solved as the support gap of the sphere's centre
// (geom/PointDistance.hpp): Newton on the sphere, started from whichever of the warm normal (if
// given) and the normal at the radial projection of the centre has the smaller gap; the radial one
// is in the basin of the unique minimum whenever the centre is outside the particle, so a stale
// warm normal cannot lead to a spurious minimum there. A centre deep inside (deeper than a tenth of the
// smallest semi-axis) gets six more starts along the shape axes and keeps the least depth.
// Conventions are YADE's Ig2_Sphere_Sphere_ScGeom: normal from the sphere to the particle,
// contactPoint in the middle of the overlap along the normal; with all six semi-axes equal the
// result is the sphere-sphere one.
#include "geom/ScGeom.hpp"
#include "shape/Boundaries.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct Ig2_Sphere_PolyEllipsoid_ScGeom {
    // True when depth >= 0. geom is filled whenever the solver ran; when the bounding spheres are
    // apart it returns false at once with only penetrationDepth set, to a negative upper bound.
    // warmNormal: the pair's last normal (global, sphere to particle), or null.
    static bool go(const Sphere& sphere, const PolyEllipsoid& shape, const Pose& pose, ScGeom& geom,
                   const Vector3r* warmNormal = nullptr);
};

} // namespace pe
