#pragma once
// Poly-ellipsoid against a YADE Facet (radius 0) or PFacet (radius > 0: the triangle swept by a
// ball). Body 1 = facet, body 2 = particle, as Ig2_Facet_Sphere_ScGeom.
//
// Face contact (closed form, exact) when the particle's deepest point along the face normal on its
// side (+-N, the smaller overlap) lies over the triangle: the mesh's contact, so that it hands over
// between neighbours with equal depth and normal. Otherwise the overlap along n,
// g(n) = h_tri(n) + r + h_pe(-n) - n.c_pe, is minimised over unit n. h_tri is linear on the normal
// cone of each triangle feature, so the minimum is the least of
//   - the two face normals +-N;
//   - for each edge, the minimum over the half circle of normals orthogonal to it on its outer side
//     (support gap of a line, geom/PointDistance.hpp: bounded Newton from the least of 9 samples);
//   - for each vertex, the minimum over its normal cone n.(v_k - v_i) >= 0 (support gap of the
//     point: Newton kept inside the cone, from the least of a grid of 21 starts).
// Edge and vertex cones that cannot beat the best face are skipped by the bound g(n) >= r + n.(p-q)
// (q a particle point: the deepest point of the face +N on the upper half of a cone, of -N on the
// lower half). The feature of the minimum is returned for the mesh rule of geom/FacetContacts.hpp,
// which the engine applies to all facet contacts of one particle (no double contact on shared
// edges and vertices, continuous force across them).
// Failure mode as the box: a feature buried deeper than the particle's local radius of curvature
// may show several local minima; measured: 1 of 131 random contacts deeper than half the smallest
// semi-axis missed the global minimum, none shallower. With a sphere this is YADE's Ig2_Facet_Sphere_ScGeom
// (shrinkFactor 0): normal from the facet to the sphere, contactPoint in the middle of the overlap. The
// triangle must not be degenerate (the bindings check).
#include "geom/FacetContacts.hpp"
#include "geom/ScGeom.hpp"
#include "shape/Boundaries.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct Ig2_Facet_PolyEllipsoid_ScGeom {
    // facetBodyPos: the facet body's position (YADE's State.pos), from which branch1 is measured.
    // True when depth >= 0. geom is filled whenever the solver ran; when the particle's bounding
    // sphere misses the (swept) triangle it returns false at once with only penetrationDepth set,
    // to a negative upper bound. feature, if given, receives the feature of the minimum.
    // stopWhenSeparated: return as soon as some direction proves separation (a face normal or the
    // minimum over one edge or vertex cone with a negative value), with that value as a negative
    // upper bound of the signed distance, as the PE-PE functor does; a contact is the same bits
    // either way. Off, a separated pair gets its exact signed distance.
    // warmNormal (with stopWhenSeparated; unit, global, from the facet to the particle): the pair's
    // last normal, tried first. A pair still separated by it ends there (normal = warmNormal, depth =
    // g along it < 0), at the cost of one support function; otherwise the solve runs as without it,
    // so a contact is the same bits either way. (Most of a membrane's pairs sit beside an edge or a
    // vertex of their facet, apart: without it each costs an edge or vertex search every step.)
    // A sphere (all six semi-axes equal) takes goSphere, the general particle goGeneral.
    static bool go(const Facet& facet, const Vector3r& facetBodyPos, const PolyEllipsoid& shape,
                   const Pose& pose, ScGeom& geom, FacetFeature* feature = nullptr,
                   bool stopWhenSeparated = false, const Vector3r* warmNormal = nullptr);
    static bool goGeneral(const Facet& facet, const Vector3r& facetBodyPos, const PolyEllipsoid& shape,
                          const Pose& pose, ScGeom& geom, FacetFeature* feature, bool stopWhenSeparated,
                          const Vector3r* warmNormal);
    // The sphere's closed form: the triangle's point nearest the centre (face, edge or vertex, with
    // the general solver's face rule and tolerance, so that both report the same feature), depth
    // rho + r - distance, normal from that point to the centre. The exact signed distance whether or
    // not the pair touches; no iterations. Refuses (std::invalid_argument) a centre on the triangle's
    // plane inside it, where the normal's side is undefined: go() gives that case to goGeneral.
    static bool goSphere(const Facet& facet, const Vector3r& facetBodyPos, Real rho, const Pose& pose,
                         ScGeom& geom, FacetFeature* feature);
};

} // namespace pe
