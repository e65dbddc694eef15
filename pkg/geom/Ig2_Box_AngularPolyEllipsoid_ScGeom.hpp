#pragma once
// Angular poly-ellipsoid against a YADE Box (body 1 = box, body 2 = particle): the MTD of the two
// convex polytopes (ConvexPolytopeMtd.hpp) and the patch contact point rule, as the angular pair
// (Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp), with the same failure modes.
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "shape/Boundaries.hpp"

namespace pe {

struct Ig2_Box_AngularPolyEllipsoid_ScGeom {
    // As the angular pair's go; branch1 is measured from the box's centre.
    static bool go(const Box& box, const AngularPolyEllipsoid& shape, const Pose& pose,
                   AngularContactWarm* warm, const PolytopeMtdParams& prm, ScGeom& out);
    static bool go(const Box& box, const AngularPolyEllipsoid& shape, const Pose& pose,
                   AngularContactWarm* warm, ScGeom& out) {
        return go(box, shape, pose, warm, PolytopeMtdParams{}, out);
    }
};

} // namespace pe
