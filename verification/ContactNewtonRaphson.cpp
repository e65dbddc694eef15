// The paper's Newton-Raphson baseline (declared in ContactNewtonRaphson.hpp).
// Unknowns z = (x1, x2, mu, nu), global frame; equations
//     grad F1(x1) + nu grad F2(x2) = 0     normals anti-parallel (nu > 0 at a true contact)
//     x2 - x1 - mu grad F1(x1)     = 0     the points lie on a common normal line
//     F1(x1) = 0,  F2(x2) = 0              both on their surfaces
// Depth = -mu |grad F1(x1)|. Plain Newton steps on the 8x8 system, no line search: this is the method
// whose trouble at sharp edges the paper reports, measured as it is.
#include "verification/ContactNewtonRaphson.hpp"

#include <Eigen/LU>
#include <cmath>

namespace pe {

namespace {
struct Body {
    const PolyEllipsoid& s;
    Matrix3r R;
    Vector3r c;
    // F, gradient and Hessian at global x.
    Real eval(const Vector3r& x, Vector3r& grad, Matrix3r& hess) const {
        const Vector3r l = R.transpose() * (x - c);
        grad = R * s.gradF(l);
        hess = R * s.hessianF(l) * R.transpose();
        return s.F(l);
    }
    Vector3r supportPoint(const Vector3r& n) const { return c + R * s.support(R.transpose() * n); }
};
} // namespace

bool contactNewtonRaphson(const PolyEllipsoid& s1, const Pose& p1, const PolyEllipsoid& s2, const Pose& p2,
                          const Vector3r* warmNormal, const Ig2Params& prm, ScGeom& out) {
    const Body b1{s1, p1.ori.toRotationMatrix(), p1.centre};
    const Body b2{s2, p2.ori.toRotationMatrix(), p2.centre};
    Vector3r n0 = warmNormal ? Vector3r(*warmNormal) : Vector3r(p2.centre - p1.centre);
    if (!(n0.norm() > 0) || !n0.allFinite()) n0 = Vector3r::UnitX();
    n0.normalize();
    Vector3r x1 = b1.supportPoint(n0), x2 = b2.supportPoint(-n0);
    Vector3r g1, g2;
    Matrix3r H1, H2;
    b1.eval(x1, g1, H1);
    b2.eval(x2, g2, H2);
    Real nu = g1.norm() / g2.norm();
    Real mu = (x2 - x1).dot(g1) / g1.squaredNorm();
    const Real tol = prm.tolerance * std::min(s1.minSemiAxis(), s2.minSemiAxis());

    using Vec8 = Eigen::Matrix<Real, 8, 1>;
    using Mat8 = Eigen::Matrix<Real, 8, 8>;
    bool converged = false;
    int it = 0;
    for (; it < prm.maxIterations && !converged; ++it) {
        const Real F1 = b1.eval(x1, g1, H1);
        const Real F2 = b2.eval(x2, g2, H2);
        Vec8 r;
        r.segment<3>(0) = g1 + nu * g2;
        r.segment<3>(3) = x2 - x1 - mu * g1;
        r[6] = F1;
        r[7] = F2;
        Mat8 J = Mat8::Zero();
        J.block<3, 3>(0, 0) = H1;
        J.block<3, 3>(0, 3) = nu * H2;
        J.block<3, 1>(0, 7) = g2;
        J.block<3, 3>(3, 0) = -Matrix3r::Identity() - mu * H1;
        J.block<3, 3>(3, 3) = Matrix3r::Identity();
        J.block<3, 1>(3, 6) = -g1;
        J.block<1, 3>(6, 0) = g1.transpose();
        J.block<1, 3>(7, 3) = g2.transpose();
        const Vec8 dz = J.partialPivLu().solve(-r);
        if (!dz.allFinite()) break;
        x1 += dz.segment<3>(0);
        x2 += dz.segment<3>(3);
        mu += dz[6];
        nu += dz[7];
        converged = dz.segment<3>(0).norm() <= tol && dz.segment<3>(3).norm() <= tol;
    }
    b1.eval(x1, g1, H1);
    const Real gn = g1.norm();
    out.iterations = it;
    // nu <= 0 is a stationary pair with parallel normals, not a contact.
    out.converged = converged && nu > 0 && std::isfinite(gn) && gn > 0;
    out.normal = out.converged ? Vector3r(g1 / gn) : n0;
    out.penetrationDepth = out.converged ? -mu * gn : 0;
    if (!out.converged || !(out.penetrationDepth > 0)) return false;
    out.contactPoint = 0.5 * (x1 + x2);
    out.branch1 = out.contactPoint - p1.centroid;
    out.branch2 = out.contactPoint - p2.centroid;
    return true;
}

} // namespace pe
