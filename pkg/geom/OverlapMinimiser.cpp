#include "geom/OverlapMinimiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pe {

namespace {
// Longest tangent step [rad-ish: tangent-plane length before retraction]; beyond ~1 the retraction
// distorts the step too much to be a model of anything.
constexpr Real maxStep = 0.75;
constexpr Real armijo = 1e-4;
constexpr int maxBacktracks = 40;

OverlapStatus signStatus(Real g) {
    return g > 0 ? OverlapStatus::Overlap : OverlapStatus::Separated;
}

// c n + z0 t1 + z1 t2 (unnormalised: evaluateOverlap normalises; |.|^2 is known for the orthogonal basis).
// The lanes' frame directions follow from the same combination of n's and the basis' (known), so no
// rotation is formed.
void retract(const OverlapProblem& p, const OverlapPoint& at, const TangentModel& tm, Real c, Real z0,
             Real z1, OverlapPoint& out) {
    const Vector3r m(c * at.n[0] + z0 * tm.t1[0] + z1 * tm.t2[0], c * at.n[1] + z0 * tm.t1[1] + z1 * tm.t2[1],
                     c * at.n[2] + z0 * tm.t1[2] + z1 * tm.t2[2]);
    RawOverlap raw;
    const lanes::D2 C = lanes::splat(c), Z0 = lanes::splat(z0), Z1 = lanes::splat(z1);
    for (int k = 0; k < 3; ++k)
        raw.v[k] = C * at.u[k] + Z0 * tm.a1[k] + Z1 * tm.a2[k];
    evaluateRawTurned(p, m, out, raw);
    finishOverlap(m, c * c + tm.rho * (z0 * z0 + z1 * z1), raw, out);
}

// The last step, of tangent length sqrt(xn2) within the tolerance, from the model alone: g to third
// order in the step (g + gt.x/2 for a Newton step) and the support points to second order
// (ds = (D^2 - s s^T)/h du), with the normal exact. It saves the evaluation that would otherwise
// end every solve, and is refused (false) when the step crosses a principal plane of either
// particle beyond what the model's Hessian covers (detail::landsPastPlane; a minimum lying on such a
// plane, as at a flat face's pole, is landed on to within the step's own error, and that is taken).
// The step comes as y = z/w with w > 0 (z = -adj(H) g, w = det H for Newton's): everything but one
// factor is formed from z, so that the division by w runs beside the rest instead of before it (this
// is the end of every solve, and the contact point waits for it).
// tol, lMinNum, lMinDen: as detail::landsPastPlane.
bool finishLinearly(const OverlapProblem& p, const OverlapPoint& at, const TangentModel& tm, Real z0, Real z1,
                    Real w, Real zn2, Real tol, Real lMinNum, Real lMinDen, OverlapMinimiserResult& r) {
    using lanes::D2;
    const D2 Z0 = lanes::splat(z0), Z1 = lanes::splat(z1), W = lanes::splat(w);
    D2 dz[3], nu[3];
    for (int k = 0; k < 3; ++k) {
        dz[k] = Z0 * tm.a1[k] + Z1 * tm.a2[k]; // w (R1^T dn, -R2^T dn)
        nu[k] = W * at.u[k] + dz[k];           // w (u + du): the same signs
    }
    const int key = detail::octantKey(nu);
    if (key != at.octs &&
        detail::landsPastPlane(p, nu, key, at.octs, w, at.h, tol, lanes::sum(at.h), lMinNum, lMinDen))
        return false;
    const Real iw = 1 / w;
    const Real il = 1 / std::sqrt(w * w + zn2); // 1/(w |n + x|)
    const D2 sd = Z0 * tm.p1 + Z1 * tm.p2;      // w s . du per lane
    const D2 f = at.inv * lanes::splat(iw);
    D2 sn[3];
    for (int k = 0; k < 3; ++k) {
        const D2 s = at.sig[k] * at.is;
        sn[k] = s + (at.D[k] * dz[k] - s * sd) * f;
        r.s1[k] = sn[k][0];
        r.s2[k] = sn[k][1];
    }
    r.turned = turnedSum(p, sn);
    r.n = (w * at.n + z0 * tm.t1 + z1 * tm.t2) * il;
    r.g = at.g + 0.5 * (tm.gt[0] * z0 + tm.gt[1] * z1) * iw;
    r.status = signStatus(r.g);
    return true;
}

// The last step to third order, for a step too long for finishLinearly's rule (|x| up to ~3e-5 at the
// default tolerance, where that rule stops near 5e-7): Chebyshev's correction of Newton's step y
// (basis coefficients), y_c = y - H^-1 T[y, y]/2, with T the third derivative of g in the chart
// n(y) = (n + y1 t1 + y2 t2)/|.|, and the support points to second order in the step. Per body (shape
// frame, unit u, M = (D^2 - s s^T)/h its Hessian, v the step): h's third derivative is
// h3[v, v, w] = -((s . w) v^T M v + 2 (s . v) v^T M w)/h, its fourth along v
// h4[v, v, v, v] = (12 (s . v)^2/h - 3 v^T M v) v^T M v/h; the chart adds -rho (|y|^2 gt + 2 (gt . y) y)
// to T[y, y]. Taken (true) only where every error the next terms leave is within the tolerance:
//  - the normal's, estimated as |H^-1 T[y,y]/2|^2/|x| (the next term of the same series) plus
//    |H^-1 h4[y,y,y,.]|/6 (which the first misses where T vanishes, as at a flat face's pole) plus
//    |x|^3, against finishLinearly's bound tol/hSum (against solves converged far below the
//    tolerance, 1e-5..1e-4 rad from the start, the error was within twice that estimate at the 99th
//    percentile of every shape class; the tests hold it to 100 tol/hSum);
//  - the support points', h4[v,v,v,.]/6 ~ h4[v,v,v,v]/(6 |x|) per body, and g's, h4/24, against tol;
//  - and it lands in its octants as finishLinearly requires (detail::landsPastPlane).
// (Out of line: inlined, it lengthens the common loop's code and slows every solve.)
__attribute__((noinline)) bool finishCubically(const OverlapProblem& p, const OverlapPoint& at,
                                               const TangentModel& tm, Real z0, Real z1, Real w, Real zn2,
                                               Real tol, Real hSum, OverlapMinimiserResult& r) {
    using lanes::D2;
    const Real rho = tm.rho, h00 = tm.H00, h01 = tm.H01, h11 = tm.H11, gt0 = tm.gt[0], gt1 = tm.gt[1];
    // The step is y = z/w (as finishLinearly's); the derivatives' terms are homogeneous in it, so they
    // are formed from z while the divisions run.
    const Real xz = std::sqrt(zn2); // w |x|
    const Real id = 1 / w, ixz = 1 / xz;
    const D2 Z0 = lanes::splat(z0), Z1 = lanes::splat(z1);
    // Per lane: s . v, H_i y and v^T H_i v for v the step in the lane's frame (times w, w, w^2).
    const D2 sv = Z0 * tm.p1 + Z1 * tm.p2;
    const D2 Ky0 = tm.K00 * Z0 + tm.K01 * Z1, Ky1 = tm.K01 * Z0 + tm.K11 * Z1;
    const D2 vMv = Z0 * Ky0 + Z1 * Ky1;
    const D2 Ql = (lanes::splat(12) * sv * sv * at.inv - lanes::splat(3) * vMv) * vMv * at.inv; // w^4 h4
    const Real id2 = id * id;
    const Real id4 = id2 * id2;
    const Real Q = std::abs(lanes::sum(Ql)) * id4, Qmax = std::max(std::abs(Ql[0]), std::abs(Ql[1])) * id4;
    const Real x = xz * id, ix = w * ixz, tr = h00 + h11;
    // The quartic terms first: they alone rule out most steps that fail, as near a flat face's pole.
    // g's is Q/24 and the support points' h4[v,v,v,.]/6, about Q_i/(6 |x|) (|v| = |x|), both held to
    // tol; (lambda_min >= det/tr in the basis' coefficients).
    const Real err4 = Q * tr * id * rho * (1. / 6) * ix + x * x * x;
    if (!(Q <= 24 * tol) || !(Qmax * ix <= 6 * tol) || !(err4 * hSum <= tol)) return false;
    const D2 sv2 = sv + sv;
    const D2 mT0 = (tm.p1 * vMv + sv2 * Ky0) * at.inv,
             mT1 = (tm.p2 * vMv + sv2 * Ky1) * at.inv; // -w^2 h3[y, y, e_k]
    const Real gz = gt0 * z0 + gt1 * z1, zz = z0 * z0 + z1 * z1;
    const Real T0 = -lanes::sum(mT0) - rho * (2 * z0 * gz + zz * gt0); // w^2 T[y, y]
    const Real T1 = -lanes::sum(mT1) - rho * (2 * z1 * gz + zz * gt1);
    const Real f = 0.5 * id2 * id;
    const Real d0 = (h11 * T0 - h01 * T1) * f, d1 = (h00 * T1 - h01 * T0) * f;
    if (!((rho * (d0 * d0 + d1 * d1) * ix + err4) * hSum <= tol)) return false;
    const Real y0 = z0 * id, y1 = z1 * id;
    const Real c0 = y0 - d0, c1 = y1 - d1;
    const D2 C0 = lanes::splat(c0), C1 = lanes::splat(c1);
    D2 dv[3], nu[3];
    for (int k = 0; k < 3; ++k) {
        dv[k] = C0 * tm.a1[k] + C1 * tm.a2[k];
        nu[k] = at.u[k] + dv[k];
    }
    const int key = detail::octantKey(nu);
    if (key != at.octs && detail::landsPastPlane(p, nu, key, at.octs, 1, at.h, tol, hSum, w, tr * rho))
        return false;
    // s(u + dv) = s + M dv + h3[dv, dv, .]/2
    const D2 sd = C0 * tm.p1 + C1 * tm.p2; // s . dv
    D2 s[3], Md[3];
    for (int k = 0; k < 3; ++k) {
        s[k] = at.sig[k] * at.is;
        Md[k] = (at.D[k] * dv[k] - s[k] * sd) * at.inv;
    }
    const D2 dMd = dv[0] * Md[0] + dv[1] * Md[1] + dv[2] * Md[2];
    const D2 keep = lanes::splat(1) - sd * at.inv, half = lanes::splat(0.5) * dMd * at.inv;
    D2 sn[3];
    for (int k = 0; k < 3; ++k) {
        sn[k] = s[k] + Md[k] * keep - s[k] * half;
        r.s1[k] = sn[k][0];
        r.s2[k] = sn[k][1];
    }
    r.turned = turnedSum(p, sn);
    // 1/sqrt(1 + e) by its series where that is exact to rounding (e^3 below 1e-16), not after a root
    const Real e = rho * (c0 * c0 + c1 * c1);
    const Real il = e <= 1e-6 ? 1 - e * (0.5 - 0.375 * e) : 1 / std::sqrt(1 + e);
    r.n = (at.n + c0 * tm.t1 + c1 * tm.t2) * il;
    // g at the cubic model's stationary point: g + gt . y/2 - T[y, y, y]/12
    r.g = at.g + 0.5 * (gt0 * c0 + gt1 * c1) - (y0 * T0 + y1 * T1) * id2 * (1. / 12);
    r.status = signStatus(r.g);
    return true;
}

void finish(const OverlapProblem& p, const OverlapPoint& pt, OverlapMinimiserResult& r) {
    r.n = pt.n;
    r.g = pt.g;
    lanes::D2 s[3];
    for (int k = 0; k < 3; ++k) {
        s[k] = pt.sig[k] * pt.is;
        r.s1[k] = s[k][0];
        r.s2[k] = s[k][1];
    }
    if (pt.g > 0) r.turned = turnedSum(p, s); // only a contact needs it
}
} // namespace

OverlapMinimiserResult minimiseOverlap(const OverlapProblem& p, const Vector3r& n0,
                                       const OverlapMinimiserParams& prm) {
    OverlapPoint start;
    evaluateOverlap(p, n0, start);
    return minimiseOverlap(p, start, prm);
}

// Quantities in the solver's tangent basis (TangentModel: t1, t2 of squared length rho) carry a
// trailing s: the step y in that basis is the tangent step x = sqrt(rho) y, gradient and Hessian are
// sqrt(rho) and rho times the orthonormal ones; the tests below are on the orthonormal quantities.
OverlapMinimiserResult minimiseOverlap(const OverlapProblem& p, const OverlapPoint& start,
                                       const OverlapMinimiserParams& prm) {
    OverlapMinimiserResult r;
    r.iterations = 0;
    r.evaluations = 1;
    r.status = OverlapStatus::NotConverged;
    if (start.g < 0 && prm.stopWhenSeparated) {
        finish(p, start, r);
        r.status = OverlapStatus::Separated;
        return r;
    }
    // Trial points alternate between two buffers (and start), never copied.
    OverlapPoint buf[2];
    const OverlapPoint* cur = &start;
    OverlapPoint* trial = &buf[0];
    const auto accept = [&] {
        cur = trial;
        trial = trial == &buf[0] ? &buf[1] : &buf[0];
    };
    TangentModel tm;
    constexpr Real tiny = std::numeric_limits<Real>::min();
    constexpr Real eps = std::numeric_limits<Real>::epsilon();
    for (int it = 0; it < prm.maxIterations; ++it) {
        r.iterations = it + 1;
        tangentModel(p, *cur, tm);
        const Real rho = tm.rho;
        const Real gs0 = tm.gt[0], gs1 = tm.gt[1];
        const Real h00 = tm.H00, h01 = tm.H01, h11 = tm.H11;
        const Real det = h00 * h11 - h01 * h01;
        // A symmetric 2x2 matrix is positive definite iff its determinant and a diagonal entry are.
        const bool pd = det > 0 && h00 > 0;
        // Closed-form eigenvalues, for the indefinite branch and for the step bound where the cheap
        // bracket below does not decide it.
        const auto eigen = [&](Real& lMax, Real& lMin) {
            const Real mean = 0.5 * (h00 + h11), half = 0.5 * (h00 - h11);
            const Real rad = std::sqrt(half * half + h01 * h01); // (std::hypot is slow)
            lMax = mean + rad, lMin = mean - rad;
        };
        // Newton's step as adj(H) g: y = -adj/det.
        const Real a0 = h11 * gs0 - h01 * gs1, a1 = h00 * gs1 - h01 * gs0;
        const Real tol = prm.depthTolerance, hSum = lanes::sum(cur->h);
        // Where the decrease Newton predicts is below what g's rounding resolves (ill-conditioned, e.g. a
        // sharp rim in one direction), a line search on g cannot judge the step but the gradient, a
        // difference of support points, is still exact enough for Newton: take the step unjudged.
        const auto gScale = [&] { return hSum + std::abs(cur->n.dot(p.d)); };
        Real y0, y1, xn2, stepTol2 = 0, lMinS = 0;
        if (pd) {
            // Depth moves by at most (1/2) lambda_max |x|^2 in a step, and sqrt(tol/(h1+h2)) more caps the
            // normal error (~ |x|^2 after a quadratic step) at the tolerance too. Tested on det y = -adj g,
            // |x|^2 det^2 = an2, so that nothing waits for a division or a root: for positive definite H,
            // lambda_max lies in [tr/2, tr], and only a step between those two bounds needs the root.
            const Real an2 = rho * (a0 * a0 + a1 * a1), det2 = det * det, tr = h00 + h11;
            const auto within = [&](Real f) { // |x|^2 <= f * (the bound)
                const Real depthBudget = 2 * f * tol * rho * det2;
                if (!(an2 * hSum <= f * tol * det2) || 0.5 * tr * an2 > depthBudget) return false;
                if (tr * an2 <= depthBudget) return true;
                Real lMax, lMin;
                eigen(lMax, lMin);
                return lMax * an2 <= depthBudget;
            };
            const bool last = within(1);
            // (lMin >= det/(tr rho))
            if (last && finishLinearly(p, *cur, tm, -a0, -a1, det, an2, tol, det, tr * rho, r)) {
                if (r.g < 0 && prm.stopWhenSeparated) r.status = OverlapStatus::Separated;
                return r;
            }
            // A step within reach of a third-order finish: |x|^3 <= tol/hSum, its error estimate's floor.
            if (!last && an2 * an2 * an2 * hSum * hSum <= tol * tol * det2 * det2 * det2 &&
                finishCubically(p, *cur, tm, -a0, -a1, det, an2, tol, hSum, r)) {
                if (r.g < 0 && prm.stopWhenSeparated) r.status = OverlapStatus::Separated;
                return r;
            }
            // -g.y/2 = g.adj g/(2 det) against g's rounding
            if (last || 0.5 * (gs0 * a0 + gs1 * a1) <= 64 * eps * gScale() * det) {
                // Final step: taken without a line search, whose test would sit at rounding level here.
                // (det n - adj g is the step scaled by det > 0: no division before the evaluation.)
                retract(p, *cur, tm, det, -a0, -a1, *trial);
                ++r.evaluations;
                const bool sameOctants = detail::sameOctantAxes(p, trial->octs, cur->octs);
                accept();
                if (cur->g < 0 && prm.stopWhenSeparated) {
                    r.status = OverlapStatus::Separated;
                    break;
                }
                // Below 1e-3 of the bound the octant may flip at will: the minimum is on a principal plane.
                if (last && (sameOctants || within(1e-6))) {
                    r.status = signStatus(cur->g);
                    break;
                }
                continue;
            }
            const Real id = 1 / det;
            y0 = -a0 * id, y1 = -a1 * id;
            xn2 = rho * (y0 * y0 + y1 * y1);
        } else {
            // |eigenvalue| Newton: descends along negative curvature instead of climbing to the saddle.
            Real lMaxS;
            eigen(lMaxS, lMinS);
            const Real lAbsMaxS = std::max(std::abs(lMaxS), std::abs(lMinS));
            const Real floorL = 1e-3 * lAbsMaxS + tiny;
            Real v0, v1;
            if (std::abs(h00 - lMaxS) > std::abs(h11 - lMaxS))
                v0 = h01, v1 = lMaxS - h00;
            else
                v0 = lMaxS - h11, v1 = h01;
            Real vn2 = v0 * v0 + v1 * v1;
            if (vn2 == 0) v0 = 1, v1 = 0, vn2 = 1; // H is a multiple of I
            const Real vi = 1 / std::sqrt(vn2);
            v0 *= vi, v1 *= vi;
            // second eigenvector (-v1, v0)
            const Real c1 = (v0 * gs0 + v1 * gs1) / std::max(std::abs(lMaxS), floorL);
            const Real c2 = (-v1 * gs0 + v0 * gs1) / std::max(std::abs(lMinS), floorL);
            y0 = -v0 * c1 + v1 * c2;
            y1 = -v1 * c1 - v0 * c2;
            xn2 = rho * (y0 * y0 + y1 * y1);
            stepTol2 = std::min(2 * tol * rho / std::max(lAbsMaxS, tiny), tol / hSum);
        }
        if (!pd && xn2 <= 1e-6 * stepTol2) {
            // Stationary but not a minimum (a saddle or maximum of g): leave along negative curvature.
            if (!(lMinS < 0)) {
                r.status = signStatus(cur->g);
                break;
            }
            Real v0, v1;
            if (std::abs(h00 - lMinS) > std::abs(h11 - lMinS))
                v0 = h01, v1 = lMinS - h00;
            else
                v0 = lMinS - h11, v1 = h01;
            Real vn2 = v0 * v0 + v1 * v1;
            if (vn2 == 0) v0 = 1, v1 = 0, vn2 = 1;
            const Real k = 0.1 / std::sqrt(vn2 * rho); // a tangent step of 0.1
            y0 = k * v0, y1 = k * v1;
            if (gs0 * y0 + gs1 * y1 > 0) y0 = -y0, y1 = -y1;
            xn2 = rho * (y0 * y0 + y1 * y1);
        }
        const bool capped = xn2 > maxStep * maxStep;
        if (capped) {
            const Real k = maxStep / std::sqrt(xn2);
            y0 *= k, y1 *= k;
        }
        const Real slope = gs0 * y0 + gs1 * y1; // < 0: y is a descent direction for both branches above
        Real alpha = 1;
        bool accepted = false;
        for (int k = 0; k < maxBacktracks; ++k) {
            if (k == 0 && pd && !capped)
                retract(p, *cur, tm, det, -a0, -a1, *trial);
            else
                retract(p, *cur, tm, 1, alpha * y0, alpha * y1, *trial);
            ++r.evaluations;
            if (trial->g < 0 && prm.stopWhenSeparated) {
                accept();
                r.status = OverlapStatus::Separated;
                accepted = true;
                break;
            }
            // (a step too short to move n is no progress, whatever g says)
            if (trial->g <= cur->g + armijo * alpha * slope && trial->n != cur->n) {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if (r.status == OverlapStatus::Separated) break;
        if (!accepted) {
            // No decrease found: fine if the predicted one is below what g's rounding can resolve.
            r.status = -slope <= 64 * eps * gScale() ? signStatus(cur->g) : OverlapStatus::NotConverged;
            break;
        }
        accept();
    }
    finish(p, *cur, r);
    return r;
}

} // namespace pe
