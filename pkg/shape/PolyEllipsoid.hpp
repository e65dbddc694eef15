#pragma once
// PolyEllipsoid: eight ellipsoid octants sharing principal axes (Peters et al. 2009).
//
// All geometry here is in the particle's *shape frame*: origin at the geometric centre, axes along
// the octant axes. The shape knows nothing of where a body is or how it is turned (that belongs to
// its state); callers transform into this frame first.
//
// The octant of a point or direction follows the paper's rule after eq 15: a coordinate > 0 picks
// the + semi-axis, anything else (including 0) picks the - one. Position and normal are continuous
// across the principal planes, so the choice matters only for the Hessian and the curvatures there.
#include "base/Types.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace pe {

class PolyEllipsoid {
  public:
    // Semi-axes along +x, -x, +y, -y, +z, -z of the shape frame [length]. Throws
    // std::invalid_argument naming the value if any is non-positive, NaN or infinite.
    PolyEllipsoid(Real aPlus, Real aMinus, Real bPlus, Real bMinus, Real cPlus, Real cMinus);
    explicit PolyEllipsoid(const std::array<Real, 6>& semiAxes);

    // (a+, a-, b+, b-, c+, c-) [length]
    const std::array<Real, 6>& semiAxes() const { return ax_; }
    // The octant's three semi-axes (a, b, c) for the signs of v's components (paper, after eq 15).
    Vector3r octantAxes(const Vector3r& v) const {
        return {v[0] > 0 ? ax_[0] : ax_[1], v[1] > 0 ? ax_[2] : ax_[3], v[2] > 0 ? ax_[4] : ax_[5]};
    }
    // Octant index 0..7, bit 0 set for x <= 0, bit 1 for y <= 0, bit 2 for z <= 0.
    static int octant(const Vector3r& v) {
        return (v[0] > 0 ? 0 : 1) | (v[1] > 0 ? 0 : 2) | (v[2] > 0 ? 0 : 4);
    }
    // True when a+ = a-, b+ = b-, c+ = c- (an ellipsoid: no octant logic needed).
    bool isSymmetric() const { return symmetric_; }
    // Largest and smallest semi-axis [length].
    Real maxSemiAxis() const { return maxAxis_; }
    Real minSemiAxis() const { return minAxis_; }

    // Implicit function F(x) = (x/a)^2 + (y/b)^2 + (z/c)^2 - 1 (paper eq 1 with a -> 1/a^2):
    // < 0 inside, 0 on the surface [dimensionless]; its gradient [1/length] and Hessian [1/length^2]
    // (paper eqs 13, 14).
    Real F(const Vector3r& x) const;
    Vector3r gradF(const Vector3r& x) const;
    Matrix3r hessianF(const Vector3r& x) const;

    // Parametric surface point for angles theta in [0, 2 pi), phi in [0, pi] [rad] (paper eq 2:
    // x = a sin(theta) sin(phi), y = b cos(theta) sin(phi), z = c cos(phi)) and its outward unit normal.
    Vector3r surfacePoint(Real theta, Real phi) const;
    Vector3r surfaceNormal(Real theta, Real phi) const;
    // Outward unit normal at a surface point x.
    Vector3r normalAt(const Vector3r& x) const { return gradF(x).normalized(); }

    // Support point s(n): the surface point whose outward normal is n, s = D^2 n / |D n| with D the
    // octant's semi-axes for the signs of n; support function h(n) = |D n| = max over the particle of
    // n.x [length]: for unit n, the distance from the centre to the tangent plane with normal n.
    // n need not be unit: h is positively homogeneous of degree 1 (grad h(n) = s(n)), s of degree 0.
    Vector3r support(const Vector3r& n) const;
    Real supportFunction(const Vector3r& n) const;

    // Principal curvatures k1 >= k2 > 0 [1/length] at a surface point x, with the unit tangent
    // directions that carry them.
    struct Curvatures {
        Real k1, k2;
        Vector3r dir1, dir2;
    };
    Curvatures curvatures(const Vector3r& x) const;

  private:
    std::array<Real, 6> ax_;
    bool symmetric_;
    Real maxAxis_, minAxis_;
};

} // namespace pe
