#include "geom/PointDistance.hpp"

#include <algorithm>
#include <cmath>

namespace pe {

namespace {

constexpr int maxIterations = 100;
// Newton steps below this angle [rad] are taken without a line search: there the quadratic model
// is exact to rounding, and a decrease test would only measure rounding noise.
constexpr Real localAngle = 1e-4;
// A full Newton step below this angle [rad] leaves an error of order its square: converged.
constexpr Real tolAngle = 1e-11;
constexpr Real maxStep = 0.5; // [rad], keeps the retraction m + v -> unit meaningful

struct Eval {
    Vector3r D2; // squared semi-axes of m's octant [length^2]
    Vector3r s;  // support point [length]
    Real h;      // support function [length]
    Real phi;    // gap [length]
};

Eval eval(const PolyEllipsoid& shape, const Vector3r& m, const Vector3r& x) {
    const Vector3r D = shape.octantAxes(m);
    const Vector3r Dm = D.cwiseProduct(m);
    Eval e;
    e.D2 = D.cwiseProduct(D);
    e.h = Dm.norm();
    e.s = D.cwiseProduct(Dm) / e.h;
    e.phi = e.h - m.dot(x);
    return e;
}

// Hessian of h at unit m applied to t: (D^2 t - s (s.t)) / h.
Vector3r hessH(const Eval& e, const Vector3r& t) {
    return (e.D2.cwiseProduct(t) - e.s * e.s.dot(t)) / e.h;
}

// Armijo backtracking along the retraction; returns the accepted step length factor.
template <class Retract>
Real lineSearch(const Retract& retract, Real phi0, Real slope, Real stepNorm, Eval& eNew) {
    Real alpha = 1;
    for (int k = 0; k < 60; ++k) {
        eNew = retract(alpha);
        if (eNew.phi <= phi0 + 1e-4 * alpha * slope) return alpha;
        if (alpha * stepNorm < 1e-14) break;
        alpha *= 0.5;
    }
    return 0;
}

// cos and sin of the arc solver's sample angles for the arcs the boundary functors ask for (a
// facet edge's half circle, a box edge's quarter), taken once: the same numbers dir(t) forms.
constexpr int tabulatedSamples = 9; // the arc solver's default
struct ArcSamples {
    Real lo, hi;
    Real c[tabulatedSamples], s[tabulatedSamples];
};
const ArcSamples* arcSamples(Real lo, Real hi, int n) {
    static const auto make = [](Real l, Real h) {
        ArcSamples a{l, h, {}, {}};
        for (int i = 0; i < tabulatedSamples; ++i) {
            const Real t = l + (h - l) * i / (tabulatedSamples - 1);
            a.c[i] = std::cos(t);
            a.s[i] = std::sin(t);
        }
        return a;
    };
    static const ArcSamples half = make(0, M_PI), quarter = make(0, M_PI / 2);
    if (n != tabulatedSamples) return nullptr;
    for (const ArcSamples* a : {&half, &quarter})
        if (a->lo == lo && a->hi == hi) return a;
    return nullptr;
}

} // namespace

Vector3r radialNormal(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& fallback) {
    const Vector3r D = shape.octantAxes(x);
    const Vector3r g = x.cwiseQuotient(D.cwiseProduct(D));
    const Real n = g.norm();
    return n > 0 && std::isfinite(n) ? Vector3r(g / n) : fallback.normalized();
}

SupportGap minimizeSupportGap(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& m0,
                              const Vector3r* constraints, int nc, Real stopBelow) {
    SupportGap r;
    Vector3r m = m0.normalized();
    Eval e = eval(shape, m, x);
    for (int it = 1; it <= maxIterations; ++it) {
        if (e.phi < stopBelow) {
            r.stopped = r.converged = true;
            break;
        }
        r.iterations = it;
        const Vector3r t1 = m.unitOrthogonal(), t2 = m.cross(t1);
        const Vector3r res = e.s - x;
        const Eigen::Vector2d g(t1.dot(res), t2.dot(res));
        const Vector3r H1 = hessH(e, t1), H2 = hessH(e, t2);
        Eigen::Matrix2d H;
        H << t1.dot(H1) - e.phi, t1.dot(H2), t2.dot(H1), t2.dot(H2) - e.phi;
        H(0, 1) = H(1, 0) = 0.5 * (H(0, 1) + H(1, 0));
        // Smallest eigenvalue of the symmetric 2x2.
        const Real mean = 0.5 * (H(0, 0) + H(1, 1));
        const Real rad = std::hypot(0.5 * (H(0, 0) - H(1, 1)), H(0, 1));
        const Real lmin = mean - rad, lmax = mean + rad;
        const bool pd = lmin > 1e-12 * std::abs(lmax);
        Eigen::Vector2d d;
        if (pd) {
            d = -H.ldlt().solve(g);
        } else {
            // Not a local model of a minimum: shift to positive definite; at a stationary
            // non-minimum (g = 0) leave along the direction of negative curvature.
            const Real scale = std::max(std::abs(lmax), shape.maxSemiAxis() + x.norm());
            const Real shift = -lmin + 1e-2 * scale;
            Eigen::Matrix2d Hs = H;
            Hs.diagonal().array() += shift;
            d = -Hs.ldlt().solve(g);
            if (d.norm() < 1e-3) {
                const Eigen::Vector2d ev =
                    std::abs(H(0, 1)) > 0
                        ? Eigen::Vector2d(H(0, 1), lmin - H(0, 0)).normalized()
                        : (H(0, 0) <= H(1, 1) ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
                d = 0.1 * (g.dot(ev) > 0 ? -ev : ev);
            }
        }
        Vector3r v = d[0] * t1 + d[1] * t2;
        Real vn = v.norm();
        if (vn > maxStep) {
            v *= maxStep / vn;
            vn = maxStep;
        }
        // Cone constraints: a step that would cross one ends on it (boundary values are counted
        // by the callers separately).
        Real aMax = 1;
        for (int i = 0; i < nc; ++i) {
            const Real cv = constraints[i].dot(v);
            if (cv < 0) aMax = std::min(aMax, std::max(Real(0), constraints[i].dot(m)) / -cv);
        }
        if (aMax < 1) {
            // Pinned against the boundary: the minimum of the closed cone is on it (counted by
            // the caller as an edge's or a face's value).
            if (aMax * vn < 1e-8) {
                r.onBoundary = true;
                r.converged = true;
                break;
            }
            // The boundary point itself, if lower: the next Newton step from there either leaves the
            // cone again (its minimum is on the boundary: done, at once instead of after halving the
            // distance some twenty times) or turns back inside towards an interior minimum.
            {
                const Vector3r mb = (m + aMax * v).normalized();
                const Eval eb = eval(shape, mb, x);
                if (eb.phi < e.phi) {
                    m = mb;
                    e = eb;
                    continue;
                }
            }
            // Otherwise go half way to the boundary and look again: a Newton step from afar can
            // overshoot an interior minimum that lies near the boundary.
            v *= 0.5 * aMax;
            vn *= 0.5 * aMax;
            const Real slope = res.dot(v);
            Eval eNew;
            auto retract = [&](Real a) { return eval(shape, (m + a * v).normalized(), x); };
            const Real a = slope < 0 ? lineSearch(retract, e.phi, slope, vn, eNew) : 0;
            if (a > 0) {
                m = (m + a * v).normalized();
                e = eNew;
            }
            if (a == 0) {
                r.converged = g.norm() <= 1e-12 * (shape.maxSemiAxis() + x.norm());
                break;
            }
            continue;
        }
        if (pd && vn < localAngle) {
            m = (m + v).normalized();
            e = eval(shape, m, x);
            if (vn < tolAngle) {
                r.converged = true;
                break;
            }
            continue;
        }
        const Real slope = g.dot(Eigen::Vector2d(t1.dot(v), t2.dot(v)));
        Eval eNew;
        auto retract = [&](Real a) { return eval(shape, (m + a * v).normalized(), x); };
        const Real a = lineSearch(retract, e.phi, slope, vn, eNew);
        if (a == 0) {
            // No decrease possible along a descent direction: stationary to rounding.
            r.converged = g.norm() <= 1e-12 * (shape.maxSemiAxis() + x.norm());
            break;
        }
        m = (m + a * v).normalized();
        e = eNew;
    }
    r.m = m;
    r.phi = e.phi;
    return r;
}

SupportGap minimizeSupportGapOnArc(const PolyEllipsoid& shape, const Vector3r& x, const Vector3r& u,
                                   const Vector3r& w, Real lo, Real hi, int samples, Real stopBelow) {
    SupportGap r;
    auto dir = [&](Real t) { return Vector3r(std::cos(t) * u + std::sin(t) * w); };
    const ArcSamples* tab = arcSamples(lo, hi, samples);
    // th and its cosine and sine, kept together: each angle's are taken once.
    Real th = lo, cth = tab ? tab->c[0] : std::cos(lo), sth = tab ? tab->s[0] : std::sin(lo);
    const auto moveTo = [&](Real t) {
        th = t;
        cth = std::cos(t);
        sth = std::sin(t);
    };
    Eval e = eval(shape, Vector3r(cth * u + sth * w), x);
    for (int i = 1; i < samples && !(e.phi < stopBelow); ++i) {
        const Real t = lo + (hi - lo) * i / (samples - 1);
        const Real ct = tab ? tab->c[i] : std::cos(t), st = tab ? tab->s[i] : std::sin(t);
        const Eval ei = eval(shape, Vector3r(ct * u + st * w), x);
        if (ei.phi < e.phi) {
            e = ei;
            th = t, cth = ct, sth = st;
        }
    }
    for (int it = 1; it <= maxIterations; ++it) {
        if (e.phi < stopBelow) {
            r.stopped = r.converged = true;
            break;
        }
        r.iterations = it;
        const Vector3r mt = -sth * u + cth * w;
        const Real g = mt.dot(e.s - x);
        const Real H = mt.dot(hessH(e, mt)) - e.phi;
        const bool pd = H > 0;
        Real d = pd ? -g / H : (g > 0 ? -maxStep : maxStep);
        d = std::clamp(d, -maxStep, maxStep);
        d = std::clamp(th + d, lo, hi) - th;
        const Real dn = std::abs(d);
        if (dn == 0) {
            // At a bound with the descent pointing out of the arc: a constrained minimum.
            r.converged = true;
            break;
        }
        if (pd && dn < localAngle) {
            moveTo(th + d);
            e = eval(shape, Vector3r(cth * u + sth * w), x);
            if (dn < tolAngle) {
                r.converged = true;
                break;
            }
            continue;
        }
        Eval eNew;
        auto retract = [&](Real a) { return eval(shape, dir(th + a * d), x); };
        const Real a = lineSearch(retract, e.phi, g * d, dn, eNew);
        if (a == 0) {
            r.converged = std::abs(g) <= 1e-12 * (shape.maxSemiAxis() + x.norm());
            break;
        }
        moveTo(th + a * d);
        e = eNew;
    }
    r.theta = th;
    r.m = cth * u + sth * w;
    r.phi = e.phi;
    return r;
}

} // namespace pe
