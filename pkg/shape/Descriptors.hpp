#pragma once
// Shape descriptors of geotechnical practice: surface area, sphericity, aspect ratios.
#include "shape/PolyEllipsoid.hpp"

namespace pe {

// Surface area [length^2]. Each octant is one eighth of the whole ellipsoid with its semi-axes
// (reflection symmetry), and an ellipsoid's area is 4 pi R_G(b^2c^2, c^2a^2, a^2b^2) with Carlson's
// symmetric integral R_G, evaluated to machine precision (Boost.Math).
Real surfaceArea(const PolyEllipsoid& shape);

// Wadell's sphericity: area of the sphere of equal volume over the particle's area (paper's
// Discussion); 1 for a sphere, < 1 otherwise [dimensionless].
Real sphericity(const PolyEllipsoid& shape);

// Of the three extents L_x = a+ + a-, L_y, L_z: (longest / shortest, intermediate / longest)
// [dimensionless].
Eigen::Vector2d aspectRatios(const PolyEllipsoid& shape);

// Radius of the sphere of equal volume [length].
Real equivalentRadius(const PolyEllipsoid& shape);

} // namespace pe
