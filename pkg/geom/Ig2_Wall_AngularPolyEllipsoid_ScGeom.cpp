#include "geom/Ig2_Wall_AngularPolyEllipsoid_ScGeom.hpp"

#include "geom/AngularContactPatch.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

namespace pe {

bool Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(const Wall& wall, const AngularPolyEllipsoid& shape,
                                              const Pose& pose, ScGeom& geom, int* warmVertex,
                                              ContactPointRule rule) {
    const int ax = wall.axis;
    const PosedAngularPolyEllipsoid p(shape, pose.centre, pose.ori);
    const Vector3r e = Vector3r::Unit(ax);
    const int warm = warmVertex ? *warmVertex : -1;
    // Lowest vertex along +e (facing the positive side) and highest (facing the negative side).
    const int iPlus = wall.sense == -1 ? -1 : p.support(-e, warm);
    const int iMinus = wall.sense == 1 ? -1 : p.support(e, warm);
    const Real depthPlus = iPlus < 0 ? 0 : wall.position - p.vertex(iPlus)[ax];
    const Real depthMinus = iMinus < 0 ? 0 : p.vertex(iMinus)[ax] - wall.position;
    const bool plus = wall.sense == 1 || (wall.sense == 0 && depthPlus < depthMinus);
    const Real sign = plus ? 1 : -1;
    const int ib = plus ? iPlus : iMinus;
    if (warmVertex) *warmVertex = ib;
    const Vector3r n = sign * e;
    const Real depth = plus ? depthPlus : depthMinus;
    geom.normal = n;
    geom.penetrationDepth = depth;
    // The mid-plane n . x = c, halfway between the wall's plane and the lowest vertex.
    const Real c = sign * wall.position - depth / 2;
    const Vector3r xb = p.vertex(ib);
    const PatchCentroid patch = depth > 0 && rule == ContactPointRule::PatchCentroid
                                    ? boundarySectionCentroid(p, ib, n, c, nullptr, 0)
                                    : PatchCentroid{};
    geom.contactPoint = patch.valid ? patch.point : Vector3r(xb + (c - n.dot(xb)) * n);
    geom.patchArea = patch.valid ? patch.area : 0;
    geom.patchArea = patch.valid ? patch.area : 0;
    Vector3r origin = Vector3r::Zero();
    origin[ax] = wall.position;
    geom.branch1 = geom.contactPoint - origin;
    geom.branch2 = geom.contactPoint - pose.centroid;
    geom.converged = true;
    geom.iterations = 0;
    return depth >= 0;
}

} // namespace pe
