#pragma once
// Poly-ellipsoid against a YADE Box (body 1 = box, body 2 = particle, as Ig2_Box_Sphere_ScGeom).
//
// The overlap along n, g(n) = h_box(n) + h_pe(-n) - n.(c_pe - c_box), h_box(n) = sum_i e_i |n.a_i|,
// is minimised over unit n. h_box is not smooth, but on the normal cone of each box feature it is
// linear, n.p for any point p of the feature, so the global minimum is the least of
//   - the 6 face normals: closed form, exact (the common case of a particle on a wall);
//   - for each of the 12 edges, the minimum over the quarter circle of normals orthogonal to it
//     (support gap of a line, geom/PointDistance.hpp: bounded Newton from the least of 9 samples);
//   - for each of the 8 corners, the minimum over the corner's normal octant (support gap of the
//     corner point: Newton kept inside the octant, from the least of a grid of 15 starts).
// Edges and corners whose cone cannot beat the best face are skipped, by the lower bound
// g(n) >= n.(p - q) valid for any point q of the particle (q = the best face's deepest point, and
// the support point along the cone's central normal; the larger bound counts).
// Failure mode: an edge or corner buried deep in the particle (deeper than about its local radius
// of curvature) can make the gap multi-modal on its cone and a narrow basin may be missed; the
// random tests (depth up to the particle's size) found none; shallow contacts are exact to rounding.
// Conventions as YADE's Ig2_Box_Sphere_ScGeom: normal from the box to the particle, depth the
// minimal separating translation (for a sphere centre inside the box: the nearest face plus the
// radius), contactPoint in the middle of the overlap along the normal.
#include "geom/ScGeom.hpp"
#include "shape/Boundaries.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct Ig2_Box_PolyEllipsoid_ScGeom {
    // True when depth >= 0. geom is filled whenever the solver ran; when the particle's bounding
    // sphere misses the box it returns false at once with only penetrationDepth set, to a negative
    // upper bound.
    static bool go(const Box& box, const PolyEllipsoid& shape, const Pose& pose, ScGeom& geom);
};

} // namespace pe
