#pragma once
// The patch contact point rule (PolytopeContactPatch.hpp) for an angular particle against a flat
// boundary: a wall (no section of its own: its half-space contains the particle's whole section) or
// a facet triangle (its section is the triangle projected on the mid-plane). The point is the area
// centroid of the particle's section by the mid-plane, clipped by the boundary's, so a particle
// resting on a face gets the face patch's centre, and it moves continuously as the particle rocks
// from face to edge (no torque spike), unlike the deepest vertex, which jumps between the face's
// corners. Failure mode as contactPatchCentroid: valid == false when the section has no area (depth at
// rounding level) or overflows the fixed buffers; the caller then keeps its own point.
#include "geom/PolytopeContactPatch.hpp"

namespace pe {

// b's section by the plane n . x = c on the side n . x < c of vertex ib (which must lie there),
// clipped by the polygon clip[0..nClip) projected on the plane (nullptr: no clipping).
template <class P>
PatchCentroid boundarySectionCentroid(const P& b, int ib, const Vector3r& n, Real c, const Vector3r* clip,
                                      int nClip) {
    PatchCentroid r;
    const Vector3r o = b.vertex(ib);
    if (!(n.dot(o) < c)) return r;
    Vector3r u, v;
    detail::planeFrame(n, u, v);
    std::array<Eigen::Vector2d, detail::maxSectionPoints> pa, pb;
    const int nb = detail::section(b, ib, n, c, -1, o, u, v, pb.data());
    if (nb < 3) return r;
    int na = nb;
    if (clip) {
        na = nClip;
        for (int k = 0; k < nClip; ++k)
            pa[k] = Eigen::Vector2d(u.dot(clip[k] - o), v.dot(clip[k] - o));
    } else {
        std::copy(pb.begin(), pb.begin() + nb, pa.begin());
    }
    Eigen::Vector2d centroid;
    if (!detail::sectionsCentroid(pa.data(), na, pb.data(), nb, centroid, r.area)) return r;
    r.point = o + centroid.x() * u + centroid.y() * v + (c - n.dot(o)) * n;
    r.valid = true;
    return r;
}

} // namespace pe
