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
        const Real rad = std::hypot(0.5 * (H(0, 0) - H(1, 1)), H(0, 1));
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
        const Real xn = x.norm();
        const Real stepTol = std::sqrt(2 * prm.depthTolerance / std::max(lAbsMax, std::numeric_limits<Real>::min()));
        if (xn <= 1e-3 * stepTol) {
            r.status = signStatus(r.pt.g);
            return r;
        }
        if (pd && xn <= stepTol) {
            // Final step: taken without a line search, whose test would sit at rounding level here.
            evaluateOverlap(p, retract(r.pt.n, t1, t2, x), trial);
            ++r.evaluations;
            const bool sameOctants = trial.oct1 == r.pt.oct1 && trial.oct2 == r.pt.oct2;
            r.pt = trial;
            if (r.pt.g < 0 && prm.stopWhenSeparated) {
                r.status = OverlapStatus::Separated;
                return r;
            }
            if (sameOctants) {
                r.status = signStatus(r.pt.g);
                return r;
            }
            continue;
        }
        if (xn > maxStep) x *= maxStep / xn;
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
            if (trial.g <= r.pt.g + armijo * alpha * slope) {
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
