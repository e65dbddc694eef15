#include "engine/Membrane.hpp"

#include "geom/FacetClosestPoint.hpp"

#include <algorithm>
#include <cmath>

namespace pe {

Vector3r triangleWeights(const Vector3r& p, const std::array<Vector3r, 3>& v) {
    const Vector3r q = closestPointOnTriangle(p, v[0], v[1], v[2]);
    const Vector3r n = (v[1] - v[0]).cross(v[2] - v[0]);
    const Real nn = n.squaredNorm();
    if (nn > 0) {
        // Sub-triangle areas opposite each vertex, signed along n; clamped against rounding.
        Vector3r w((v[1] - q).cross(v[2] - q).dot(n), (v[2] - q).cross(v[0] - q).dot(n),
                   (v[0] - q).cross(v[1] - q).dot(n));
        w = w.cwiseMax(0);
        const Real s = w.sum();
        if (s > 0) return w / s;
    }
    // Degenerate: project on the longest edge.
    int a = 0;
    Real best = -1;
    for (int k = 0; k < 3; ++k) {
        const Real l = (v[(k + 1) % 3] - v[k]).squaredNorm();
        if (l > best) best = l, a = k;
    }
    const int b = (a + 1) % 3;
    Vector3r w = Vector3r::Zero();
    if (best <= 0) return Vector3r::Constant(1.0 / 3);
    const Real t = std::min<Real>(1, std::max<Real>(0, (p - v[a]).dot(v[b] - v[a]) / best));
    w[a] = 1 - t;
    w[b] = t;
    return w;
}

NodeLoads splitOnNodes(const std::array<Vector3r, 3>& v, const Vector3r& p, const Vector3r& F) {
    const Vector3r w = triangleWeights(p, v);
    const Vector3r q = w[0] * v[0] + w[1] * v[1] + w[2] * v[2];
    const Vector3r t = (p - q).cross(F) / 3;
    NodeLoads out;
    for (int k = 0; k < 3; ++k) {
        out.force[k] = w[k] * F;
        out.torque[k] = t;
    }
    return out;
}

int outwardSense(const std::array<Vector3r, 3>& v, const Vector3r& axisPoint, const Vector3r& axisDir) {
    const Vector3r a = areaVector(v);
    const Vector3r d = axisDir.normalized();
    Vector3r r = (v[0] + v[1] + v[2]) / 3 - axisPoint;
    r -= r.dot(d) * d;
    const Real s = a.dot(r);
    // edge-on within rounding: no sense
    if (!(std::abs(s) > 1e-9 * a.norm() * r.norm())) return 0;
    return s > 0 ? 1 : -1;
}

} // namespace pe
