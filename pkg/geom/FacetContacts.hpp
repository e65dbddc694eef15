#pragma once
// Facet contacts of one particle on a triangle mesh: which feature each one touches, and the rule
// that keeps one contact where neighbouring facets would each report the same one.
//
// Ig2_Facet_PolyEllipsoid_ScGeom gives each facet's own minimal separating contact. On a mesh a
// particle near a shared edge or vertex is then seen by several facets: the facet under its
// deepest point reports a face contact, its neighbours an edge or vertex contact on the shared
// feature (or, with the deepest point exactly on a coplanar shared edge, a second face contact).
// Rule (face > edge > vertex), applied by selectFacetContacts:
//   1. an edge contact is dropped if a facet that has that edge has a face contact;
//   2. a vertex contact is dropped if a facet that has that vertex has a face contact, or there is an
//      edge contact on an edge ending at that vertex;
//   3. of several edge contacts on one edge, or vertex contacts on one vertex, the deepest is kept
//      (the first of equals): where the facet under the deepest point reports the shared edge by
//      rounding (deepest point on it) its neighbour's edge contact is the shallower one;
//   4. of contacts whose normal is their facet's normal on coplanar facets sharing a vertex (the
//      deepest point on a shared edge or vertex of a flat patch) the first is kept.
//   5. an edge contact on an edge shared with another listed facet is dropped if its normal is not
//      on the arc between the two facets' normals (the mesh's normal cone there; for coplanar
//      facets the normal itself), and a vertex contact is dropped if all listed facets around the
//      vertex are coplanar and its normal is not theirs. This removes, on a fan of coplanar
//      facets, the tilted edge and vertex contacts of facets that do not neighbour the one under
//      the deepest point. Neighbours are looked for among the listed contacts only: a facet the
//      particle does not touch does not take part (the weak point of the rule).
// On a flat mesh this leaves exactly one contact whose depth and normal are those of the plane, so
// the force is continuous as a particle slides across edges and vertices and never doubled; on a
// convex ridge the face contact hands over continuously to the shared edge contact (both facets
// compute the same edge minimum there and rule 3 keeps one). A concave valley keeps both faces.
// Features are matched by vertex coordinates within tol [length] (mesh vertices of separate YADE
// facets are equal only to rounding).
#include "shape/Boundaries.hpp"

namespace pe {

struct FacetFeature {
    enum Type : int { Face = 0, Edge = 1, Vertex = 2 };
    Type type = Face;
    int index = 0; // Edge k: v[k] to v[(k+1)%3]; Vertex k: v[k]; 0 for Face
};

struct FacetContactRef {
    const Facet* facet;   // the facet's geometry (global vertices)
    FacetFeature feature; // as returned by Ig2_Facet_PolyEllipsoid_ScGeom
    Vector3r normal;      // the contact's unit normal
    Real depth;           // its penetrationDepth [length]
};

// keep[i] is set to whether contact i of one particle survives the rule above. O(count^2), no
// allocation; count is the number of facets one particle touches (a handful).
void selectFacetContacts(const FacetContactRef* contacts, int count, bool* keep, Real tol);

} // namespace pe
