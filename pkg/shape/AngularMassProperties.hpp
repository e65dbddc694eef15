#pragma once
// Exact mass properties and surface area of an AngularPolyEllipsoid (the polyhedron itself, not the
// smooth particle it is inscribed in), unit density.
//
// Divergence theorem over the triangles: each outward face (a, b, c) and the origin span a signed
// tetrahedron of volume V = a.(b x c)/6, first moment V (a + b + c)/4 and second moment
// V/20 (a a^T + b b^T + c c^T + (a + b + c)(a + b + c)^T); their sums are the polyhedron's, exactly
// (the origin need not be inside). The polyhedron is inscribed in the smooth PolyEllipsoid, so its
// volume approaches massProperties(PolyEllipsoid) from below, with an error O(h^2) in the edge length
// h, that is, about 4 times smaller per level (tested).
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/MassProperties.hpp"

namespace pe {

MassProperties massProperties(const AngularPolyEllipsoid& shape);

// Sum of the face areas [length^2].
Real surfaceArea(const AngularPolyEllipsoid& shape);

} // namespace pe
