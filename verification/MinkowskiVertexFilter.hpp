#pragma once
// The vertex differences a_i - b_j that can be vertices of the Minkowski difference A - B of two
// convex polytopes: a superset of its vertices, so that the convex hull of the kept points is the
// hull of all |A| |B| differences (for PolytopeMtdReference.hpp, where a level-4 pair has a million
// of them and their hull takes seconds; the kept ones are a few per cent).
//
// Why it is exact: w = a_i - b_j is a vertex of A - B only if one direction n makes a_i the support
// of A and b_j the support of B in -n, i.e. n lies in both the normal cone N_A(a_i) and -N_B(b_j).
// Each vertex's normal cone (spanned by the normals of the hull faces around it) lies inside the
// spherical cap centred on the normalised sum of those normals whose angular radius reaches the
// farthest of them (a cap under a hemisphere is convex on the sphere). Two caps that do not meet
// rule the pair out; a cap of a hemisphere or more rules nothing out. A point of A that is not a
// hull vertex is no part of any vertex of A - B.
//
// Failure modes: none that drop a vertex; flat or tiny inputs (a facet, a box's 8 corners) are
// passed through whole by the caller, which filters only large pairs of solid polytopes.
#include "base/Types.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace pe::reference {

namespace detail {

struct NormalCap {
    Eigen::Matrix<long double, 3, 1> centre;
    long double radius; // [rad]; >= pi/2: the cap rules nothing out
};

// One cap per input point, in input order; a point that is not a vertex of the hull gets none
// (radius < 0).
inline std::vector<NormalCap> normalCaps(const std::vector<Vector3r>& P) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using V3l = Eigen::Matrix<long double, 3, 1>;
    constexpr long double pi = 3.14159265358979323846264338327950288L;
    std::vector<K::Point_3> pts;
    pts.reserve(P.size());
    std::map<std::array<Real, 3>, int> index;
    for (int i = 0; i < int(P.size()); ++i) {
        pts.emplace_back(P[i].x(), P[i].y(), P[i].z());
        index.emplace(std::array<Real, 3>{P[i].x(), P[i].y(), P[i].z()}, i);
    }
    CGAL::Surface_mesh<K::Point_3> hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    V3l inside = V3l::Zero();
    for (auto v : hull.vertices()) {
        const auto& p = hull.point(v);
        inside += V3l(p.x(), p.y(), p.z());
    }
    inside /= (long double)(hull.number_of_vertices());
    std::vector<NormalCap> caps(P.size(), NormalCap{V3l::Zero(), -1.0L});
    for (auto v : hull.vertices()) {
        const auto& p = hull.point(v);
        const auto it = index.find({p.x(), p.y(), p.z()});
        if (it == index.end()) continue;
        std::vector<V3l> normals;
        for (auto f : hull.faces_around_target(hull.halfedge(v))) {
            if (f == hull.null_face()) continue;
            V3l q[3];
            int k = 0;
            for (auto u : hull.vertices_around_face(hull.halfedge(f))) {
                const auto& x = hull.point(u);
                if (k < 3) q[k] = V3l(x.x(), x.y(), x.z());
                ++k;
            }
            V3l m = (q[1] - q[0]).cross(q[2] - q[0]);
            if (m.dot(q[0] - inside) < 0) m = -m;
            normals.push_back(m.normalized());
        }
        V3l c = V3l::Zero();
        for (const auto& n : normals)
            c += n;
        NormalCap cap{c.normalized(), 0.0L};
        for (const auto& n : normals)
            cap.radius = std::max(cap.radius, std::acos(std::min(1.0L, std::max(-1.0L, cap.centre.dot(n)))));
        if (normals.empty() || !(cap.radius < pi / 2 - 1e-6L)) cap.radius = pi;
        caps[it->second] = cap;
    }
    return caps;
}

} // namespace detail

// The differences a - b that can be vertices of A - B (see the top of the file), A and B solid
// convex polytopes given by their vertices (points inside are allowed and dropped).
inline std::vector<Vector3r> minkowskiVertexCandidates(const std::vector<Vector3r>& A,
                                                       const std::vector<Vector3r>& B) {
    constexpr long double pi = 3.14159265358979323846264338327950288L;
    // Slack on the cosine: the caps come from normals rounded in long double, the test runs in
    // double, and a tie of two cones along a common boundary must keep the pair.
    constexpr double slack = 1e-9;
    const auto ca = detail::normalCaps(A), cb = detail::normalCaps(B);
    // cos(ra + rb) = cos ra cos rb - sin ra sin rb, with each factor taken once per point; B's
    // columns packed so that the million tests of a level-4 pair stream through memory.
    const int nb = int(B.size());
    std::vector<double> bx(nb), by(nb), bz(nb), cosB(nb), sinB(nb), radB(nb);
    for (int j = 0; j < nb; ++j) {
        bx[j] = double(cb[j].centre.x()), by[j] = double(cb[j].centre.y()), bz[j] = double(cb[j].centre.z());
        cosB[j] = double(std::cos(cb[j].radius)), sinB[j] = double(std::sin(cb[j].radius));
        radB[j] = double(cb[j].radius);
    }
    std::vector<Vector3r> out;
    for (int i = 0; i < int(A.size()); ++i) {
        if (ca[i].radius < 0) continue;
        const double ax = double(ca[i].centre.x()), ay = double(ca[i].centre.y()),
                     az = double(ca[i].centre.z());
        const double cosA = double(std::cos(ca[i].radius)), sinA = double(std::sin(ca[i].radius));
        const double radA = double(ca[i].radius);
        for (int j = 0; j < nb; ++j) {
            if (radB[j] < 0) continue;
            // The cap of -N_B(b_j) is centred on -centre.
            if (radA + radB[j] < double(pi) &&
                -(ax * bx[j] + ay * by[j] + az * bz[j]) < cosA * cosB[j] - sinA * sinB[j] - slack)
                continue;
            out.push_back(A[i] - B[j]);
        }
    }
    return out;
}

} // namespace pe::reference
