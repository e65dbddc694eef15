#include "geom/Ig2_Sphere_PolyEllipsoid_ScGeom.hpp"

#include "geom/PointDistance.hpp"

namespace pe {

bool Ig2_Sphere_PolyEllipsoid_ScGeom::go(const Sphere& sphere, const PolyEllipsoid& shape, const Pose& pose,
                                         ScGeom& geom, const Vector3r* warmNormal) {
    const Vector3r d = sphere.center - pose.centre;
    const Real reach = sphere.radius + shape.maxSemiAxis();
    if (d.squaredNorm() > reach * reach) {
        geom.penetrationDepth = reach - d.norm();
        geom.iterations = 0;
        geom.converged = true;
        return false;
    }
    const Matrix3r R = pose.ori.toRotationMatrix();
    const Vector3r x = R.transpose() * d; // sphere centre, shape frame
    // A warm normal from the wrong basin could lead to a spurious local minimum with phi > 0 even
    // for a centre outside: start from whichever of warm and radial starts has the smaller gap.
    Vector3r m0 = radialNormal(shape, x, Vector3r::UnitX());
    if (warmNormal) {
        const Vector3r mw = -(R.transpose() * *warmNormal).normalized();
        if (shape.supportFunction(mw) - mw.dot(x) < shape.supportFunction(m0) - m0.dot(x)) m0 = mw;
    }
    SupportGap best = minimizeSupportGap(shape, x, m0);
    int iterations = best.iterations;
    if (best.phi > 0.1 * shape.minSemiAxis()) {
        for (int k = 0; k < 6; ++k) {
            Vector3r a = Vector3r::Zero();
            a[k / 2] = k % 2 ? -1 : 1;
            const SupportGap t = minimizeSupportGap(shape, x, a);
            iterations += t.iterations;
            if (t.converged && (t.phi < best.phi || !best.converged)) best = t;
        }
    }
    const Vector3r n = -(R * best.m);
    geom.normal = n;
    geom.penetrationDepth = sphere.radius + best.phi;
    const Vector3r q = pose.centre + R * shape.support(best.m); // particle's deepest point
    geom.contactPoint = q + 0.5 * geom.penetrationDepth * n;
    geom.branch1 = geom.contactPoint - sphere.center;
    geom.branch2 = geom.contactPoint - pose.centroid;
    geom.converged = best.converged;
    geom.iterations = iterations;
    return geom.penetrationDepth >= 0;
}

} // namespace pe
