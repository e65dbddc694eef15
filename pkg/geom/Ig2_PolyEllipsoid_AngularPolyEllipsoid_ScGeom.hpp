#pragma once
// Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom: contact geometry of a smooth poly-ellipsoid A (body 1)
// and an angular one B (body 2), with ScGeom's meaning (normal unit from body 1 to body 2, depth > 0
// overlapping, contact point midway across the overlap, branches from the centroids); goSwapped takes
// the angular particle as body 1.
//
// Depth and normal are the minimum translation distance: the minimum over unit n of the overlap
//     g(n) = h_A(n) + h_B(-n) - n . (c_B - c_A) = max_j phi_j(n),   phi_j(n) = h_A(n) - n . y_j,
// with y_j B's vertices relative to A's centre: phi_j is the support gap of the point y_j against A
// (PointDistance.hpp), and g equals phi_j on the normal cone C_j = {n : n . (y_k - y_j) >= 0 for the
// neighbours k of j} (the directions along which -n's support vertex of B is j). So the minimum of g is
// the least, over B's features, of: phi_j's minimum inside C_j (a vertex of B on A's surface), phi_j's
// minimum on the arc shared by C_j and C_k (an edge of B on A's surface: a great-circle arc between
// the two faces' normals), and g at a face's normal (a face of B on A's surface: closed form). These
// are the Minkowski difference's boundary pieces: A's surface translated by a vertex, swept along an
// edge, and a flat patch per face.
//
// Method: an active-set walk on B's normal fan. Each state is one feature; its sub-problem is solved
// by Newton with the exact Hessian of h_A (minimizeSupportGap in the cone, minimizeSupportGapOnArc on
// the arc); the feature changes when the sub-problem's minimum is on its boundary and the first-order
// condition says g decreases beyond it:
//  - vertex j: a minimum inside C_j is a local minimum of g. One on C_j's boundary goes to that edge.
//  - edge (j, k): at an interior minimum of the arc, the derivative of g leaving the arc is
//    mu = e . (s_A(n) - y_j) into C_j and L - mu into C_k (e the unit edge, L its length); 0 <= mu <= L
//    is a local minimum (the witness s_A(n) - g n lies on the edge); mu < 0 goes to vertex j, mu > L
//    to k. A minimum at an end of the arc goes to that face.
//  - face f: n = minus its outward normal; 0 is in the subdifferential exactly when A's support point
//    projects into the triangle (barycentric coordinates >= 0): a local minimum. Otherwise the
//    steepest descent leaves towards the triangle's point nearest that projection: its edge, or its
//    vertex.
// Every move lowers g. A vertex may come again lower (its cone solve stops at the first boundary point
// it meets, and the arc's minimum may send the walk back inside) and is solved again from there; a
// feature that comes again with no lower g (by 1e-13 of the size) ends the walk at the lowest point
// found: rounding ties it with the feature that sent the walk there. Each answer is a KKT point of g:
// depth and normal to the sub-solvers' accuracy (Newton steps below 1e-11 rad).
// Why not GJK/EPA: GJK on the smooth support mapping converges only linearly near a curved closest
// point, and EPA needs a polytope; the walk serves overlap and separation alike (min g < 0 is minus
// the distance) and converges quadratically in each feature.
// Start: the warm normal and vertex of the pair's last step; cold, the MTD (ConvexPolytopeMtd.hpp) of
// B and the AngularPolyEllipsoid of level standInLevel inscribed in A, whose normal is within the
// stand-in's chordal error of the answer. Deep overlaps have rival local minima whose values can differ
// by less than that error (seen at depths of 0.05..0.3 of the least semi-axis on 10:1 shapes): a cold
// answer deeper than deepOverlap is walked again from the deepStarts lowest of 64 fixed directions
// (0.3 rad from each other and from the minima found), the least minimum kept.
// The contact point is the witnesses' midpoint s_A(n) - (g/2) n: A's support point is unique and
// continuous in n, so a face of B resting on A keeps a continuous point (the patch-centroid rule of the
// angular pairs exists for face-face contacts, which a smooth particle has not), and the force acts
// where the depth's gradient does (energy-consistent).
// Rejections that cost no walk: bounding spheres apart; g < 0 along the warm normal (or the centre
// line) with B's circumscribing smooth support (an upper bound of its own), then with B's own.
// Failure modes, each reported as ScGeom::converged = false and never a contact: a sub-solver that did
// not converge; more than maxFeatureSteps moves (in any of the walks). The walk finds a *local*
// minimum: the cold start trusts the stand-in's normal, or for deep overlaps one of the extra starts, to
// lie in the global minimum's basin (tested against a brute-force search in tests/cpp/geom); a warm
// start follows the minimum it had, as the smooth pair's does. A normal at a vertex contact deep inside
// A near A's focal surface (phi_j's Hessian singular) is ill-conditioned; the depth is not.
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct AngularSmoothParams {
    int standInLevel = 3;          // level of A's inscribed polytope for a cold start (0..4)
    int maxFeatureSteps = 64;      // feature changes of the walk
    Real deepOverlap = 0.02;       // a cold answer deeper than this (of the least semi-axis) is deep...
    int deepStarts = 6;            // ...and gets walks from this many more starts (at most 7)
    bool stopWhenSeparated = true; // end at the first n with g(n) < 0 (minus a lower bound of the gap);
                                   // false: walk on to minus the distance
};

// The feature of B the answer touches A with.
enum class AngularFeature { Vertex, Edge, Face };

struct SmoothAngularMtd {
    Real depth = 0;                      // min g: > 0 penetration, < 0 minus the distance [length]
    Vector3r normal = Vector3r::UnitX(); // unit, world, from A to B
    Vector3r witnessA = Vector3r::Zero(), witnessB = Vector3r::Zero(); // world: A's support point, and
                                                                       // witnessA - depth normal
    AngularFeature feature = AngularFeature::Vertex;
    int vertices[3] = {-1, -1, -1}; // B's vertices of the feature
    bool separated = false;         // stopped at a g(n) < 0 (stopWhenSeparated) before the minimum
    int steps = 0;                  // feature changes
    int iterations = 0;             // Newton iterations of the sub-solvers
    bool converged = false;
};

// The minimum of g from a start (warm may be nullptr or invalid: cold). warm is not written.
SmoothAngularMtd smoothAngularMtd(const PolyEllipsoid& a, const Pose& pa, const AngularPolyEllipsoid& b,
                                  const Pose& pb, const AngularContactWarm* warm,
                                  const AngularSmoothParams& prm);

struct Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom {
    // True when the bodies overlap (penetrationDepth > 0, out fully filled). False when separated
    // (out.penetrationDepth < 0 minus a lower bound of the gap, out.normal a separating direction) or
    // not converged (out.converged = false). warm (may be nullptr) is read and updated: its normal and
    // vertex[1] (B's support vertex; vertex[0] is -1).
    static bool go(const PolyEllipsoid& s1, const Pose& p1, const AngularPolyEllipsoid& s2, const Pose& p2,
                   AngularContactWarm* warm, const AngularSmoothParams& prm, ScGeom& out);
    static bool go(const PolyEllipsoid& s1, const Pose& p1, const AngularPolyEllipsoid& s2, const Pose& p2,
                   AngularContactWarm* warm, ScGeom& out) {
        return go(s1, p1, s2, p2, warm, AngularSmoothParams{}, out);
    }
    // The angular particle as body 1: the same contact with the normal reversed and the branches
    // exchanged; warm holds the normal from body 1 to body 2 and vertex[0] the angular vertex.
    static bool goSwapped(const AngularPolyEllipsoid& s1, const Pose& p1, const PolyEllipsoid& s2,
                          const Pose& p2, AngularContactWarm* warm, const AngularSmoothParams& prm,
                          ScGeom& out);
};

} // namespace pe
