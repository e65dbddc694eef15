#pragma once
// The contact point rule for two overlapping convex polytopes: the area centroid of the contact
// patch, taken as the intersection of the two bodies' sections by the plane P normal to the contact
// normal n and halfway between their supporting planes (A's highest vertex along n and B's lowest;
// depth > 0 puts P inside both).
//
// Why this rule: each section is a convex polygon that moves continuously with the bodies' poses
// (P cuts both interiors), so does their intersection and its centroid. A box resting on a box gets
// the centre of the overlap rectangle whatever the depth; tilting the top box moves the point
// smoothly towards the edge it rocks on (a wedge-shaped overlap), never jumps to a corner. For a
// vertex or an edge poking into a face the patch is a small polygon around the poke.
//
// Sections are collected by walking the vertex graph from the supporting vertex over the cap above P
// (only the vertices near the contact for a shallow one), each edge leaving the cap giving one
// section vertex. Failure modes, reported as valid == false (the caller then keeps the witness
// midpoint): a cap or section larger than the fixed buffers (maxCapVertices, maxSectionPoints), or
// an empty or zero-area intersection (depth at rounding level: the patch has no area to average).
#include "base/Types.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>

namespace pe {

struct PatchCentroid {
    bool valid = false;
    Vector3r point = Vector3r::Zero(); // world [length]
    Real area = 0;                     // [length^2]
};

namespace detail {

constexpr int maxCapVertices = 1024;
constexpr int maxSectionPoints = 1024;

// Hull of each point set, their intersection, its area and centroid (2-D, in P's frame). The point
// arrays are reordered. Returns false for an empty or zero-area intersection.
bool sectionsCentroid(Eigen::Vector2d* pa, int na, Eigen::Vector2d* pb, int nb, Eigen::Vector2d& centroid,
                      Real& area);

// Unit u, v with (u, v, n) right-handed, chosen from n alone (the same n gives the same frame).
void planeFrame(const Vector3r& n, Vector3r& u, Vector3r& v);

// Section of polytope p by {x: sign (n . x - c) = 0}, seen from the side sign (n . x - c) > 0 where
// vertex start lies. Points in the frame (o; u, v). Returns their count, or -1 when a buffer is full.
template <class P>
int section(const P& p, int start, const Vector3r& n, Real c, Real sign, const Vector3r& o, const Vector3r& u,
            const Vector3r& v, Eigen::Vector2d* out) {
    std::array<int, maxCapVertices> stack;
    std::array<int, 2 * maxCapVertices> seen; // open addressing, power-of-two size
    seen.fill(-1);
    const auto mark = [&seen](int i) { // true if i was not yet marked
        std::uint32_t h = (std::uint32_t(i) * 2654435761u) & (seen.size() - 1);
        while (seen[h] != -1) {
            if (seen[h] == i) return false;
            h = (h + 1) & (seen.size() - 1);
        }
        seen[h] = i;
        return true;
    };
    int top = 0, count = 0, marked = 1;
    mark(start);
    stack[top++] = start;
    while (top > 0) {
        const int i = stack[--top];
        const Vector3r xi = p.vertex(i);
        const Real si = sign * (n.dot(xi) - c);
        for (const int* j = p.neighboursBegin(i); j != p.neighboursEnd(i); ++j) {
            const Vector3r xj = p.vertex(*j);
            const Real sj = sign * (n.dot(xj) - c);
            if (sj > 0) {
                if (mark(*j)) {
                    if (++marked > maxCapVertices) return -1;
                    stack[top++] = *j;
                }
                continue;
            }
            if (count == maxSectionPoints) return -1;
            // si > 0 >= sj: the edge leaves the cap; sj == 0 gives xj itself.
            const Vector3r x = xi + (xj - xi) * (si / (si - sj)) - o;
            out[count++] = Eigen::Vector2d(u.dot(x), v.dot(x));
        }
    }
    return count;
}

} // namespace detail

// ia: a vertex of A maximising n . x, ib: one of B minimising it (the solver's last supports).
template <class P1, class P2>
PatchCentroid contactPatchCentroid(const P1& a, const P2& b, const Vector3r& n, int ia, int ib) {
    PatchCentroid r;
    const Vector3r xa = a.vertex(ia), xb = b.vertex(ib);
    const Real c = (n.dot(xa) + n.dot(xb)) / 2;
    if (!(n.dot(xa) > c && n.dot(xb) < c)) return r;
    Vector3r u, v;
    detail::planeFrame(n, u, v);
    const Vector3r o = (xa + xb) / 2;
    std::array<Eigen::Vector2d, detail::maxSectionPoints> pa, pb;
    const int na = detail::section(a, ia, n, c, 1, o, u, v, pa.data());
    const int nb = detail::section(b, ib, n, c, -1, o, u, v, pb.data());
    if (na < 3 || nb < 3) return r;
    Eigen::Vector2d centroid;
    if (!detail::sectionsCentroid(pa.data(), na, pb.data(), nb, centroid, r.area)) return r;
    // o's own offset from P along n is removed: the point lies on P.
    r.point = o + centroid.x() * u + centroid.y() * v + (c - n.dot(o)) * n;
    r.valid = true;
    return r;
}

} // namespace pe
