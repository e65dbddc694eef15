#pragma once
// Minimum translation distance (MTD) of two convex polytopes A (body 1) and B (body 2): the shortest
// translation of B that brings them from overlap into touching (penetration depth, > 0) or, when they
// are apart, their distance (< 0), with its unit direction from body 1 to body 2 and a contact point.
//
// Method, on the Minkowski difference A - B (the CSO: its support along d is sA(d) - sB(-d)):
// - GJK (Gilbert, Johnson & Keerthi 1988; van den Bergen 1999) with Johnson's subalgorithm
//   (GjkSimplex.hpp), warm-started from the previous normal and support vertices. On polytopes it
//   ends after finitely many steps, when a support point brings nothing new: the final simplex is the
//   closest feature of A - B, so a separated pair gets its distance to rounding.
// - When the origin is in A - B: EPA (van den Bergen 2001, "Proximity queries and penetration depth
//   computation on 3D game objects", GDC) on fixed-capacity arrays with a binary heap of faces keyed
//   by their distance from the origin. A polytope's CSO is a polytope, so EPA too ends exactly, with
//   its closest face lying in the CSO facet that holds the MTD (the depth then is the overlap of A and
//   B along that face's normal, computed from the two support points).
// - Contact point (depth > 0): the area centroid of the contact patch, the intersection of A's and B's
//   sections by the plane normal to the MTD halfway between their supporting planes
//   (PolytopeContactPatch.hpp). Sections of convex bodies move continuously with the pose, so a box
//   resting on a box gets the centre of the overlap patch, and rocking it from face to edge moves the
//   point continuously (no torque spike), unlike the witness points of GJK/EPA, which jump between the
//   corners of a face-face contact. Separated pairs get the midpoint of the two closest points.
//
// Failure modes, each reported as converged == false (never a silent number): iteration limits;
// EPA's fixed capacities (maxEpaVertices, maxEpaFaces) exceeded; a horizon that does not close or a
// new face with the origin clearly outside it (rounding in very deep or very thin CSOs); a CSO that
// cannot be blown up to a tetrahedron (a flat polytope). A pair a hair apart (below ~1e-9 of the size)
// whose nearest point of A - B is on a hull edge or vertex has a direction -v/|v| that double does not
// resolve (its error, eps |w| / |v|, misses an edge's flat normal cone, and the certificate fails): a
// closest-feature finish moves it into that feature's normal cone (closestFeatureNormal in the .cpp),
// where any direction gives the distance to rounding; the normal is then one of that cone's, the depth
// exact. Only if that too fails does EPA get the pair, whose answer must then be confirmed by the
// distance to its face.
// Accuracy is to rounding of the world coordinates: far from the world origin (|pos| >> size) the vertex
// differences lose digits, as any world-frame method does. Where two CSO facets are equally near (symmetric
// placements) the normal is one of them, chosen by rounding; the depth is the same for both.
//
// Polytope interface (a template parameter, see PosedPolytope in ConvexPolytope.hpp):
//   Vector3r centre() const;                    a point inside, world frame
//   Real radius() const;                        size: largest vertex distance from centre [length]
//   int support(const Vector3r& d, int warm) const;   index of a vertex maximising d . x
//   Vector3r vertex(int i) const;               world vertex
//   const int* neighboursBegin(int i) const, neighboursEnd(int i) const;  vertices sharing an edge
#include "geom/GjkSimplex.hpp"
#include "geom/PolytopeContactPatch.hpp"

#include <array>

namespace pe {

enum class ContactPointRule { PatchCentroid, WitnessMidpoint };

struct PolytopeMtdParams {
    Real tolerance = 1e-13; // on depth and distance, relative to the smaller polytope's radius
    int maxGjkIterations = 128;
    int maxEpaIterations = 128;
    // The contact point of an overlap: the patch centroid (above), or the midpoint of the witness
    // points, where the gradient of the depth acts (the force then does no work over a cycle; a face
    // resting on a face gets one of its corners).
    ContactPointRule contactPoint = ContactPointRule::PatchCentroid;
};

// What the next call on the same pair starts from (the previous step's answer).
struct PolytopeMtdWarm {
    bool valid = false;
    Vector3r normal = Vector3r::UnitX();  // last normal, body 1 to body 2
    std::array<int, 2> vertex = {-1, -1}; // last support vertices of A (along normal) and B (against)
};

struct PolytopeMtd {
    bool touching = false;                    // depth >= 0
    Real depth = 0;                           // > 0 penetration, < 0 minus the distance [length]
    Vector3r normal = Vector3r::UnitX();      // unit, from body 1 to body 2
    Vector3r contactPoint = Vector3r::Zero(); // world [length]
    ContactPointRule rule = ContactPointRule::WitnessMidpoint;
    Real patchArea = 0; // area of the contact patch (PatchCentroid) [length^2]
    Vector3r witness1 = Vector3r::Zero(),
             witness2 = Vector3r::Zero(); // closest points (separated) or EPA's witnesses (overlap), world
    int gjkIterations = 0, epaIterations = 0;
    int iterations = 0; // gjkIterations + epaIterations
    bool converged = false;
    PolytopeMtdWarm warm; // hand to the next call on this pair
};

namespace detail {
// A - B's support, type-erased so that GJK and EPA are compiled once (ConvexPolytopeMtd.cpp).
struct CsoSupport {
    const void* a;
    const void* b;
    void (*fn)(CsoSupport& self, const Vector3r& d, CsoVertex& out);
    int hintA, hintB; // warm vertex indices, updated as supports are found
    void operator()(const Vector3r& d, CsoVertex& out) { fn(*this, d, out); }
};

// Depth, normal, witnesses, iterations, convergence; the contact point is left to the caller.
PolytopeMtd solveMtd(CsoSupport& cso, const Vector3r& centreA, const Vector3r& centreB, Real scale,
                     const PolytopeMtdParams& prm, const PolytopeMtdWarm* warm);

template <class P1, class P2> void csoSupport(CsoSupport& s, const Vector3r& d, CsoVertex& out) {
    const auto& a = *static_cast<const P1*>(s.a);
    const auto& b = *static_cast<const P2*>(s.b);
    out.ia = s.hintA = a.support(d, s.hintA);
    out.ib = s.hintB = b.support(-d, s.hintB);
    out.a = a.vertex(out.ia);
    out.b = b.vertex(out.ib);
    out.w = out.a - out.b;
}
} // namespace detail

template <class P1, class P2>
PolytopeMtd convexPolytopeMtd(const P1& a, const P2& b, const PolytopeMtdParams& prm = {},
                              const PolytopeMtdWarm* warm = nullptr) {
    detail::CsoSupport cso{&a, &b, &detail::csoSupport<P1, P2>, -1, -1};
    if (warm && warm->valid) {
        cso.hintA = warm->vertex[0];
        cso.hintB = warm->vertex[1];
    }
    PolytopeMtd r =
        detail::solveMtd(cso, a.centre(), b.centre(), std::min(a.radius(), b.radius()), prm, warm);
    r.contactPoint = (r.witness1 + r.witness2) / 2;
    r.rule = ContactPointRule::WitnessMidpoint;
    if (prm.contactPoint == ContactPointRule::PatchCentroid && r.converged && r.depth > 0) {
        const PatchCentroid p = contactPatchCentroid(a, b, r.normal, r.warm.vertex[0], r.warm.vertex[1]);
        if (p.valid) {
            r.contactPoint = p.point;
            r.patchArea = p.area;
            r.rule = ContactPointRule::PatchCentroid;
        }
    }
    return r;
}

} // namespace pe
