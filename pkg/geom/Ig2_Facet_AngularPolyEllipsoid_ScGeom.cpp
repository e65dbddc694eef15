#include "geom/Ig2_Facet_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/AngularContactPatch.hpp"
#include "geom/BoundaryPolytopes.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

#include <algorithm>

namespace pe {

bool Ig2_Facet_AngularPolyEllipsoid_ScGeom::go(const Facet& facet, const Vector3r& facetBodyPos,
                                               const AngularPolyEllipsoid& shape, const Pose& pose,
                                               AngularContactWarm* warm, const PolytopeMtdParams& prm,
                                               ScGeom& out) {
    const PosedAngularPolyEllipsoid b(shape, pose.centre, pose.ori);
    const PosedTriangle a(facet.v, b.radius());
    out.converged = true;
    out.iterations = 0;
    // Bounding spheres: the triangle's about its vertex mean, grown by the sweep radius.
    Real rA = 0;
    for (const auto& v : facet.v)
        rA = std::max(rA, (v - a.centre()).norm());
    const Vector3r dG = pose.centre - a.centre();
    const Real rSum = rA + facet.radius + b.radius();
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
    const Vector3r& n = r.normal;
    out.normal = n;
    out.penetrationDepth = r.depth + facet.radius;
    PatchCentroid patch;
    if (out.penetrationDepth > 0 && prm.contactPoint == ContactPointRule::PatchCentroid) {
        const int ia = r.warm.vertex[0], ib = r.warm.vertex[1];
        const Real c = (n.dot(a.vertex(ia)) + facet.radius + n.dot(b.vertex(ib))) / 2;
        patch = boundarySectionCentroid(b, ib, n, c, a.vertices(), 3);
    }
    out.contactPoint = patch.valid ? patch.point : Vector3r((r.witness1 + facet.radius * n + r.witness2) / 2);
    out.patchArea = patch.valid ? patch.area : 0;
    out.branch1 = out.contactPoint - facetBodyPos;
    out.branch2 = out.contactPoint - pose.centroid;
    return out.penetrationDepth > 0;
}

} // namespace pe
