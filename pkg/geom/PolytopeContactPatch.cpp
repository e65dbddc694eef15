#include "geom/PolytopeContactPatch.hpp"

#include <algorithm>

namespace pe::detail {
namespace {

using V2 = Eigen::Vector2d;

Real cross(const V2& o, const V2& a, const V2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain, counter-clockwise, collinear points dropped; in place, returns the count.
int convexHull(V2* p, int n) {
    std::sort(p, p + n,
              [](const V2& a, const V2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    std::array<V2, 2 * maxSectionPoints> h;
    int k = 0;
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
            --k;
        h[k++] = p[i];
    }
    for (int i = n - 2, lower = k + 1; i >= 0; --i) {
        while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0)
            --k;
        h[k++] = p[i];
    }
    k = std::max(k - 1, 0);
    std::copy(h.begin(), h.begin() + k, p);
    return k;
}

} // namespace

void planeFrame(const Vector3r& n, Vector3r& u, Vector3r& v) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(n[i]) < std::abs(n[k])) k = i;
    u = n.cross(Vector3r::Unit(k)).normalized();
    v = n.cross(u);
}

bool sectionsCentroid(V2* pa, int na, V2* pb, int nb, V2& centroid, Real& area) {
    na = convexHull(pa, na);
    nb = convexHull(pb, nb);
    if (na < 3 || nb < 3) return false;
    // Sutherland-Hodgman: A's hull clipped by each edge of B's (both convex, counter-clockwise).
    std::array<V2, 2 * maxSectionPoints> bufIn, bufOut;
    std::copy(pa, pa + na, bufIn.begin());
    int n = na;
    for (int e = 0; e < nb && n > 0; ++e) {
        const V2 &p = pb[e], &q = pb[(e + 1) % nb];
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const V2 &x = bufIn[i], &y = bufIn[(i + 1) % n];
            const Real sx = cross(p, q, x), sy = cross(p, q, y);
            if (sx >= 0) bufOut[m++] = x;
            if ((sx >= 0) != (sy >= 0)) bufOut[m++] = x + (y - x) * (sx / (sx - sy));
        }
        std::copy(bufOut.begin(), bufOut.begin() + m, bufIn.begin());
        n = m;
    }
    if (n < 3) return false;
    // Shoelace about the first vertex (small numbers where the patch is far from o).
    Real a2 = 0;
    V2 s = V2::Zero();
    for (int i = 1; i + 1 < n; ++i) {
        const Real t = cross(bufIn[0], bufIn[i], bufIn[i + 1]);
        a2 += t;
        s += t * ((bufIn[i] - bufIn[0]) + (bufIn[i + 1] - bufIn[0]));
    }
    if (!(a2 > 0)) return false;
    area = a2 / 2;
    centroid = bufIn[0] + s / (3 * a2);
    return std::isfinite(centroid.x()) && std::isfinite(centroid.y());
}

} // namespace pe::detail
