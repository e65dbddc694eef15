#pragma once
// The overlap of two poly-ellipsoids along a direction (DESIGN.md, "Contact geometry"):
//     g(n) = h1(n) + h2(-n) - n . (c2 - c1)
// is the support function of the Minkowski difference (body 1) - (body 2) at unit n. Its minimum over
// unit n is the signed distance (> 0 penetration depth, < 0 minus the gap) and its minimiser the
// contact normal from 1 to 2; g(n) < 0 at any n proves separation.
//
// Directions are global; each evaluation turns n into both shape frames (two 3x3 products), which for
// the two to four evaluations of a warm start is cheaper than forming R1^T R2 once and turning the
// results back. g extended to R^3 is positively homogeneous of degree 1: its gradient is the
// difference of the touching points, s1(n) - s2(-n) - d, and its Hessian per particle is
// (D^2 - s s^T)/h (the radii of curvature at the support point, Peters et al. 2009 give D per octant).
// Across a principal plane of either particle g is C1 but its Hessian jumps (the octant changes):
// solvers must watch for that.
// The arithmetic is written out on scalars: on 3-vectors Eigen's two-lane SSE packets spend more
// instructions shuffling than computing, and this is the innermost loop of every PE-PE contact.
#include "shape/PolyEllipsoid.hpp"

#include <cmath>

namespace pe {

// One contact problem: squared semi-axes, both rotations and the centre offset.
struct OverlapProblem {
    const PolyEllipsoid* shape1;
    const PolyEllipsoid* shape2;
    Real A1[6], A2[6]; // squared semi-axes (a+, a-, b+, b-, c+, c-) [length^2]
    Matrix3r R1, R2;   // shape frame -> global
    Vector3r d;        // c2 - c1, global [length]
};

// g and everything its derivatives need, at one direction.
// The support points are s_i = sig_i * is_i, formed only where wanted (supportPoints): the solver uses
// sig and is_i apart, which shortens its chain of dependent operations.
struct OverlapPoint {
    Vector3r n;          // unit direction, global
    Real g;              // overlap along n [length]
    Vector3r u1, u2;     // n in body 1's frame and -n in body 2's (unit)
    Vector3r sig1, sig2; // D^2 u1, D^2 u2 with u unnormalised as evaluated [length^2 * |u|]
    Real is1, is2;       // 1/|D u| for the same u, so that s_i = sig_i is_i [1/(length * |u|)]
    Vector3r D1sq, D2sq; // squared octant semi-axes at the two support points [length^2]
    Real h1, h2;         // support functions [length]
    Real inv1, inv2;     // 1/h1, 1/h2 [1/length]
    int oct1, oct2;      // octants used (PolyEllipsoid::octant numbering)
};

// Support points along u1 and u2, shape frames, from the centres [length].
inline void supportPoints(const OverlapPoint& pt, Vector3r& s1, Vector3r& s2) {
    s1 = pt.sig1 * pt.is1;
    s2 = pt.sig2 * pt.is2;
}

namespace detail {
// Same rule as PolyEllipsoid::octantAxes: > 0 picks the + semi-axis, anything else the - one.
// Indices, not branches: the signs are random from pair to pair and mispredictions cost more
// than the rest of an evaluation.
inline int octantIndex(Real x, Real y, Real z) { return int(!(x > 0)) | (int(!(y > 0)) << 1) | (int(!(z > 0)) << 2); }
inline int octantSquared(const Real* A, Real x, Real y, Real z, Vector3r& Dsq) {
    const int ix = !(x > 0), iy = !(y > 0), iz = !(z > 0);
    Dsq[0] = A[ix];
    Dsq[1] = A[2 + iy];
    Dsq[2] = A[4 + iz];
    return ix | (iy << 1) | (iz << 2);
}
// R^T v
inline void turnBack(const Matrix3r& R, Real x, Real y, Real z, Real* out) {
    out[0] = R(0, 0) * x + R(1, 0) * y + R(2, 0) * z;
    out[1] = R(0, 1) * x + R(1, 1) * y + R(2, 1) * z;
    out[2] = R(0, 2) * x + R(1, 2) * y + R(2, 2) * z;
}
} // namespace detail

// evaluateOverlap in two halves: first |m| g(m/|m|) at direction m != 0 (global), whose sign alone is
// a separation test, from the parts that need no normalisation (h is of degree 1 and s of degree 0);
// then the rest, with pt.n = m/|m|, given |m|^2 = mm.
struct RawOverlap {
    Real v[3], w[3]; // m in body 1's frame, -m in body 2's
    Real q1, q2;     // |m|^2 h1^2, |m|^2 h2^2
    Real hm1, hm2;   // |m| h1, |m| h2
    Real gm;         // |m| g
};

inline void evaluateRaw(const OverlapProblem& p, const Vector3r& m, OverlapPoint& pt, RawOverlap& raw) {
    Real* v = raw.v;
    Real* w = raw.w;
    detail::turnBack(p.R1, m[0], m[1], m[2], v);
    detail::turnBack(p.R2, -m[0], -m[1], -m[2], w);
    pt.oct1 = detail::octantSquared(p.A1, v[0], v[1], v[2], pt.D1sq);
    pt.oct2 = detail::octantSquared(p.A2, w[0], w[1], w[2], pt.D2sq);
    // h = |D u| = sqrt(u^T D^2 u), s = D^2 u / h.
    for (int k = 0; k < 3; ++k) {
        pt.sig1[k] = pt.D1sq[k] * v[k];
        pt.sig2[k] = pt.D2sq[k] * w[k];
    }
    raw.q1 = pt.sig1[0] * v[0] + pt.sig1[1] * v[1] + pt.sig1[2] * v[2];
    raw.q2 = pt.sig2[0] * w[0] + pt.sig2[1] * w[1] + pt.sig2[2] * w[2];
    raw.hm1 = std::sqrt(raw.q1);
    raw.hm2 = std::sqrt(raw.q2);
    raw.gm = raw.hm1 + raw.hm2 - (m[0] * p.d[0] + m[1] * p.d[1] + m[2] * p.d[2]);
}

inline void finishOverlap(const Vector3r& m, Real mm, const RawOverlap& raw, OverlapPoint& pt) {
    // 1/q beside sqrt(q), then 1/sqrt(q) = sqrt(q)/q: one multiplication after the root, not a division.
    const Real imm = 1 / mm, iq1 = 1 / raw.q1, iq2 = 1 / raw.q2;
    const Real len = std::sqrt(mm), inl = len * imm;
    pt.is1 = raw.hm1 * iq1;
    pt.is2 = raw.hm2 * iq2;
    for (int k = 0; k < 3; ++k) {
        pt.u1[k] = raw.v[k] * inl;
        pt.u2[k] = raw.w[k] * inl;
        pt.n[k] = m[k] * inl;
    }
    pt.h1 = raw.hm1 * inl;
    pt.h2 = raw.hm2 * inl;
    pt.inv1 = pt.is1 * len;
    pt.inv2 = pt.is2 * len;
    pt.g = raw.gm * inl;
}

// Fills pt at direction m != 0 (global), pt.n = m/|m|; |m|^2 may be given when known (mm > 0).
inline void evaluateOverlap(const OverlapProblem& p, const Vector3r& m, OverlapPoint& pt, Real mm = -1) {
    if (!(mm > 0)) mm = m.squaredNorm();
    RawOverlap raw;
    evaluateRaw(p, m, pt, raw);
    finishOverlap(m, mm, raw, pt);
}

// Only g at unit n, for rejection tests: no support points.
inline Real overlapValue(const OverlapProblem& p, const Vector3r& n) {
    Real v[3], w[3];
    Vector3r D1, D2;
    detail::turnBack(p.R1, n[0], n[1], n[2], v);
    detail::turnBack(p.R2, n[0], n[1], n[2], w);
    detail::octantSquared(p.A1, v[0], v[1], v[2], D1);
    detail::octantSquared(p.A2, -w[0], -w[1], -w[2], D2);
    return std::sqrt(D1[0] * v[0] * v[0] + D1[1] * v[1] * v[1] + D1[2] * v[2] * v[2]) +
           std::sqrt(D2[0] * w[0] * w[0] + D2[1] * w[1] * w[1] + D2[2] * w[2] * w[2]) - n.dot(p.d);
}

// Riemannian gradient and Hessian of g on the unit sphere in an orthogonal tangent basis (t1, t2) at
// pt.n, which this chooses with |t1|^2 = |t2|^2 = rho (not normalised: the Newton step is the same in
// any basis, and a square root and a division less sit on the solver's critical path):
// gt_k = t_k . (s1 - s2 - d) (global support points) and H_kl = t_k^T (H1 + H2) t_l - g rho delta_kl
// [length], with H_i = (D_i^2 - s_i s_i^T) / h_i in shape frame i (the -g term is the sphere's
// curvature acting on the degree-1 function). In the orthonormal basis t_k/sqrt(rho) the gradient is
// gt/sqrt(rho) and the Hessian H/rho.
struct TangentModel {
    Vector3r t1, t2; // global, orthogonal to n and to each other, both of squared length rho
    Real rho;
    Real a1[3], a2[3]; // t1, t2 in body 1's frame
    Real c1[3], c2[3]; // t1, t2 in body 2's frame
    Real p1, p2, q1, q2; // s1 . a1, s1 . a2, s2 . c1, s2 . c2 (support points along the basis)
    Real gt[2];
    Real H00, H01, H11;
};

inline void tangentModel(const OverlapProblem& p, const OverlapPoint& pt, TangentModel& tm) {
    const Real n0 = pt.n[0], n1 = pt.n[1], n2 = pt.n[2];
    // t1 orthogonal to n, in the coordinate plane n is least normal to; t2 = n x t1.
    Real t[3];
    const Real rxy = n0 * n0 + n1 * n1;
    if (rxy > 0.25) {
        t[0] = -n1, t[1] = n0, t[2] = 0;
        tm.rho = rxy;
    } else {
        t[0] = 0, t[1] = -n2, t[2] = n1;
        tm.rho = n1 * n1 + n2 * n2;
    }
    tm.t1 = Vector3r(t[0], t[1], t[2]);
    tm.t2 = Vector3r(n1 * t[2] - n2 * t[1], n2 * t[0] - n0 * t[2], n0 * t[1] - n1 * t[0]);
    // The basis in each shape frame: a1 = R1^T t1, a2 = R1^T t2 = (R1^T n) x a1 (rotations keep cross
    // products), with R^T n = u1 for body 1 and -u2 for body 2.
    Real* a1 = tm.a1;
    Real* a2 = tm.a2;
    Real* c1 = tm.c1;
    Real* c2 = tm.c2;
    detail::turnBack(p.R1, t[0], t[1], t[2], a1);
    detail::turnBack(p.R2, t[0], t[1], t[2], c1);
    const Vector3r& u = pt.u1;
    const Vector3r& w = pt.u2;
    a2[0] = u[1] * a1[2] - u[2] * a1[1], a2[1] = u[2] * a1[0] - u[0] * a1[2], a2[2] = u[0] * a1[1] - u[1] * a1[0];
    c2[0] = c1[1] * w[2] - c1[2] * w[1], c2[1] = c1[2] * w[0] - c1[0] * w[2], c2[2] = c1[0] * w[1] - c1[1] * w[0];
    const Vector3r &S1 = pt.sig1, &S2 = pt.sig2, &D1 = pt.D1sq, &D2 = pt.D2sq;
    // s . a = (sig . a) is: the dot products wait for no division.
    const Real p1 = (S1[0] * a1[0] + S1[1] * a1[1] + S1[2] * a1[2]) * pt.is1;
    const Real p2 = (S1[0] * a2[0] + S1[1] * a2[1] + S1[2] * a2[2]) * pt.is1;
    const Real q1 = (S2[0] * c1[0] + S2[1] * c1[1] + S2[2] * c1[2]) * pt.is2;
    const Real q2 = (S2[0] * c2[0] + S2[1] * c2[1] + S2[2] * c2[2]) * pt.is2;
    tm.p1 = p1, tm.p2 = p2, tm.q1 = q1, tm.q2 = q2;
    // s2 is body 2's support point along -n, so t . s2(global) = s2 . (R2^T t).
    tm.gt[0] = p1 - q1 - p.d.dot(tm.t1);
    tm.gt[1] = p2 - q2 - p.d.dot(tm.t2);
    const Real i1 = pt.inv1, i2 = pt.inv2;
    const Real gr = pt.g * tm.rho;
    tm.H00 = (D1[0] * a1[0] * a1[0] + D1[1] * a1[1] * a1[1] + D1[2] * a1[2] * a1[2] - p1 * p1) * i1 +
             (D2[0] * c1[0] * c1[0] + D2[1] * c1[1] * c1[1] + D2[2] * c1[2] * c1[2] - q1 * q1) * i2 - gr;
    tm.H11 = (D1[0] * a2[0] * a2[0] + D1[1] * a2[1] * a2[1] + D1[2] * a2[2] * a2[2] - p2 * p2) * i1 +
             (D2[0] * c2[0] * c2[0] + D2[1] * c2[1] * c2[1] + D2[2] * c2[2] * c2[2] - q2 * q2) * i2 - gr;
    tm.H01 = (D1[0] * a1[0] * a2[0] + D1[1] * a1[1] * a2[1] + D1[2] * a1[2] * a2[2] - p1 * p2) * i1 +
             (D2[0] * c1[0] * c2[0] + D2[1] * c1[1] * c2[1] + D2[2] * c1[2] * c2[2] - q1 * q2) * i2;
}

} // namespace pe
