#pragma once
// The overlap of two poly-ellipsoids along a direction (DESIGN.md, "Contact geometry"):
//     g(n) = h1(n) + h2(-n) - n . (c2 - c1)
// is the support function of the Minkowski difference (body 1) - (body 2) at unit n. Its minimum over
// unit n is the signed distance (> 0 penetration depth, < 0 minus the gap) and its minimiser the
// contact normal from 1 to 2; g(n) < 0 at any n proves separation.
//
// Everything is in body 1's shape frame, so only body 2's direction needs rotating per evaluation.
// g extended to R^3 is positively homogeneous of degree 1: its gradient is the difference of the
// touching points, s1(n) - s2(-n) - d, and its Hessian per particle is (D^2 - s s^T)/h (the radii of
// curvature at the support point, Peters et al. 2009 give D per octant). Across a principal plane of
// either particle g is C1 but its Hessian jumps (the octant changes): solvers must watch for that.
#include "shape/PolyEllipsoid.hpp"

#include <cmath>

namespace pe {

// One contact problem: both shapes, body 2's frame turned into body 1's, and the centre offset.
struct OverlapProblem {
    const PolyEllipsoid* shape1;
    const PolyEllipsoid* shape2;
    Matrix3r R; // body-2 shape frame -> body-1 shape frame
    Vector3r d; // c2 - c1 in body 1's frame [length]
};

// g and everything its derivatives need, at one direction.
struct OverlapPoint {
    Vector3r n;          // unit direction, body 1's frame
    Real g;              // overlap along n [length]
    Vector3r s1;         // support point of body 1 along n, from c1, body 1's frame [length]
    Vector3r s2;         // support point of body 2 along -n, from c2, body 1's frame [length]
    Vector3r s2local;    // the same in body 2's frame [length]
    Vector3r D1sq, D2sq; // squared octant semi-axes at the two support points [length^2]
    Real h1, h2;         // support functions [length]
    Real inv1, inv2;     // 1/h1, 1/h2 [1/length]
    int oct1, oct2;      // octants used (PolyEllipsoid::octant numbering)

    // grad g = s1 - s2 - d: the vector from body 2's touching point to body 1's.
    Vector3r gradient(const OverlapProblem& p) const { return s1 - s2 - p.d; }
};

namespace detail {
inline void octantSquared(const std::array<Real, 6>& a, const Vector3r& u, Vector3r& Dsq, int& oct) {
    // Same rule as PolyEllipsoid::octantAxes: > 0 picks the + semi-axis, anything else the - one.
    // Indices, not branches: the signs are random from pair to pair and mispredictions cost more
    // than the rest of an evaluation.
    const int ix = !(u[0] > 0), iy = !(u[1] > 0), iz = !(u[2] > 0);
    const Real x = a[ix], y = a[2 + iy], z = a[4 + iz];
    Dsq = Vector3r(x * x, y * y, z * z);
    oct = ix | (iy << 1) | (iz << 2);
}
} // namespace detail

// Fills pt at unit direction n (body 1's frame).
inline void evaluateOverlap(const OverlapProblem& p, const Vector3r& n, OverlapPoint& pt) {
    pt.n = n;
    detail::octantSquared(p.shape1->semiAxes(), n, pt.D1sq, pt.oct1);
    // h = |D n| = sqrt(n^T D^2 n), s = D^2 n / h.
    pt.h1 = std::sqrt(pt.D1sq.dot(n.cwiseProduct(n)));
    pt.inv1 = 1 / pt.h1;
    pt.s1 = pt.D1sq.cwiseProduct(n) * pt.inv1;
    const Vector3r u2 = -(p.R.transpose() * n);
    detail::octantSquared(p.shape2->semiAxes(), u2, pt.D2sq, pt.oct2);
    pt.h2 = std::sqrt(pt.D2sq.dot(u2.cwiseProduct(u2)));
    pt.inv2 = 1 / pt.h2;
    pt.s2local = pt.D2sq.cwiseProduct(u2) * pt.inv2;
    pt.s2 = p.R * pt.s2local;
    pt.g = pt.h1 + pt.h2 - n.dot(p.d);
}

// Only g at n, for rejection tests: no support points.
inline Real overlapValue(const OverlapProblem& p, const Vector3r& n) {
    Vector3r D1sq, D2sq;
    int o1, o2;
    detail::octantSquared(p.shape1->semiAxes(), n, D1sq, o1);
    const Vector3r u2 = -(p.R.transpose() * n);
    detail::octantSquared(p.shape2->semiAxes(), u2, D2sq, o2);
    return std::sqrt(D1sq.dot(n.cwiseProduct(n))) + std::sqrt(D2sq.dot(u2.cwiseProduct(u2))) - n.dot(p.d);
}

// Riemannian Hessian of g on the unit sphere in the tangent basis (t1, t2) at pt.n [length]:
// t_k^T (H1 + H2) t_l - g delta_kl, with H_i = (D_i^2 - s_i s_i^T) / h_i rotated into body 1's frame
// (the -g term is the sphere's curvature acting on the degree-1 function).
inline Eigen::Matrix2d overlapHessian(const OverlapProblem& p, const OverlapPoint& pt, const Vector3r& t1,
                                      const Vector3r& t2) {
    const Vector3r b1 = p.R.transpose() * t1, b2 = p.R.transpose() * t2;
    const Real a1 = pt.s1.dot(t1), a2 = pt.s1.dot(t2);
    const Real e1 = pt.s2.dot(t1), e2 = pt.s2.dot(t2);
    const Real i1 = pt.inv1, i2 = pt.inv2;
    Eigen::Matrix2d H;
    H(0, 0) = (pt.D1sq.dot(t1.cwiseProduct(t1)) - a1 * a1) * i1 + (pt.D2sq.dot(b1.cwiseProduct(b1)) - e1 * e1) * i2 - pt.g;
    H(1, 1) = (pt.D1sq.dot(t2.cwiseProduct(t2)) - a2 * a2) * i1 + (pt.D2sq.dot(b2.cwiseProduct(b2)) - e2 * e2) * i2 - pt.g;
    H(0, 1) = H(1, 0) = (pt.D1sq.dot(t1.cwiseProduct(t2)) - a1 * a2) * i1 + (pt.D2sq.dot(b1.cwiseProduct(b2)) - e1 * e2) * i2;
    return H;
}

// A right-handed orthonormal tangent basis at unit n, continuous in n except where it switches axis.
inline void tangentBasis(const Vector3r& n, Vector3r& t1, Vector3r& t2) {
    t1 = n.unitOrthogonal();
    t2 = n.cross(t1);
}

} // namespace pe
