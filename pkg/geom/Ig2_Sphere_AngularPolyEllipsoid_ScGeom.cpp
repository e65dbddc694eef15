#include "geom/Ig2_Sphere_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/BoundaryPolytopes.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

namespace pe {

bool Ig2_Sphere_AngularPolyEllipsoid_ScGeom::go(const Sphere& sphere, const AngularPolyEllipsoid& shape,
                                                const Pose& pose, AngularContactWarm* warm, ScGeom& out) {
    const PosedAngularPolyEllipsoid b(shape, pose.centre, pose.ori);
    const PosedPoint a(sphere.center, b.radius());
    out.converged = true;
    out.iterations = 0;
    const Vector3r dG = pose.centre - sphere.center;
    const Real rSum = sphere.radius + b.radius();
    if (dG.squaredNorm() > rSum * rSum) {
        const Real dist = dG.norm();
        out.normal = dG / dist;
        out.penetrationDepth = rSum - dist;
        return false;
    }
    const PolytopeMtd r = convexPolytopeMtd(a, b, PolytopeMtdParams{}, warm && warm->valid ? warm : nullptr);
    out.iterations = r.iterations;
    out.converged = r.converged;
    if (warm) *warm = r.warm;
    if (!r.converged) return false;
    out.normal = r.normal;
    out.penetrationDepth = r.depth + sphere.radius;
    out.contactPoint = (sphere.center + sphere.radius * r.normal + r.witness2) / 2;
    out.patchArea = 0;
    out.branch1 = out.contactPoint - sphere.center;
    out.branch2 = out.contactPoint - pose.centroid;
    return out.penetrationDepth > 0;
}

} // namespace pe
