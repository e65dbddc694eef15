#pragma once
// Exact-to-rounding reference for the minimum translation distance of two convex polytopes (for
// tests/cpp/geom/test_ConvexPolytopeMtd.cpp and scripts/bench/bench_polytope_mtd.cpp; needs CGAL).
//
// The Minkowski difference A - B is CGAL's convex hull (exact predicates) of all vertex differences
// a - b (taken in double, as the solver takes them; for large pairs only those that can be its
// vertices, MinkowskiVertexFilter.hpp). The origin inside: the depth is the least
// distance from it to a facet plane, the normal that facet's outward normal. Outside: minus the
// distance from the origin to the hull (the nearest facet triangle), the normal pointing from the
// hull to the origin. Planes of the facets that decide are computed in exact rational arithmetic
// and rounded once, so sliver triangles of a triangulated coplanar facet do not spoil the normal.
// Every facet within tieMargin of the least gives a candidate normal: where two facets tie, the
// solver may return either.
#include "base/Types.hpp"
#include "verification/MinkowskiVertexFilter.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pe::reference {

struct PolytopeMtdRef {
    Real depth = 0;                // > 0 penetration, < 0 minus the distance
    std::vector<Vector3r> normals; // the candidate normals, body 1 to body 2
    bool normalComparable = true;  // false: separated through a hull edge or vertex at a distance so
                                   // small that the direction to it is not resolved in double
    int facets = 0;
};

namespace detail {
using Ld = long double;
using V3l = Eigen::Matrix<Ld, 3, 1>;

// Closest point of triangle abc to the origin (Ericson's regions); interior = in the face's region.
inline V3l closestOnTriangle(const V3l& a, const V3l& b, const V3l& c, bool& interior) {
    interior = false;
    const V3l ab = b - a, ac = c - a;
    const Ld d1 = -ab.dot(a), d2 = -ac.dot(a);
    if (d1 <= 0 && d2 <= 0) return a;
    const Ld d3 = -ab.dot(b), d4 = -ac.dot(b);
    if (d3 >= 0 && d4 <= d3) return b;
    const Ld vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    const Ld d5 = -ab.dot(c), d6 = -ac.dot(c);
    if (d6 >= 0 && d5 <= d6) return c;
    const Ld vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    const Ld va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    interior = true;
    const Ld s = va + vb + vc;
    return a + ab * (vb / s) + ac * (vc / s);
}

// Outward unit normal and plane offset (n . x = d) of the triangle pqr, from exact rationals.
inline void exactPlane(const Vector3r& p, const Vector3r& q, const Vector3r& r, const V3l& outward, V3l& n,
                       Ld& d) {
    using Q = CGAL::Exact_rational;
    const Q e1[3] = {Q(q.x()) - Q(p.x()), Q(q.y()) - Q(p.y()), Q(q.z()) - Q(p.z())};
    const Q e2[3] = {Q(r.x()) - Q(p.x()), Q(r.y()) - Q(p.y()), Q(r.z()) - Q(p.z())};
    const Q m[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                    e1[0] * e2[1] - e1[1] * e2[0]};
    const Q dq = m[0] * Q(p.x()) + m[1] * Q(p.y()) + m[2] * Q(p.z());
    // Scale by the largest component before rounding, so that the rounded ratios keep 53 bits.
    Q big = CGAL::abs(m[0]);
    for (int k = 1; k < 3; ++k)
        if (CGAL::abs(m[k]) > big) big = CGAL::abs(m[k]);
    V3l ml(CGAL::to_double(m[0] / big), CGAL::to_double(m[1] / big), CGAL::to_double(m[2] / big));
    const Ld len = ml.norm();
    n = ml / len;
    d = Ld(CGAL::to_double(dq / big)) / len;
    if (n.dot(outward) < 0) {
        n = -n;
        d = -d;
    }
}
} // namespace detail

// Above this many vertex differences (levels 3 and 4 of the angular mesh: 66,564 and 1,052,676) the
// hull is taken of MinkowskiVertexFilter.hpp's candidates, a superset of its vertices: the same hull.
constexpr std::size_t minkowskiFilterAbove = 20000;

inline PolytopeMtdRef polytopeMtdReference(const std::vector<Vector3r>& A, const std::vector<Vector3r>& B,
                                           Real tieMargin, Real size) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using detail::Ld;
    using detail::V3l;
    std::vector<K::Point_3> pts;
    if (A.size() * B.size() > minkowskiFilterAbove && std::min(A.size(), B.size()) >= 64) {
        for (const Vector3r& w : minkowskiVertexCandidates(A, B))
            pts.emplace_back(w.x(), w.y(), w.z());
    } else {
        pts.reserve(A.size() * B.size());
        for (const auto& a : A)
            for (const auto& b : B) {
                const Vector3r w = a - b;
                pts.emplace_back(w.x(), w.y(), w.z());
            }
    }
    CGAL::Surface_mesh<K::Point_3> hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    V3l centroid = V3l::Zero();
    for (auto v : hull.vertices()) {
        const auto& p = hull.point(v);
        centroid += V3l(p.x(), p.y(), p.z());
    }
    centroid /= Ld(hull.number_of_vertices());
    struct Facet {
        Vector3r p[3];
        V3l n; // outward unit normal (long double screening value)
        Ld d;  // plane offset: the origin's depth below the plane
    };
    std::vector<Facet> facets;
    for (auto f : hull.faces()) {
        Facet F;
        int k = 0;
        for (auto v : hull.vertices_around_face(hull.halfedge(f))) {
            const auto& p = hull.point(v);
            F.p[k++] = Vector3r(p.x(), p.y(), p.z());
        }
        const V3l p0 = F.p[0].cast<Ld>();
        V3l m = (F.p[1].cast<Ld>() - p0).cross(F.p[2].cast<Ld>() - p0);
        if (m.dot(p0 - centroid) < 0) m = -m;
        F.n = m.normalized();
        F.d = F.n.dot(p0);
        facets.push_back(F);
    }
    PolytopeMtdRef r;
    r.facets = int(facets.size());
    Ld minD = std::numeric_limits<Ld>::infinity();
    for (const auto& F : facets)
        minD = std::min(minD, F.d);
    // Screened in long double; the facets near the least are redone exactly.
    const Ld screen = 1e-9L * size + Ld(tieMargin);
    std::vector<std::pair<Ld, V3l>> exact; // (d, n) of those facets
    for (const auto& F : facets) {
        if (F.d > minD + screen) continue;
        V3l n;
        Ld d;
        detail::exactPlane(F.p[0], F.p[1], F.p[2], F.n, n, d);
        exact.push_back({d, n});
    }
    Ld exactMin = std::numeric_limits<Ld>::infinity();
    for (const auto& e : exact)
        exactMin = std::min(exactMin, e.first);
    if (exactMin >= 0) {
        r.depth = Real(exactMin);
        for (const auto& e : exact)
            if (e.first <= exactMin + Ld(tieMargin)) r.normals.push_back(e.second.cast<Real>());
        return r;
    }
    // Outside: the nearest facet triangle.
    struct Near {
        Ld dist;
        V3l z;
        bool interior;
        const Facet* f;
    };
    std::vector<Near> near;
    Ld best = std::numeric_limits<Ld>::infinity();
    for (const auto& F : facets) {
        bool interior;
        const V3l z =
            detail::closestOnTriangle(F.p[0].cast<Ld>(), F.p[1].cast<Ld>(), F.p[2].cast<Ld>(), interior);
        near.push_back({z.norm(), z, interior, &F});
        best = std::min(best, z.norm());
    }
    r.depth = -Real(best);
    bool anyInterior = false;
    for (const auto& c : near) {
        if (c.dist > best + Ld(tieMargin)) continue;
        if (c.interior) {
            V3l n;
            Ld d;
            detail::exactPlane(c.f->p[0], c.f->p[1], c.f->p[2], c.f->n, n, d);
            // The outward normal of the nearest facet points to the origin: body 1 to body 2.
            r.normals.push_back(n.cast<Real>());
            anyInterior = true;
        } else {
            r.normals.push_back((-c.z / c.dist).cast<Real>());
        }
    }
    r.normalComparable = anyInterior || best > 1e-6L * size;
    return r;
}

} // namespace pe::reference
