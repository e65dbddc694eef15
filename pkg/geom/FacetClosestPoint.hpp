#pragma once
// Closest point of a triangle to a point, by the Voronoi regions of its vertices, edges and face
// (barycentric tests, as in Ericson, Real-Time Collision Detection, 5.1.5). Used for cheap early
// exits; exact to rounding.
#include "base/Types.hpp"

namespace pe {

inline Vector3r closestPointOnTriangle(const Vector3r& p, const Vector3r& a, const Vector3r& b,
                                       const Vector3r& c) {
    const Vector3r ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vector3r bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Vector3r cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const Real den = 1 / (va + vb + vc);
    return a + ab * (vb * den) + ac * (vc * den);
}

} // namespace pe
