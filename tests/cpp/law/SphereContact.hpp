#pragma once
// Test helper: YADE's sphere contact geometries (Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, the
// face case of Ig2_Facet_Sphere_ScGeom) written out from their definitions, in YADE's operation order,
// so the law can be driven exactly as YADE drives it.
#include "geom/ScGeom.hpp"

#include <cmath>

namespace pe::test {

inline ScGeom sphereSphereGeom(const Vector3r& x1, Real r1, const Vector3r& x2, Real r2) {
    ScGeom g;
    Vector3r n = x2 - x1;
    const Real d = n.norm();
    n /= d;
    g.penetrationDepth = r1 + r2 - d;
    g.contactPoint = x1 + (r1 - 0.5 * g.penetrationDepth) * n;
    g.normal = n;
    g.branch1 = g.contactPoint - x1;
    g.branch2 = g.contactPoint - x2;
    return g;
}

// Wall through wallPos normal to axis, seen from both sides (sense 0); contact point: the sphere
// centre projected onto the wall.
inline ScGeom wallSphereGeom(const Vector3r& wallPos, int axis, const Vector3r& x2, Real r) {
    ScGeom g;
    const Real dist = x2[axis] - wallPos[axis];
    g.contactPoint = x2;
    g.contactPoint[axis] = wallPos[axis];
    g.normal = Vector3r::Zero();
    g.normal[axis] = dist > 0 ? 1. : -1.;
    g.penetrationDepth = -(std::abs(dist) - r);
    g.branch1 = g.contactPoint - wallPos;
    g.branch2 = g.contactPoint - x2;
    return g;
}

// Facet face contact (the sphere centre projects inside the facet), facet plane through planePoint with
// unit normal planeNormal; facetPos is the facet body's position (for branch1).
inline ScGeom facetFaceSphereGeom(const Vector3r& facetPos, const Vector3r& planePoint, Vector3r planeNormal,
                                  const Vector3r& x2, Real r) {
    ScGeom g;
    Real L = planeNormal.dot(x2 - planePoint);
    if (L < 0) {
        planeNormal = -planeNormal;
        L = -L;
    }
    g.penetrationDepth = r - L;
    g.normal = planeNormal;
    g.contactPoint = x2 - (r - 0.5 * g.penetrationDepth) * g.normal;
    g.branch1 = g.contactPoint - facetPos;
    g.branch2 = g.contactPoint - x2;
    return g;
}

} // namespace pe::test
