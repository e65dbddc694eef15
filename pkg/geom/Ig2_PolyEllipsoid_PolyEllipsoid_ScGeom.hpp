#pragma once
// Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom: contact geometry of two poly-ellipsoids.
//
// Minimises the overlap g(n) = h1(n) + h2(-n) - n.(c2 - c1) over unit n (OverlapFunction.hpp): the
// minimum is the penetration depth, the minimiser the normal from body 1 to body 2.
//  - two spheres: YADE's Ig2_Sphere_Sphere_ScGeom formula, exactly;
//  - bounding spheres apart: rejected before any rotation is formed;
//  - warm start (the pair's previous normal, overlapping or separating): the sign of g there first,
//    before anything is normalised (a pair still separated by its last plane costs that one
//    evaluation), then Newton on the sphere from it (OverlapMinimiser.hpp), ended by the first
//    g(n) < 0 if any;
//  - cold start, or a warm start whose Newton did not converge: g at 13 candidate directions (the
//    centre line and both particles' six axis directions), Newton from the best coldStarts of them,
//    lowest minimum kept; deep overlaps (rival minima appear once the depth is a few % of the least
//    semi-axis) get deepStarts runs in all. One run suffices below deepOverlap: in 7e5 seeded
//    configurations of every class a second one never found a deeper minimum (by 1e-12 of the scale).
// Failure modes: Newton finds a local minimum; a warm start trusts that the pair moved little since its
// normal was found, and a cold start that one of the candidates lies in the global minimum's basin
// (tested against a brute-force search in tests/cpp/geom). A call that did not converge says so in
// ScGeom::converged and is never reported as a contact.
#include "geom/ScGeom.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct Ig2Params {
    Real tolerance = 1e-12;  // on the depth, relative to the smaller particle's least semi-axis [-]
    int maxIterations = 50;  // Newton iterations per start
    bool wantRadii = false;  // fill ScGeom::radii1/radii2 (principal radii of curvature)
    int coldStarts = 1;      // Newton runs from the best candidates of a cold start...
    int deepStarts = 6;      // ...and in all when the deepest overlap found exceeds deepOverlap:
    Real deepOverlap = 0.02; // deep overlaps (relative to the least semi-axis) have rival local minima [-]
};

class Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom {
  public:
    // True when the bodies overlap (penetrationDepth > 0, out fully filled). False when separated:
    // out.normal is then a separating direction (keep it as the next warm start) and
    // out.penetrationDepth <= 0 minus a lower bound of the gap; or when the solver did not converge
    // (out.converged = false). warmNormal (global, unit or not) may be nullptr for a cold start.
    static bool go(const PolyEllipsoid& s1, const Pose& p1, const PolyEllipsoid& s2, const Pose& p2,
                   const Vector3r* warmNormal, const Ig2Params& prm, ScGeom& out);
};

} // namespace pe
