#include "geom/Ig2_Wall_PolyEllipsoid_ScGeom.hpp"

namespace pe {

bool Ig2_Wall_PolyEllipsoid_ScGeom::go(const Wall& wall, const PolyEllipsoid& shape, const Pose& pose,
                                       ScGeom& geom) {
    const int ax = wall.axis;
    const Matrix3r R = pose.ori.toRotationMatrix();
    // -R^T e_axis: the particle's outward direction facing the wall's positive side.
    const Vector3r mPlus = -R.row(ax).transpose();
    const Real dist = pose.centre[ax] - wall.position; // signed, centre from the plane
    // depth for normal +e: h(-R^T e) - dist; for -e: h(R^T e) + dist.
    const Real depthPlus = shape.supportFunction(mPlus) - dist;
    const Real depthMinus = shape.supportFunction(-mPlus) + dist;
    const bool plus = wall.sense == 1 || (wall.sense == 0 && depthPlus < depthMinus);
    const Real sign = plus ? 1 : -1;
    const Vector3r m = sign * mPlus;
    Vector3r n = Vector3r::Zero();
    n[ax] = sign;
    geom.normal = n;
    geom.penetrationDepth = plus ? depthPlus : depthMinus;
    Vector3r cp = pose.centre + R * shape.support(m);
    cp[ax] = wall.position;
    geom.contactPoint = cp;
    Vector3r origin = Vector3r::Zero();
    origin[ax] = wall.position;
    geom.branch1 = cp - origin;
    geom.branch2 = cp - pose.centroid;
    geom.converged = true;
    geom.iterations = 0;
    return geom.penetrationDepth >= 0;
}

} // namespace pe
