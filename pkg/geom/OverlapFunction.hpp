#pragma once
// The overlap of two poly-ellipsoids along a direction (DESIGN.md, "Contact geometry"):
//     g(n) = h1(n) + h2(-n) - n . (c2 - c1)
// is the support function of the Minkowski difference (body 1) - (body 2) at unit n. Its minimum over
// unit n is the signed distance (> 0 penetration depth, < 0 minus the gap) and its minimiser the
// contact normal from 1 to 2; g(n) < 0 at any n proves separation.
//
// Directions are global; each evaluation turns n into both shape frames, which for the two to four
// evaluations of a warm start is cheaper than forming R1^T R2 once and turning the results back.
// g extended to R^3 is positively homogeneous of degree 1: its gradient is the difference of the
// touching points, s1(n) - s2(-n) - d, and its Hessian per particle is (D^2 - s s^T)/h (the radii of
// curvature at the support point, Peters et al. 2009 give D per octant). Across a principal plane of
// either particle g is C1 but its Hessian jumps (the octant changes): solvers must watch for that.
//
// Layout: the two particles do the same arithmetic, so they share it as the two lanes of a pair of
// doubles (lane 0 body 1, lane 1 body 2; GCC/Clang vector extensions, SSE2 on x86-64, plain code
// elsewhere): one instruction per operation for both. Body 2's lane carries -R2 in place of R2, so
// that a lane's "frame direction" is u1 = R1^T n and u2 = -R2^T n alike (the directions whose support
// points touch). This is the innermost loop of every PE-PE contact; Eigen's 3-vectors here cost more
// instructions in shuffles than in arithmetic.
#include "shape/PolyEllipsoid.hpp"

#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pe {

namespace lanes {
typedef double D2 __attribute__((vector_size(16)));
typedef long long M2 __attribute__((vector_size(16)));
inline D2 splat(Real x) {
    return D2{x, x};
}
inline D2 sqrt(D2 x) {
#if defined(__SSE2__)
    return (D2)_mm_sqrt_pd((__m128d)x);
#else
    return D2{std::sqrt(x[0]), std::sqrt(x[1])};
#endif
}
inline D2 select(M2 mask, D2 a, D2 b) {
    return (D2)((mask & (M2)a) | (~mask & (M2)b));
}
inline Real sum(D2 x) {
    return x[0] + x[1];
}
// (sum(a), sum(b)) in one addition.
inline D2 sums(D2 a, D2 b) {
#if defined(__SSE2__)
    return (D2)_mm_add_pd(_mm_unpacklo_pd((__m128d)a, (__m128d)b), _mm_unpackhi_pd((__m128d)a, (__m128d)b));
#else
    return D2{a[0] + a[1], b[0] + b[1]};
#endif
}
} // namespace lanes

// One contact problem: semi-axes, both rotations and the centre offset.
struct OverlapProblem {
    const PolyEllipsoid* shape1;
    const PolyEllipsoid* shape2;
    lanes::D2 Ap[3], Am[3]; // squared + and - semi-axes along x, y, z, (body 1, body 2) [length^2]
    lanes::D2 RR[3][3];     // (R1(j, i), -R2(j, i)) at [j][i]; R shape frame -> global
    Vector3r d;             // c2 - c1, global [length]

    // From both orientations (unit quaternions, shape frame -> global): Eigen's toRotationMatrix
    // formula, for both bodies at once.
    void set(const PolyEllipsoid& s1, const PolyEllipsoid& s2, const Eigen::Quaterniond& q1,
             const Eigen::Quaterniond& q2, const Vector3r& offset) {
        using lanes::D2;
        shape1 = &s1;
        shape2 = &s2;
        const auto &a = s1.semiAxes(), &b = s2.semiAxes();
        for (int i = 0; i < 3; ++i) {
            const D2 p{a[2 * i], b[2 * i]}, m{a[2 * i + 1], b[2 * i + 1]};
            Ap[i] = p * p;
            Am[i] = m * m;
        }
        const D2 w{q1.w(), q2.w()}, x{q1.x(), q2.x()}, y{q1.y(), q2.y()}, z{q1.z(), q2.z()};
        // Body 2's minus sign rides on the doubled components (every product below has exactly one),
        // and on the 1 of the diagonal: the same values, bit for bit, with no multiplication after.
        const D2 two{2, -2}, sgn{1, -1};
        const D2 tx = two * x, ty = two * y, tz = two * z;
        const D2 twx = tx * w, twy = ty * w, twz = tz * w;
        const D2 txx = tx * x, txy = ty * x, txz = tz * x;
        const D2 tyy = ty * y, tyz = tz * y, tzz = tz * z;
        RR[0][0] = sgn - (tyy + tzz);
        RR[0][1] = txy - twz;
        RR[0][2] = txz + twy;
        RR[1][0] = txy + twz;
        RR[1][1] = sgn - (txx + tzz);
        RR[1][2] = tyz - twx;
        RR[2][0] = txz - twy;
        RR[2][1] = tyz + twx;
        RR[2][2] = sgn - (txx + tyy);
        d = offset;
    }
    // Column i of R1 (lane 0) or of R2 (lane 1): shape axis i in global coordinates.
    Vector3r axis(int lane, int i) const {
        const Real s = lane ? -1 : 1;
        return Vector3r(s * RR[0][i][lane], s * RR[1][i][lane], s * RR[2][i][lane]);
    }
};

// g and everything its derivatives need, at one direction. The support points are s = sig * is,
// formed only where wanted (supportPoints): the solver uses sig and is apart, which shortens its
// chain of dependent operations.
struct OverlapPoint {
    Vector3r n;       // unit direction, global
    Real g;           // overlap along n [length]
    lanes::D2 u[3];   // (u1, u2): n in body 1's frame, -n in body 2's (unit)
    lanes::D2 sig[3]; // D^2 u with u unnormalised as evaluated [length^2 * |u|]
    lanes::D2 is;     // 1/|D u| for the same u [1/(length * |u|)]
    lanes::D2 is2;    // is^2 (to rounding), formed beside is rather than from it
    lanes::D2 D[3];   // squared octant semi-axes at the support points [length^2]
    lanes::D2 h;      // support functions (h1, h2) [length]
    lanes::D2 inv;    // 1/h [1/length]
    int octs;         // both octants used, as detail::octantKey (equal keys: the same octants)
};

// R1 s1 + R2 s2 for support points s1 of body 1 and s2 of body 2 in their shape frames [length].
inline Vector3r turnedSum(const OverlapProblem& p, const Vector3r& s1, const Vector3r& s2) {
    Vector3r r;
    for (int j = 0; j < 3; ++j) {
        lanes::D2 acc = lanes::splat(0);
        for (int i = 0; i < 3; ++i)
            acc += p.RR[j][i] * lanes::D2{s1[i], -s2[i]};
        r[j] = lanes::sum(acc);
    }
    return r;
}

// The same from the lanes' support points s = (s1, s2) as they are formed (no repacking): body 2's
// lane of RR carries -R2, so R1 s1 + R2 s2 is the difference of the lanes.
inline Vector3r turnedSum(const OverlapProblem& p, const lanes::D2* s) {
    Vector3r r;
    for (int j = 0; j < 3; ++j) {
        const lanes::D2 acc = p.RR[j][0] * s[0] + p.RR[j][1] * s[1] + p.RR[j][2] * s[2];
        r[j] = acc[0] - acc[1];
    }
    return r;
}

// Support points along u1 and u2, shape frames, from the centres [length].
inline void supportPoints(const OverlapPoint& pt, Vector3r& s1, Vector3r& s2) {
    for (int k = 0; k < 3; ++k) {
        const lanes::D2 s = pt.sig[k] * pt.is;
        s1[k] = s[0];
        s2[k] = s[1];
    }
}

namespace detail {
// R^T m for both lanes (body 2's with -R2).
inline void turnBack(const lanes::D2 (&RR)[3][3], Real x, Real y, Real z, lanes::D2* out) {
    const lanes::D2 X = lanes::splat(x), Y = lanes::splat(y), Z = lanes::splat(z);
    for (int i = 0; i < 3; ++i)
        out[i] = RR[0][i] * X + RR[1][i] * Y + RR[2][i] * Z;
}
// Which components of both lanes are > 0, as one integer: compared, not decoded.
inline int octantKey(lanes::M2 m0, lanes::M2 m1, lanes::M2 m2) {
#if defined(__SSE2__)
    return _mm_movemask_pd((__m128d)m0) | (_mm_movemask_pd((__m128d)m1) << 2) |
           (_mm_movemask_pd((__m128d)m2) << 4);
#else
    return int(m0[0] & 1) | int(m0[1] & 2) | int(m1[0] & 4) | int(m1[1] & 8) | int(m2[0] & 16) |
           int(m2[1] & 32);
#endif
}
inline int octantKey(const lanes::D2* v) {
    const lanes::D2 zero = lanes::splat(0);
    return octantKey(v[0] > zero, v[1] > zero, v[2] > zero);
}
// The octant-key bits of the axes whose + and - semi-axes differ: only a flip of one of those
// changes the octant's semi-axes (none of an ellipsoid's does). Formed where keys differ, which is
// rare, rather than with every problem.
inline int asymmetricAxes(const OverlapProblem& p) {
    return octantKey(p.Ap[0] != p.Am[0], p.Ap[1] != p.Am[1], p.Ap[2] != p.Am[2]);
}
// Whether two octant keys select the same semi-axes.
inline bool sameOctantAxes(const OverlapProblem& p, int key1, int key2) {
    const int flip = key1 ^ key2;
    return flip == 0 || (flip & asymmetricAxes(p)) == 0;
}
// Whether a step that lands at directions nu (both lanes' frame directions, scaled by w > 0) from a
// point with octant key `from` lands past a principal plane whose semi-axes differ by more than the
// model allows. Past such a plane (axis k, lane l) by delta = |nu_kl|/w, the model's support point,
// and with it g's gradient, is off by e = dD delta/h (dD the difference of the squared semi-axes, h
// the lane's support function), and the landing direction by e/lMin (lMin the Hessian's least
// eigenvalue). Allowed: e <= tol (the contact point's share of the tolerance) and e/lMin <= tol/hSum
// (the normal's, |x|^2 at the step bound), with lMin >= lMinNum/lMinDen.
inline bool landsPastPlane(const OverlapProblem& p, const lanes::D2* nu, int key, int from, Real w,
                           lanes::D2 h, Real tol, Real hSum, Real lMinNum, Real lMinDen) {
    const int flip = (key ^ from) & asymmetricAxes(p);
    if (!flip) return false;
    const Real allowed = tol * std::min<Real>(1, lMinNum / (lMinDen * hSum)); // e's bound [length]
    for (int b = 0; b < 6; ++b) {
        if (!(flip >> b & 1)) continue;
        const int k = b >> 1, l = b & 1;
        const Real dD = std::abs(p.Ap[k][l] - p.Am[k][l]);
        if (!(std::abs(nu[k][l]) * dD <= allowed * h[l] * w)) return true;
    }
    return false;
}
// Same rule as PolyEllipsoid::octantAxes: > 0 picks the + semi-axis, anything else the - one. Masks,
// not branches: the signs are random from pair to pair and mispredictions cost more than the rest of
// an evaluation.
inline int octants(const OverlapProblem& p, const lanes::D2* v, lanes::D2* D) {
    const lanes::D2 zero = lanes::splat(0);
    const lanes::M2 m0 = v[0] > zero, m1 = v[1] > zero, m2 = v[2] > zero;
    D[0] = lanes::select(m0, p.Ap[0], p.Am[0]);
    D[1] = lanes::select(m1, p.Ap[1], p.Am[1]);
    D[2] = lanes::select(m2, p.Ap[2], p.Am[2]);
    return octantKey(m0, m1, m2);
}
} // namespace detail

// evaluateOverlap in two halves: first |m| g(m/|m|) at direction m != 0 (global), whose sign alone is
// a separation test, from the parts that need no normalisation (h is of degree 1 and s of degree 0);
// then the rest, with pt.n = m/|m|, given |m|^2 = mm.
struct RawOverlap {
    lanes::D2 v[3]; // (R1^T m, -R2^T m)
    lanes::D2 q;    // |m|^2 h^2
    lanes::D2 hm;   // |m| h
    Real gm;        // |m| g
};

// The second half of evaluateRaw, once raw.v holds m in the lanes' frames.
inline void evaluateRawTurned(const OverlapProblem& p, const Vector3r& m, OverlapPoint& pt, RawOverlap& raw) {
    pt.octs = detail::octants(p, raw.v, pt.D);
    // h = |D u| = sqrt(u^T D^2 u), s = D^2 u / h.
    // q from D v^2 rather than sig . v: v^2 is formed while the octants are chosen, a multiplication
    // less before the root.
    for (int k = 0; k < 3; ++k)
        pt.sig[k] = pt.D[k] * raw.v[k];
    raw.q =
        pt.D[0] * (raw.v[0] * raw.v[0]) + pt.D[1] * (raw.v[1] * raw.v[1]) + pt.D[2] * (raw.v[2] * raw.v[2]);
    raw.hm = lanes::sqrt(raw.q);
    raw.gm = lanes::sum(raw.hm) - (m[0] * p.d[0] + m[1] * p.d[1] + m[2] * p.d[2]);
}

inline void evaluateRaw(const OverlapProblem& p, const Vector3r& m, OverlapPoint& pt, RawOverlap& raw) {
    detail::turnBack(p.RR, m[0], m[1], m[2], raw.v);
    evaluateRawTurned(p, m, pt, raw);
}

inline void finishOverlap(const Vector3r& m, Real mm, const RawOverlap& raw, OverlapPoint& pt) {
    // 1/q beside sqrt(q), then 1/sqrt(q) = sqrt(q)/q: one multiplication after the root, not a division.
    const lanes::D2 iq = lanes::splat(1) / raw.q;
    const Real len = std::sqrt(mm), inl = len * (1 / mm);
    pt.is = raw.hm * iq;
    pt.is2 = iq;
    const lanes::D2 L = lanes::splat(inl);
    for (int k = 0; k < 3; ++k) {
        pt.u[k] = raw.v[k] * L;
        pt.n[k] = m[k] * inl;
    }
    pt.h = raw.hm * L;
    pt.inv = pt.is * lanes::splat(len);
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
    OverlapPoint pt;
    RawOverlap raw;
    evaluateRaw(p, n, pt, raw);
    return raw.gm;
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
    lanes::D2 a1[3], a2[3];  // t1, t2 in the lanes' frames: (R1^T t, -R2^T t)
    lanes::D2 p1, p2;        // s . a1, s . a2 per lane (support points along the basis) [length^2]
    lanes::D2 K00, K01, K11; // a_k^T H_i a_l per lane: each body's share of H, before the -g term [length]
    Real gt[2];
    Real H00, H01, H11;
};

inline void tangentModel(const OverlapProblem& p, const OverlapPoint& pt, TangentModel& tm) {
    using lanes::D2;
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
    // In the lanes' frames: a1 = R^T t1, and a2 = R^T t2 = (R^T n) x a1 since rotations keep cross
    // products; body 2's lane holds -R2^T t, so there a2 = -(u2 x a1) (u2 = -R2^T n).
    D2* a1 = tm.a1;
    D2* a2 = tm.a2;
    // R^T t with one component of t zero: two columns of the product.
    const int j0 = t[2] == 0 ? 0 : 1;
    const D2 T0 = lanes::splat(t[j0]), T1 = lanes::splat(t[j0 + 1]);
    for (int i = 0; i < 3; ++i)
        a1[i] = p.RR[j0][i] * T0 + p.RR[j0 + 1][i] * T1;
    const D2* u = pt.u;
    const D2 sgn{1, -1};
    a2[0] = (u[1] * a1[2] - u[2] * a1[1]) * sgn;
    a2[1] = (u[2] * a1[0] - u[0] * a1[2]) * sgn;
    a2[2] = (u[0] * a1[1] - u[1] * a1[0]) * sgn;
    const D2* S = pt.sig;
    const D2* D = pt.D;
    // s . a = (sig . a) is: the dot products wait for no division, and their products for no root
    // ((sig . a)(sig . b) is^2, is^2 = 1/q).
    const D2 Sa1 = S[0] * a1[0] + S[1] * a1[1] + S[2] * a1[2];
    const D2 Sa2 = S[0] * a2[0] + S[1] * a2[1] + S[2] * a2[2];
    const D2 P1 = Sa1 * pt.is;
    const D2 P2 = Sa2 * pt.is;
    tm.p1 = P1;
    tm.p2 = P2;
    // t . (s1 - s2) globally: body 2's lane already carries the minus sign.
    const D2 G = lanes::sums(P1, P2) - D2{p.d.dot(tm.t1), p.d.dot(tm.t2)};
    tm.gt[0] = G[0];
    tm.gt[1] = G[1];
    const D2 K00 =
        (D[0] * a1[0] * a1[0] + D[1] * a1[1] * a1[1] + D[2] * a1[2] * a1[2] - Sa1 * Sa1 * pt.is2) * pt.inv;
    const D2 K11 =
        (D[0] * a2[0] * a2[0] + D[1] * a2[1] * a2[1] + D[2] * a2[2] * a2[2] - Sa2 * Sa2 * pt.is2) * pt.inv;
    const D2 K01 =
        (D[0] * a1[0] * a2[0] + D[1] * a1[1] * a2[1] + D[2] * a1[2] * a2[2] - Sa1 * Sa2 * pt.is2) * pt.inv;
    tm.K00 = K00;
    tm.K01 = K01;
    tm.K11 = K11;
    const D2 Hd = lanes::sums(K00, K11) - lanes::splat(pt.g * tm.rho);
    tm.H00 = Hd[0];
    tm.H11 = Hd[1];
    tm.H01 = lanes::sum(K01);
}

} // namespace pe
