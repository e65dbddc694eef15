#pragma once
// Angular poly-ellipsoid against a YADE Facet (radius 0) or PFacet (the triangle swept by a ball of
// radius r); body 1 = facet, body 2 = particle.
//
// Depth and normal: the MTD of the triangle and the polytope (ConvexPolytopeMtd.hpp; the triangle
// minus the particle is a full polytope, so GJK and EPA apply unchanged) plus r: exact for the swept
// body too, since sweeping by a ball adds r to every support value. Contact point: the patch rule on
// the mid-plane halfway between the swept triangle's top (its highest vertex + r) and the particle's
// lowest vertex along n: the centroid of the particle's section clipped by the triangle projected on
// that plane (AngularContactPatch.hpp), so a face resting on the facet gets the centre of the face
// and triangle's overlap. For a PFacet the swept body's section is the triangle grown by a rim of
// width below sqrt(r depth), which the clip leaves out (the point moves by a fraction of that rim).
// Where the clipped section has no area the witnesses' midpoint, moved by r/2 along n.
// A thin facet pushed more than halfway through gets the normal of the nearer side, as the MTD does
// (YADE's facets are two-sided). The mesh rule of the smooth particle (FacetContacts.hpp: one contact
// per shared edge or vertex) is not applied here. Failure modes: ConvexPolytopeMtd's (converged = false).
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "shape/Boundaries.hpp"

namespace pe {

struct Ig2_Facet_AngularPolyEllipsoid_ScGeom {
    // As the angular pair's go; facetBodyPos (the facet body's position) is where branch1 is measured
    // from. The triangle must not be degenerate (unchecked here).
    // prm.contactPoint WitnessMidpoint: the witnesses' midpoint, moved by r/2 along n, always.
    static bool go(const Facet& facet, const Vector3r& facetBodyPos, const AngularPolyEllipsoid& shape,
                   const Pose& pose, AngularContactWarm* warm, const PolytopeMtdParams& prm, ScGeom& out);
    static bool go(const Facet& facet, const Vector3r& facetBodyPos, const AngularPolyEllipsoid& shape,
                   const Pose& pose, AngularContactWarm* warm, ScGeom& out) {
        return go(facet, facetBodyPos, shape, pose, warm, PolytopeMtdParams{}, out);
    }
};

} // namespace pe
