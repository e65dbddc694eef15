#pragma once
// The simplex of GJK on the Minkowski difference A - B of two convex polytopes, and its closest
// point to the origin (Johnson's subalgorithm done as Voronoi-region tests, Ericson, Real-Time
// Collision Detection, 2005, sections 5.1.2-5.1.6; van den Bergen, Collision Detection in Interactive
// 3D Environments, 2004, section 4.3).
//
// Failure modes: a degenerate triangle (collinear points) or a flat tetrahedron has no interior
// region; they are handled by testing their edges or faces instead, so the closest point is still
// found, but a flat tetrahedron can never report the origin inside (the caller then blows the
// simplex up, ConvexPolytopeMtd.cpp).
#include "base/Types.hpp"

#include <Eigen/Geometry> // cross products

namespace pe {

// One point of A - B with the world vertices that made it and their indices in their polytopes.
struct CsoVertex {
    Vector3r w; // a - b [length]
    Vector3r a, b;
    int ia, ib;
};

struct GjkSimplex {
    int n = 0; // 1..4 points in use
    CsoVertex v[4];
    Real lambda[4]; // barycentric weights of the closest point (sum 1), valid after closestToOrigin
};

// Reduces s to the smallest sub-simplex whose hull holds its closest point to the origin, sets the
// weights, and returns that point (the zero vector, with s.n == 4, when the origin is inside).
Vector3r closestToOrigin(GjkSimplex& s);

} // namespace pe
