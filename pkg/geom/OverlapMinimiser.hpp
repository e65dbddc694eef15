#pragma once
// Local minimisation of the overlap g(n) (OverlapFunction.hpp) over the unit sphere: Newton's method
// in the tangent plane with the analytic Hessian, retraction n <- (n + x)/|n + x|, Armijo backtracking,
// and the absolute-eigenvalue ("saddle-free") modification where the Hessian is not positive definite
// (deep overlaps at sharp points make g concave there).
//
// Stopping: a Newton step x [rad] is the last one once (1/2) lambda_max |x|^2 is below the depth
// tolerance (even a step that does not converge quadratically then moves g by less than that) and
// |x| <= sqrt(tol/(h1+h2)) (so the normal, ~|x|^2 off after the step, is as good), and the step stays
// in both particles' octants (the Hessian jumps across a principal plane whose two semi-axes differ,
// so a step crossing one is not trusted to be the last; the planes of an axis with equal semi-axes,
// as all of an ellipsoid's, do not count); steps below 1e-3 of the bound end it whatever the
// octants, so a minimum lying exactly on a principal plane cannot make it oscillate. Steps whose
// predicted decrease is below g's rounding are taken without a line search (the gradient still
// resolves them). The last step is taken on the model rather than by a new evaluation (g to third
// order in the step, the support points to second, the normal exactly: all far inside the tolerance
// at that step length) unless it lands past such a principal plane by more than the model's error
// there allows (detail::landsPastPlane: a hair past it, as when the minimum lies on it, is taken),
// where a real evaluation decides. A step too long for that rule but short enough for a third-order
// one (|x| up to ~3e-5 rad at the default tolerance: a warm start one DEM step old) ends the solve
// there and then: Chebyshev's correction from g's analytic third derivative, the support points to
// second order, taken where estimates of the errors left (from the third and fourth derivatives)
// are within the same bounds; a warm start then costs one model and no evaluation past its own.
// Failure modes: converges to a *local* minimum (callers choose the start: a warm normal, or the best of
// several candidates); reports NotConverged after maxIterations or when the line search stalls.
#include "geom/OverlapFunction.hpp"

namespace pe {

enum class OverlapStatus { Overlap, Separated, NotConverged };

struct OverlapMinimiserParams {
    Real depthTolerance;    // absolute tolerance on g at the minimum [length]
    int maxIterations;      // Newton iterations (each one g, gradient and Hessian evaluation)
    bool stopWhenSeparated; // return as soon as some g(n) < 0
};

struct OverlapMinimiserResult {
    Vector3r n;      // the last accepted direction (the minimiser when status == Overlap), global
    Real g;          // g there [length]
    Vector3r s1, s2; // its support points (supportPoints), shape frames [length]
    Vector3r turned; // R1 s1 + R2 s2, global (the contact point's part), where g > 0 [length]
    OverlapStatus status;
    int iterations;  // Newton iterations done
    int evaluations; // evaluations of g (line search included)
};

// Starts at unit n0 (global), or at a point already evaluated.
OverlapMinimiserResult minimiseOverlap(const OverlapProblem& p, const Vector3r& n0,
                                       const OverlapMinimiserParams& prm);
OverlapMinimiserResult minimiseOverlap(const OverlapProblem& p, const OverlapPoint& start,
                                       const OverlapMinimiserParams& prm);

} // namespace pe
