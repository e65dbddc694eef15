#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/PosedAngularPolyEllipsoid.hpp"

#include <cmath>

namespace pe {

bool Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(const AngularPolyEllipsoid& s1, const Pose& p1,
                                                              const AngularPolyEllipsoid& s2, const Pose& p2,
                                                              AngularContactWarm* warm,
                                                              const PolytopeMtdParams& prm, ScGeom& out) {
    const Vector3r dG = p2.centre - p1.centre;
    out.converged = true;
    out.iterations = 0;
    const PosedAngularPolyEllipsoid a(s1, p1.centre, p1.ori), b(s2, p2.centre, p2.ori);
    const Real rSum = a.radius() + b.radius();
    const Real dist2 = dG.squaredNorm();
    if (dist2 > rSum * rSum) {
        const Real dist = std::sqrt(dist2);
        out.normal = dG / dist;
        out.penetrationDepth = rSum - dist;
        return false;
    }
    // The smooth particles' overlap along the last normal (or the centre line) bounds the angular one.
    Vector3r n = warm && warm->valid ? warm->normal : dG;
    if (n.squaredNorm() > 0) {
        n.normalize();
        const Real g = a.smoothSupport(n) + b.smoothSupport(-n) - n.dot(dG);
        if (g < 0) {
            out.normal = n;
            out.penetrationDepth = g;
            if (warm) {
                warm->valid = true;
                warm->normal = n;
            }
            return false;
        }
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
    out.branch1 = out.contactPoint - p1.centroid;
    out.branch2 = out.contactPoint - p2.centroid;
    return r.depth > 0;
}

} // namespace pe
