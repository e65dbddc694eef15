#include "geom/OverlapMinimiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pe {

namespace {
// Longest tangent step [rad-ish: tangent-plane length before retraction]; beyond ~1 the retraction
// distorts the step too much to be a model of anything.
constexpr Real maxStep = 0.75;
constexpr Real armijo = 1e-4;
constexpr int maxBacktracks = 40;

OverlapStatus signStatus(Real g) { return g > 0 ? OverlapStatus::Overlap : OverlapStatus::Separated; }

Vector3r retract(const Vector3r& n, const Vector3r& t1, const Vector3r& t2, const Eigen::Vector2d& x) {
    return (n + x[0] * t1 + x[1] * t2).normalized();
}
} // namespace

OverlapMinimiserResult minimiseOverlap(const OverlapProblem& p, const Vector3r& n0,
                                       const OverlapMinimiserParams& prm) {
    OverlapMinimiserResult r;
    r.iterations = 0;
    r.evaluations = 1;
    evaluateOverlap(p, n0, r.pt);
    if (r.pt.g < 0 && prm.stopWhenSeparated) {
        r.status = OverlapStatus::Separated;
        return r;
    }
    OverlapPoint trial;
    for (int it = 0; it < prm.maxIterations; ++it) {
        r.iterations = it + 1;
        Vector3r t1, t2;
        tangentBasis(r.pt.n, t1, t2);
        const Vector3r grad = r.pt.gradient(p);
        const Eigen::Vector2d gt(grad.dot(t1), grad.dot(t2));
        const Eigen::Matrix2d H = overlapHessian(p, r.pt, t1, t2);

        // Closed-form eigenvalues of the symmetric 2x2 Hessian.
        const Real mean = 0.5 * (H(0, 0) + H(1, 1));
        const Real half = 0.5 * (H(0, 0) - H(1, 1));
        const Real rad = std::sqrt(half * half + H(0, 1) * H(0, 1)); // (std::hypot is slow)
        const Real lMax = mean + rad, lMin = mean - rad;
        const Real lAbsMax = std::max(std::abs(lMax), std::abs(lMin));
        const bool pd = lMin > 0;
        Eigen::Vector2d x;
        if (pd) {
            const Real det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
            x = -Eigen::Vector2d(H(1, 1) * gt[0] - H(0, 1) * gt[1], H(0, 0) * gt[1] - H(1, 0) * gt[0]) / det;
        } else {
            // |eigenvalue| Newton: descends along negative curvature instead of climbing to the saddle.
            const Real floorL = 1e-3 * lAbsMax + std::numeric_limits<Real>::min();
            Eigen::Vector2d v1 = std::abs(H(0, 0) - lMax) > std::abs(H(1, 1) - lMax)
                                     ? Eigen::Vector2d(H(0, 1), lMax - H(0, 0))
                                     : Eigen::Vector2d(lMax - H(1, 1), H(0, 1));
            if (v1.squaredNorm() == 0) v1 = Eigen::Vector2d(1, 0); // H is a multiple of I
            v1.normalize();
            const Eigen::Vector2d v2(-v1[1], v1[0]);
            x = -v1 * (v1.dot(gt) / std::max(std::abs(lMax), floorL)) - v2 * (v2.dot(gt) / std::max(std::abs(lMin), floorL));
        }
        // Squared lengths throughout: no square roots on the hot path.
        Real xn2 = x.squaredNorm();
        // Depth moves by at most (1/2) lambda |x|^2 in a step; sqrt(tol) more caps the normal error
        // (~ |x|^2 after a quadratic step) at the tolerance too.
        const Real stepTol2 = std::min(2 * prm.depthTolerance / std::max(lAbsMax, std::numeric_limits<Real>::min()),
                                       prm.depthTolerance / (r.pt.h1 + r.pt.h2));
        // Where the decrease Newton predicts is below what g's rounding resolves (ill-conditioned, e.g. a
        // sharp rim in one direction), a line search on g cannot judge the step but the gradient, a
        // difference of support points, is still exact enough for Newton: take the step unjudged.
        const Real gScale = r.pt.h1 + r.pt.h2 + std::abs(r.pt.n.dot(p.d));
        const bool roundingFloor = -0.5 * gt.dot(x) <= 64 * std::numeric_limits<Real>::epsilon() * gScale;
        if (pd && (xn2 <= stepTol2 || roundingFloor)) {
            // Final step: taken without a line search, whose test would sit at rounding level here.
            evaluateOverlap(p, retract(r.pt.n, t1, t2, x), trial);
            ++r.evaluations;
            const bool sameOctants = trial.oct1 == r.pt.oct1 && trial.oct2 == r.pt.oct2;
            r.pt = trial;
            if (r.pt.g < 0 && prm.stopWhenSeparated) {
                r.status = OverlapStatus::Separated;
                return r;
            }
            // Below 1e-3 of the bound the octant may flip at will: the minimum is on a principal plane.
            if (xn2 <= stepTol2 && (sameOctants || xn2 <= 1e-6 * stepTol2)) {
                r.status = signStatus(r.pt.g);
                return r;
            }
            continue;
        }
        if (!pd && xn2 <= 1e-6 * stepTol2) {
            // Stationary but not a minimum (a saddle or maximum of g): leave along negative curvature.
            if (!(lMin < 0)) {
                r.status = signStatus(r.pt.g);
                return r;
            }
            Eigen::Vector2d vMin = std::abs(H(0, 0) - lMin) > std::abs(H(1, 1) - lMin)
                                       ? Eigen::Vector2d(H(0, 1), lMin - H(0, 0))
                                       : Eigen::Vector2d(lMin - H(1, 1), H(0, 1));
            if (vMin.squaredNorm() == 0) vMin = Eigen::Vector2d(1, 0);
            x = 0.1 * vMin.normalized();
            if (gt.dot(x) > 0) x = -x;
            xn2 = x.squaredNorm();
        }
        if (xn2 > maxStep * maxStep) x *= maxStep / std::sqrt(xn2);
        const Real slope = gt.dot(x); // < 0: x is a descent direction for both branches above
        Real alpha = 1;
        bool accepted = false;
        for (int k = 0; k < maxBacktracks; ++k) {
            evaluateOverlap(p, retract(r.pt.n, t1, t2, alpha * x), trial);
            ++r.evaluations;
            if (trial.g < 0 && prm.stopWhenSeparated) {
                r.pt = trial;
                r.status = OverlapStatus::Separated;
                return r;
            }
            // (a step too short to move n is no progress, whatever g says)
            if (trial.g <= r.pt.g + armijo * alpha * slope && trial.n != r.pt.n) {
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        if (!accepted) {
            // No decrease found: fine if the predicted one is below what g's rounding can resolve.
            const Real scale = r.pt.h1 + r.pt.h2 + std::abs(r.pt.n.dot(p.d));
            r.status = -slope <= 64 * std::numeric_limits<Real>::epsilon() * scale ? signStatus(r.pt.g)
                                                                                  : OverlapStatus::NotConverged;
            return r;
        }
        r.pt = trial;
    }
    r.status = OverlapStatus::NotConverged;
    return r;
}

} // namespace pe
