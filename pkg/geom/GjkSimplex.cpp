#include "geom/GjkSimplex.hpp"

#include <limits>

namespace pe {
namespace {

void keep(GjkSimplex& s, std::initializer_list<int> idx, std::initializer_list<Real> lambda) {
    CsoVertex v[4];
    int k = 0;
    for (int i : idx)
        v[k++] = s.v[i];
    k = 0;
    for (Real l : lambda)
        s.lambda[k++] = l;
    for (int i = 0; i < k; ++i)
        s.v[i] = v[i];
    s.n = k;
}

Vector3r closestSegment(GjkSimplex& s) {
    const Vector3r& a = s.v[0].w;
    const Vector3r ab = s.v[1].w - a;
    const Real t = -a.dot(ab), denom = ab.squaredNorm();
    if (t <= 0) {
        keep(s, {0}, {1});
        return a;
    }
    if (t >= denom) {
        keep(s, {1}, {1});
        return s.v[0].w;
    }
    const Real l = t / denom;
    keep(s, {0, 1}, {1 - l, l});
    return a + l * ab;
}

// Ericson's region tests for the point p = 0.
Vector3r closestTriangle(GjkSimplex& s) {
    const Vector3r a = s.v[0].w, b = s.v[1].w, c = s.v[2].w;
    const Vector3r ab = b - a, ac = c - a;
    const Real d1 = -ab.dot(a), d2 = -ac.dot(a);
    if (d1 <= 0 && d2 <= 0) {
        keep(s, {0}, {1});
        return a;
    }
    const Real d3 = -ab.dot(b), d4 = -ac.dot(b);
    if (d3 >= 0 && d4 <= d3) {
        keep(s, {1}, {1});
        return b;
    }
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const Real t = d1 / (d1 - d3);
        keep(s, {0, 1}, {1 - t, t});
        return a + t * ab;
    }
    const Real d5 = -ab.dot(c), d6 = -ac.dot(c);
    if (d6 >= 0 && d5 <= d6) {
        keep(s, {2}, {1});
        return c;
    }
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const Real t = d2 / (d2 - d6);
        keep(s, {0, 2}, {1 - t, t});
        return a + t * ac;
    }
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        const Real t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        keep(s, {1, 2}, {1 - t, t});
        return b + t * (c - b);
    }
    const Real sum = va + vb + vc; // |ab x ac|^2: zero for collinear points
    if (!(sum > 64 * std::numeric_limits<Real>::epsilon() * ab.squaredNorm() * ac.squaredNorm())) {
        // No interior: the closest point is on an edge; take the best of the three.
        GjkSimplex best = s;
        Real bestD = std::numeric_limits<Real>::infinity();
        Vector3r bestP = a;
        const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
        for (const auto& pr : pairs) {
            GjkSimplex e = s;
            e.v[0] = s.v[pr[0]];
            e.v[1] = s.v[pr[1]];
            e.n = 2;
            const Vector3r p = closestSegment(e);
            if (p.squaredNorm() < bestD) {
                bestD = p.squaredNorm();
                bestP = p;
                best = e;
            }
        }
        s = best;
        return bestP;
    }
    const Real v = vb / sum, w = vc / sum;
    s.lambda[0] = 1 - v - w;
    s.lambda[1] = v;
    s.lambda[2] = w;
    s.n = 3;
    return a + v * ab + w * ac;
}

Vector3r closestTetrahedron(GjkSimplex& s) {
    // Face k is the triangle opposite vertex k, listed so that each is tested against that vertex.
    static const int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    bool inside = true;
    Real bestD = std::numeric_limits<Real>::infinity();
    Vector3r bestP = Vector3r::Zero();
    GjkSimplex best = s;
    for (int k = 0; k < 4; ++k) {
        const Vector3r& p0 = s.v[face[k][0]].w;
        const Vector3r m = (s.v[face[k][1]].w - p0).cross(s.v[face[k][2]].w - p0);
        const Real sOrigin = -m.dot(p0), sOpposite = m.dot(s.v[k].w - p0);
        // Outside the face's plane, or a flat tetrahedron (no side to be on): test this face.
        const bool flat = std::abs(sOpposite) <=
                          64 * std::numeric_limits<Real>::epsilon() * m.norm() * (s.v[k].w - p0).norm();
        if (!flat && sOrigin * sOpposite >= 0) continue;
        inside = false;
        GjkSimplex t;
        t.n = 3;
        for (int j = 0; j < 3; ++j)
            t.v[j] = s.v[face[k][j]];
        const Vector3r p = closestTriangle(t);
        if (p.squaredNorm() < bestD) {
            bestD = p.squaredNorm();
            bestP = p;
            best = t;
        }
    }
    if (!inside) {
        s = best;
        return bestP;
    }
    // Weights from the sub-volumes: the origin's barycentric coordinates.
    const auto vol = [](const Vector3r& a, const Vector3r& b, const Vector3r& c, const Vector3r& d) {
        return (b - a).dot((c - a).cross(d - a));
    };
    const Vector3r o = Vector3r::Zero();
    const Real total = vol(s.v[0].w, s.v[1].w, s.v[2].w, s.v[3].w);
    s.lambda[0] = vol(o, s.v[1].w, s.v[2].w, s.v[3].w) / total;
    s.lambda[1] = vol(s.v[0].w, o, s.v[2].w, s.v[3].w) / total;
    s.lambda[2] = vol(s.v[0].w, s.v[1].w, o, s.v[3].w) / total;
    s.lambda[3] = 1 - s.lambda[0] - s.lambda[1] - s.lambda[2];
    return Vector3r::Zero();
}

} // namespace

Vector3r closestToOrigin(GjkSimplex& s) {
    switch (s.n) {
    case 1:
        s.lambda[0] = 1;
        return s.v[0].w;
    case 2:
        return closestSegment(s);
    case 3:
        return closestTriangle(s);
    default:
        return closestTetrahedron(s);
    }
}

} // namespace pe
