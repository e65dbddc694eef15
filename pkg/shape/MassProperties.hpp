#pragma once
// Closed-form mass properties of a poly-ellipsoid (paper eqs 5-12, per octant, summed).
//
// Two corrections to the paper, both tested: moving the octant sums from the geometric centre to the
// centroid subtracts M d d^T (parallel-axis theorem; eqs 11-12 add it), and the products of inertia
// are kept, because as soon as two axes are asymmetric the octant axes are not principal axes.
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>

namespace pe {

struct MassProperties {
    Real volume;               // [length^3]
    Vector3r centroid;         // from the geometric centre, shape frame [length]
    Matrix3r inertia;          // about the centroid, shape frame, unit density [length^5]
    Vector3r principalInertia; // eigenvalues of inertia, ascending [length^5]
    // Rotation taking principal-frame coordinates to shape-frame ones: x_shape = q * x_principal.
    // Right-handed, with its columns the principal axes in the order of principalInertia.
    Eigen::Quaterniond principalOrientation;
};

MassProperties massProperties(const PolyEllipsoid& shape);

// The same from the volume V [length^3], first moments (integral of x dV) [length^4] and second
// moments S (integral of x x^T dV) [length^5] about the shape-frame origin, for any body.
MassProperties massPropertiesFromMoments(Real V, const Vector3r& first, const Matrix3r& S);

// Second moments S = integral of x x^T dV over the particle about its geometric centre, shape frame
// [length^5]; exposed for tests and for anyone building other inertia conventions from it.
Matrix3r secondMomentsAboutCentre(const PolyEllipsoid& shape);

} // namespace pe
