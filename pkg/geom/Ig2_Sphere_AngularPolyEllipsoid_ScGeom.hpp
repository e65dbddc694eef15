#pragma once
// Angular poly-ellipsoid against a YADE Sphere (body 1 = sphere, body 2 = particle).
//
// The sphere is its centre plus a radius: the MTD of the point and the polytope (GJK for the distance
// from outside, EPA for the depth of a centre inside; ConvexPolytopeMtd.hpp) plus the radius.
// normal: from the sphere to the particle; contactPoint: midway between the sphere's deepest point
// c + r n and the particle's point nearest the centre (outside) or EPA's face point (inside).
// Failure modes: ConvexPolytopeMtd's, reported as converged = false.
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "shape/Boundaries.hpp"

namespace pe {

struct Ig2_Sphere_AngularPolyEllipsoid_ScGeom {
    // As the angular pair's go; branch1 from the sphere's centre.
    static bool go(const Sphere& sphere, const AngularPolyEllipsoid& shape, const Pose& pose,
                   AngularContactWarm* warm, ScGeom& out);
};

} // namespace pe
