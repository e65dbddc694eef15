#include "geom/Ig2_Box_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/BoundaryPolytopes.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

namespace pe {

bool Ig2_Box_AngularPolyEllipsoid_ScGeom::go(const Box& box, const AngularPolyEllipsoid& shape,
                                             const Pose& pose, AngularContactWarm* warm,
                                             const PolytopeMtdParams& prm, ScGeom& out) {
    const PosedBox a(box);
    const PosedAngularPolyEllipsoid b(shape, pose.centre, pose.ori);
    out.converged = true;
    out.iterations = 0;
    const Vector3r dG = pose.centre - box.center;
    const Real rSum = a.radius() + b.radius();
    if (dG.squaredNorm() > rSum * rSum) {
        const Real dist = dG.norm();
        out.normal = dG / dist;
        out.penetrationDepth = rSum - dist;
        return false;
    }
    const PolytopeMtd r = convexPolytopeMtd(a, b, prm, warm && warm->valid ? warm : nullptr);
    out.iterations = r.iterations;
    out.converged = r.converged;
    if (warm) *warm = r.warm;
    if (!r.converged) return false;
    out.normal = r.normal;
    out.penetrationDepth = r.depth;
    out.contactPoint = r.contactPoint;
    out.patchArea = r.rule == ContactPointRule::PatchCentroid ? r.patchArea : 0;
    out.branch1 = out.contactPoint - box.center;
    out.branch2 = out.contactPoint - pose.centroid;
    return r.depth > 0;
}

} // namespace pe
