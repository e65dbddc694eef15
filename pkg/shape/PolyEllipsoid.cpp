#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pe {

namespace {
const char* const axisNames[6] = {"a+", "a-", "b+", "b-", "c+", "c-"};
}

PolyEllipsoid::PolyEllipsoid(Real aPlus, Real aMinus, Real bPlus, Real bMinus, Real cPlus, Real cMinus)
    : PolyEllipsoid(std::array<Real, 6>{aPlus, aMinus, bPlus, bMinus, cPlus, cMinus}) {}

PolyEllipsoid::PolyEllipsoid(const std::array<Real, 6>& semiAxes) : ax_(semiAxes) {
    for (int i = 0; i < 6; ++i) {
        // Written so that NaN fails too.
        if (!(std::isfinite(ax_[i]) && ax_[i] > 0)) {
            std::ostringstream msg;
            msg.precision(17);
            msg << "PolyEllipsoid: semi-axis " << axisNames[i] << " = " << ax_[i]
                << " must be finite and > 0";
            throw std::invalid_argument(msg.str());
        }
    }
    symmetric_ = ax_[0] == ax_[1] && ax_[2] == ax_[3] && ax_[4] == ax_[5];
    maxAxis_ = *std::max_element(ax_.begin(), ax_.end());
    minAxis_ = *std::min_element(ax_.begin(), ax_.end());
}

Real PolyEllipsoid::F(const Vector3r& x) const {
    return x.cwiseQuotient(octantAxes(x)).squaredNorm() - 1;
}

Vector3r PolyEllipsoid::gradF(const Vector3r& x) const {
    const Vector3r D = octantAxes(x);
    return 2 * x.cwiseQuotient(D.cwiseProduct(D));
}

Matrix3r PolyEllipsoid::hessianF(const Vector3r& x) const {
    const Vector3r D = octantAxes(x);
    return (2 * D.cwiseProduct(D).cwiseInverse()).asDiagonal();
}

Vector3r PolyEllipsoid::surfacePoint(Real theta, Real phi) const {
    const Vector3r u(std::sin(theta) * std::sin(phi), std::cos(theta) * std::sin(phi), std::cos(phi));
    return octantAxes(u).cwiseProduct(u);
}

Vector3r PolyEllipsoid::surfaceNormal(Real theta, Real phi) const {
    const Vector3r u(std::sin(theta) * std::sin(phi), std::cos(theta) * std::sin(phi), std::cos(phi));
    // grad F at D u is 2 u / D: the normal of the unit-sphere point u seen through D.
    return u.cwiseQuotient(octantAxes(u)).normalized();
}

Vector3r PolyEllipsoid::support(const Vector3r& n) const {
    const Vector3r D = octantAxes(n);
    const Vector3r Dn = D.cwiseProduct(n);
    return D.cwiseProduct(Dn) / Dn.norm();
}

Real PolyEllipsoid::supportFunction(const Vector3r& n) const {
    return octantAxes(n).cwiseProduct(n).norm();
}

PolyEllipsoid::Curvatures PolyEllipsoid::curvatures(const Vector3r& x) const {
    // Shape operator of an implicit surface: P H P / |grad F| restricted to the tangent plane
    // (P = I - n n^T); its eigenvalues there are the principal curvatures.
    const Vector3r g = gradF(x);
    const Vector3r n = g.normalized();
    // Any tangent basis (t1, t2) of the plane normal to n.
    Vector3r t1 = n.unitOrthogonal();
    Vector3r t2 = n.cross(t1);
    const Matrix3r H = hessianF(x) / g.norm();
    Eigen::Matrix2d S;
    S << t1.dot(H * t1), t1.dot(H * t2), t2.dot(H * t1), t2.dot(H * t2);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
    // Eigen sorts ascending: k2 first.
    Curvatures c;
    c.k2 = es.eigenvalues()[0];
    c.k1 = es.eigenvalues()[1];
    c.dir2 = (es.eigenvectors()(0, 0) * t1 + es.eigenvectors()(1, 0) * t2).normalized();
    c.dir1 = (es.eigenvectors()(0, 1) * t1 + es.eigenvectors()(1, 1) * t2).normalized();
    return c;
}

} // namespace pe
