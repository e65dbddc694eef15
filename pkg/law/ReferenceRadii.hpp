#pragma once
// The reference radii (ScGeom.radius1, radius2 = refR1, refR2) that YADE 2023.02a's Ig2 functors set,
// checked on the installed YADE (kn, ks of a resting contact) and in its sources. Body 1 is the
// non-sphere where there is one (YADE swaps the pair so that the sphere is body 2). These radii make
// kn, ks in Ip2_FrictMat_FrictMat_FrictPhys, are the lever arms of the avoidGranularRatcheting
// kinematics and, with Law2's default sphericalBodies = true, the lever arms of the torques.
//
//   Ig2_Sphere_Sphere_ScGeom   r1, r2            (pkg/dem/Ig2_Sphere_Sphere_ScGeom.cpp)
//   Ig2_Wall_Sphere_ScGeom     r, r              1e8 r, r if hertzian  (pkg/dem/Ig2_Facet_Sphere_ScGeom.cpp)
//   Ig2_Facet_Sphere_ScGeom    2 r, r            1e8 r, r if hertzian  (same file)
//   Ig2_Box_Sphere_ScGeom      r, r              (pkg/dem/Ig2_Box_Sphere_ScGeom.cpp)
//
// A poly-ellipsoid with all six semi-axes equal to r must use these with r its radius to reproduce
// YADE's sphere numbers. For a general poly-ellipsoid the recommended radius is its volume-equivalent
// radius (constant, orientation-free, exact in the sphere limit); the support-plane distances
// branch1 . n + depth/2 and -branch2 . n + depth/2 at contact creation are also exact in the sphere limit
// but freeze whatever orientation the pair met with. Either way, give non-spheres BranchVectors
// kinematics and sphericalBodies = false: the radii then only set the stiffness.
// Also from YADE's Law2 (pkg/dem/ElasticContactLaw.cpp): sphericalBodies = true uses these radii as
// torque lever arms in periodic and non-periodic scenes alike.
#include "base/Types.hpp"

namespace pe {

struct ReferenceRadii {
    Real radius1, radius2; // [length]
};

inline ReferenceRadii refRadiiSphereSphere(Real r1, Real r2) {
    return {r1, r2};
}
inline ReferenceRadii refRadiiWallSphere(Real r, bool hertzian = false) {
    return {hertzian ? 1e8 * r : r, r};
}
inline ReferenceRadii refRadiiFacetSphere(Real r, bool hertzian = false) {
    return {hertzian ? 1e8 * r : 2 * r, r};
}
inline ReferenceRadii refRadiiBoxSphere(Real r) {
    return {r, r};
}

} // namespace pe
