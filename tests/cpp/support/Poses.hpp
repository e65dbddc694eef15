#pragma once
// Poses and scaled shapes shared by the boundary-functor tests.
#include "geom/ScGeom.hpp"

namespace pe::test {

// A pose whose centroid sits off the geometric centre, so that branch vectors are checked too.
inline Pose pose(const Vector3r& c, const Eigen::Quaterniond& q) {
    return {c, q, c + q * Vector3r(0.01, -0.02, 0.03)};
}

// The shape with every semi-axis multiplied by f.
inline PolyEllipsoid scaled(const PolyEllipsoid& s, Real f) {
    const auto& a = s.semiAxes();
    return PolyEllipsoid(f * a[0], f * a[1], f * a[2], f * a[3], f * a[4], f * a[5]);
}

} // namespace pe::test
