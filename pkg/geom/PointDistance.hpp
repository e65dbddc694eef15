#pragma once
// Support-gap minimisers: the building block of every boundary contact with a poly-ellipsoid.
//
// For a point x given in the particle's shape frame (relative to its geometric centre), the
// support gap along a unit direction m is
//     phi(m) = h(m) - m . x,        h(m) = |D m| (PolyEllipsoid::supportFunction),
// the distance from x to the particle's tangent plane of outward normal m (negative when x lies
// beyond it). Its minimum over unit m is the signed depth of x inside the particle: -distance when x
// is outside, the distance to the surface when inside; the minimiser is the outward normal at the
// surface point nearest to x, which is the support point s(m).
// Restricting m to a great circle (m orthogonal to an edge direction) gives the same for a line.
//
// Method: Newton on the sphere (or circle) with the exact Hessian of h, (D^2 - s s^T)/h, an
// Armijo backtracking line search, and a shift of the Hessian where it is not positive definite.
// Failure modes: where x is outside the particle the minimum is unique on the set phi < 0 and
// the start returned by radialNormal lies in that set (so the solver finds it); where x is inside
// and deep, phi can have several local minima and the one found depends on the start. The result
// says whether the tolerance was reached; it is never silently accepted.
#include "shape/PolyEllipsoid.hpp"

#include <cmath>

namespace pe {

struct SupportGap {
    Vector3r m = Vector3r::UnitX(); // unit minimiser, shape frame
    Real phi = 0;                   // h(m) - m.x at m [length]
    Real theta = 0;                 // angle of m on the arc (arc solver only) [rad]
    bool onBoundary = false;        // cone solver: stopped on the cone's boundary
    int iterations = 0;
    bool converged = false;
    bool stopped = false; // ended at the first point with phi < stopBelow (that point)
};

// Outward unit normal at the surface point on the ray from the centre through x (the gradient of F
// at x, whose direction does not depend on the distance along the ray); fallback when x = 0. A
// start for minimizeSupportGap with phi < 0 whenever x is outside the particle.
Vector3r radialNormal(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& fallback);

// Minimise phi over all unit m, starting from unit m0. With constraints (nc planes c_i, shape
// frame) the search stays in the cone c_i.m >= 0 (m0 must be in it): a step that would leave it
// stops on its boundary with onBoundary set, since the callers count boundary values separately
// (an edge's or a face's). Descent that stays inside never passes through another basin.
// Both solvers end at once, with that point, where one they evaluate has phi < stopBelow (a caller
// that only needs to know whether the minimum is below a value).
SupportGap minimizeSupportGap(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& m0,
                              const Vector3r* constraints = nullptr, int nc = 0, Real stopBelow = -INFINITY);

// Minimise phi over m = cos(theta) u + sin(theta) w (u, w orthonormal, shape frame) for theta in
// the arc [lo, hi] (hi - lo <= pi): bounded Newton from the least of `samples` evenly spaced
// points of the arc. On an arc phi can have several local minima once x is inside the particle's
// projection; sampling first makes the one found the arc's least in all but narrow basins.
SupportGap minimizeSupportGapOnArc(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& u,
                                   const Vector3r& w, Real lo, Real hi, int samples = 9,
                                   Real stopBelow = -INFINITY);

} // namespace pe
