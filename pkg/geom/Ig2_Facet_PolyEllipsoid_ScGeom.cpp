#include "geom/Ig2_Facet_PolyEllipsoid_ScGeom.hpp"

#include "geom/FacetClosestPoint.hpp"
#include "geom/PointDistance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pe {

namespace {

// min over theta in [t0, t1] (t1 - t0 <= pi) of a cos(theta) + b sin(theta), the arc given by the
// unit vectors (c0, s0) and (c1, s1) of its ends: no trigonometry. The unconstrained minimum,
// -hypot(a, b), lies at the direction -(a, b), counted if that is within the arc.
Real arcMin(Real a, Real b, Real c0, Real s0, Real c1, Real s1) {
    Real v = std::min(a * c0 + b * s0, a * c1 + b * s1);
    const Real wx = -a, wy = -b;
    if (c0 * wy - s0 * wx >= 0 && wx * s1 - wy * c1 >= 0) v = std::min(v, -std::hypot(a, b));
    return v;
}

// min over alpha, beta >= 0 with alpha^2 + beta^2 = 1 of alpha A + beta B.
Real quarterMin(Real A, Real B) {
    return A < 0 && B < 0 ? -std::hypot(A, B) : std::min(A, B);
}

} // namespace

bool Ig2_Facet_PolyEllipsoid_ScGeom::go(const Facet& facet, const Vector3r& facetBodyPos,
                                        const PolyEllipsoid& shape, const Pose& pose, ScGeom& geom,
                                        FacetFeature* feature, bool stopWhenSeparated,
                                        const Vector3r* warmNormal) {
    if (shape.maxSemiAxis() == shape.minSemiAxis()) {
        const Vector3r* V = facet.v;
        const Vector3r N = (V[1] - V[0]).cross(V[2] - V[0]);
        // (a centre exactly on the plane has no side: the general solver decides it)
        if (N.dot(pose.centre - V[0]) != 0)
            return goSphere(facet, facetBodyPos, shape.maxSemiAxis(), pose, geom, feature);
    }
    return goGeneral(facet, facetBodyPos, shape, pose, geom, feature, stopWhenSeparated, warmNormal);
}

bool Ig2_Facet_PolyEllipsoid_ScGeom::goSphere(const Facet& facet, const Vector3r& facetBodyPos, Real rho,
                                              const Pose& pose, ScGeom& geom, FacetFeature* feature) {
    const Vector3r* V = facet.v;
    const Vector3r& c = pose.centre;
    const Vector3r N = (V[1] - V[0]).cross(V[2] - V[0]).normalized();
    const Real lift = N.dot(c - V[0]);
    if (lift == 0)
        throw std::invalid_argument("Ig2_Facet_PolyEllipsoid_ScGeom::goSphere: the centre lies on the "
                                    "facet's plane");
    // The face rule of goGeneral: the sphere's deepest point along the face normal on its side is
    // over the closed triangle, within 1e-12 of its size.
    const Vector3r zFace = c - rho * (lift > 0 ? N : Vector3r(-N));
    const Real tolOver = 1e-12 * std::max({(V[1] - V[0]).norm(), (V[2] - V[1]).norm(), (V[0] - V[2]).norm()});
    bool overFace = true;
    for (int k = 0; k < 3 && overFace; ++k) {
        const Vector3r &a = V[k], &b = V[(k + 1) % 3], &o = V[(k + 2) % 3];
        Vector3r t = (b - a).cross(N).normalized();
        if (t.dot(o - a) > 0) t = -t;
        overFace = t.dot(zFace - a) <= tolOver;
    }
    FacetFeature feat;
    Vector3r n;
    Real dist;
    if (overFace) {
        n = lift > 0 ? N : Vector3r(-N);
        dist = std::abs(lift);
    } else {
        // The nearest point of the triangle's boundary: an edge's inner point or a vertex.
        dist = INFINITY;
        Vector3r q = V[0];
        for (int k = 0; k < 3; ++k) {
            const Vector3r &a = V[k], &b = V[(k + 1) % 3];
            const Vector3r ab = b - a;
            const Real u = ab.dot(c - a) / ab.squaredNorm();
            FacetFeature f{FacetFeature::Edge, k};
            Vector3r p;
            if (u <= 0) {
                p = a;
                f = {FacetFeature::Vertex, k};
            } else if (u >= 1) {
                p = b;
                f = {FacetFeature::Vertex, (k + 1) % 3};
            } else {
                p = a + u * ab;
            }
            const Real d = (c - p).norm();
            if (d < dist) {
                dist = d;
                q = p;
                feat = f;
            }
        }
        n = (c - q) / dist;
    }
    geom.normal = n;
    geom.penetrationDepth = rho + facet.radius - dist;
    geom.contactPoint = c - rho * n + 0.5 * geom.penetrationDepth * n;
    geom.branch1 = geom.contactPoint - facetBodyPos;
    geom.branch2 = geom.contactPoint - pose.centroid;
    geom.converged = true;
    geom.iterations = 0;
    if (feature) *feature = feat;
    return geom.penetrationDepth >= 0;
}

bool Ig2_Facet_PolyEllipsoid_ScGeom::goGeneral(const Facet& facet, const Vector3r& facetBodyPos,
                                               const PolyEllipsoid& shape, const Pose& pose, ScGeom& geom,
                                               FacetFeature* feature, bool stopWhenSeparated,
                                               const Vector3r* warmNormal) {
    const Vector3r* V = facet.v;
    const Real r = facet.radius;
    const Vector3r& c = pose.centre;
    const Matrix3r R = pose.ori.toRotationMatrix();
    const Matrix3r Rt = R.transpose();
    // The warm normal first: most of a membrane's pairs are apart, and their last normal proves it
    // with one support function (the bounding sphere's test below costs a closest point). Either
    // exit leaves the normal at the warm one, and a separated pair's depth is only a bound.
    if (warmNormal && stopWhenSeparated) {
        // g(n) = max_k n.v_k + r + h(-R^T n) - n.c
        const Vector3r& n = *warmNormal;
        const Real g = std::max({n.dot(V[0]), n.dot(V[1]), n.dot(V[2])}) + r +
                       shape.supportFunction(-(Rt * n)) - n.dot(c);
        if (g < 0) {
            geom.normal = n;
            geom.penetrationDepth = g;
            geom.iterations = 0;
            geom.converged = true;
            if (feature) *feature = FacetFeature();
            return false;
        }
    }
    {
        const Real dist2 = (c - closestPointOnTriangle(c, V[0], V[1], V[2])).squaredNorm();
        const Real reach = shape.maxSemiAxis() + r;
        if (dist2 > reach * reach) {
            geom.penetrationDepth = reach - std::sqrt(dist2);
            geom.iterations = 0;
            geom.converged = true;
            return false;
        }
    }
    const Vector3r N = (V[1] - V[0]).cross(V[2] - V[0]).normalized();

    // Faces n = +N (m = -R^T N) and n = -N.
    const Vector3r mUp = -(Rt * N), mDown = -mUp;
    const Real lift = N.dot(V[0] - c);
    const Real gUp = r + lift + shape.supportFunction(mUp);
    const Real gDown = r - lift + shape.supportFunction(mDown);
    Real best = gUp;
    Vector3r bestM = mUp;
    FacetFeature feat;
    if (gDown < gUp) {
        best = gDown;
        bestM = mDown;
    }
    // The lower bounds' normal coefficients N.(p - zUp) and -N.(p - zDown) are the face values less
    // r (h(m) = m.s(m)); taken exactly so that cones next to a face contact are pruned despite
    // rounding.
    const Real nUp = gUp - r, nDown = gDown - r;
    bool converged = true;
    int iterations = 0;
    // g(n) < 0 at some n already proves separation: with stopWhenSeparated nothing more is sought,
    // and the support-gap solvers stop at the first point below -r (g = r + phi there).
    const auto done = [&] { return stopWhenSeparated && best < 0; };
    const Real stopBelow = stopWhenSeparated ? -r : -INFINITY;

    // A face normal that separates ends it here (the edges and vertices could only lower g).
    if (!done()) {
        const Vector3r zUp = c + R * shape.support(mUp), zDown = c + R * shape.support(mDown);

        // Outward in-plane normals of the edges k = v[k] -> v[k+1].
        Vector3r t[3];
        for (int k = 0; k < 3; ++k) {
            const Vector3r &a = V[k], &b = V[(k + 1) % 3], &o = V[(k + 2) % 3];
            t[k] = (b - a).cross(N).normalized();
            if (t[k].dot(o - a) > 0) t[k] = -t[k];
        }
        // Face contact when the particle's deepest point along the face normal lies over the
        // triangle (closed: on a shared edge both neighbours claim it and the mesh rule keeps one).
        // This is the mesh's contact whether or not this facet alone could be escaped more cheaply
        // sideways (a flat-bottomed particle near an edge): it is what makes the contact hand over
        // between coplanar neighbours with the same depth and normal.
        const Vector3r zFace = gDown < gUp ? zDown : zUp;
        // Rounding must not leave a point on a shared edge outside both neighbours: a tolerance of
        // 1e-12 of the triangle's size (the edge value there equals the face value to its square).
        const Real tolOver =
            1e-12 * std::max({(V[1] - V[0]).norm(), (V[2] - V[1]).norm(), (V[0] - V[2]).norm()});
        const bool overFace = t[0].dot(zFace - V[0]) <= tolOver && t[1].dot(zFace - V[1]) <= tolOver &&
                              t[2].dot(zFace - V[2]) <= tolOver;
        // Edges: n(theta) = cos N + sin t_k, theta in [0, pi].
        for (int k = 0; k < 3 && !overFace && !done(); ++k) {
            const Vector3r& a = V[k];
            const Vector3r wU = a - zUp, wD = a - zDown;
            const Real lb = r + std::min(arcMin(nUp, t[k].dot(wU), 1, 0, 0, 1),
                                         arcMin(-nDown, t[k].dot(wD), 0, 1, -1, 0));
            if (lb >= best) continue;
            const Vector3r x = Rt * (a - c);
            const Vector3r u = -(Rt * N), w = -(Rt * t[k]);
            const SupportGap s = minimizeSupportGapOnArc(shape, x, u, w, 0, M_PI, 9, stopBelow);
            iterations += s.iterations;
            converged = converged && s.converged;
            // At an end of the arc the value is a face's, already counted: not an edge contact.
            if (r + s.phi < best && s.theta > 0 && s.theta < M_PI) {
                best = r + s.phi;
                bestM = s.m;
                feat = {FacetFeature::Edge, k};
            }
        }
        // Vertices: n with n.(v_k - v_i) >= 0; in-plane part in the wedge from t_k to t_{k-1}.
        // A vertex at an end of the best edge, where that edge's minimum lies below r (the edge
        // outside the particle, phi < 0), needs no search when moving from it into the cone raises
        // phi: psi(m) = m.x - h(m) is concave (h is a convex body's support function), so on the
        // convex set {|m| <= 1, m in the cone} a point where no feasible direction raises psi is its
        // maximum, and psi > 0 there makes that the least phi over the cone's unit directions too;
        // the edge's minimum has no gradient along its arc, which leaves the one test
        // (s(m_edge) - x_k) . c >= 0 for the cone's constraint c of that edge (it lies on that face).
        const bool edgeBelowR = feat.type == FacetFeature::Edge && best < r;
        const Vector3r sEdge = edgeBelowR ? shape.support(bestM) : Vector3r::Zero();
        for (int k = 0; k < 3 && !overFace && !done(); ++k) {
            const Vector3r& p = V[k];
            const Vector3r &ta = t[k], &tb = t[(k + 2) % 3];
            Vector3r tp = N.cross(ta);
            if (tp.dot(tb) < 0) tp = -tp;
            const Real cPsi = tb.dot(ta), sPsi = tb.dot(tp);
            const Real psi = std::atan2(sPsi, cPsi);
            const Vector3r wU = p - zUp, wD = p - zDown;
            const Real lb = r + std::min(quarterMin(nUp, arcMin(ta.dot(wU), tp.dot(wU), 1, 0, cPsi, sPsi)),
                                         quarterMin(nDown, arcMin(ta.dot(wD), tp.dot(wD), 1, 0, cPsi, sPsi)));
            if (lb >= best) continue;
            const Vector3r x = Rt * (p - c);
            // The cone n.(v_k - v_i) >= 0 in the shape frame: c_i.m >= 0, c_i = -R^T (v_k - v_i).
            const Vector3r cone[2] = {-(Rt * (p - V[(k + 1) % 3])), -(Rt * (p - V[(k + 2) % 3]))};
            // (the best edge is k (its start: face cone[0]) or k - 1 (its end: face cone[1]))
            if (edgeBelowR && (feat.index == k || (feat.index + 1) % 3 == k) &&
                (sEdge - x).dot(cone[feat.index == k ? 0 : 1]) >= 0)
                continue;
            // Start from the least of the radial normal (if in the cone) and a grid over the cone.
            Vector3r m0 = radialNormal(shape, x, -(Rt * (ta + tb)));
            Real phi0 =
                cone[0].dot(m0) > 0 && cone[1].dot(m0) > 0 ? shape.supportFunction(m0) - m0.dot(x) : INFINITY;
            Vector3r m1 = m0;
            Real phi1 = INFINITY;
            // (the same directions as before, their sines and cosines taken once: 84 -> 6 per vertex)
            static const Real elevation[7] = {-1.35, -0.9, -0.45, 0.0, 0.45, 0.9, 1.35};
            static const Real cosEl[7] = {
                std::cos(elevation[0]), std::cos(elevation[1]), std::cos(elevation[2]), 1.0,
                std::cos(elevation[4]), std::cos(elevation[5]), std::cos(elevation[6])};
            static const Real sinEl[7] = {
                std::sin(elevation[0]), std::sin(elevation[1]), std::sin(elevation[2]), 0.0,
                std::sin(elevation[4]), std::sin(elevation[5]), std::sin(elevation[6])};
            const Vector3r RtN = Rt * N;
            // (the grid lies inside the vertex's normal cone, where g is the triangle's: a point below
            // -r proves separation)
            for (Real fa : {0.1, 0.5, 0.9}) {
                if (phi0 < stopBelow) break;
                const Vector3r RtD = Rt * Vector3r(std::cos(fa * psi) * ta + std::sin(fa * psi) * tp);
                for (int e = 0; e < 7 && !(phi0 < stopBelow); ++e) {
                    const Vector3r mg = -(cosEl[e] * RtD + sinEl[e] * RtN);
                    const Real pg = shape.supportFunction(mg) - mg.dot(x);
                    if (pg < phi0) {
                        phi1 = phi0;
                        m1 = m0;
                        phi0 = pg;
                        m0 = mg;
                    } else if (pg < phi1) {
                        phi1 = pg;
                        m1 = mg;
                    }
                }
            }
            SupportGap s = minimizeSupportGap(shape, x, m0, cone, 2, stopBelow);
            iterations += s.iterations;
            // Run out onto the boundary with the vertex inside the particle (phi > 0, where phi can be
            // multi-modal): the cone may still hold a minimum in another basin.
            if (s.onBoundary && s.phi > 0 && phi1 < INFINITY) {
                const SupportGap s1 = minimizeSupportGap(shape, x, m1, cone, 2, stopBelow);
                iterations += s1.iterations;
                if (!s1.onBoundary) s = s1;
            }
            // On the cone's boundary the value is an edge's or a face's, already counted.
            if (s.onBoundary) continue;
            converged = converged && s.converged;
            if (r + s.phi < best) {
                best = r + s.phi;
                bestM = s.m;
                feat = {FacetFeature::Vertex, k};
            }
        }
    }

    const Vector3r n = -(R * bestM);
    geom.normal = n;
    geom.penetrationDepth = best;
    const Vector3r q = c + R * shape.support(bestM);
    geom.contactPoint = q + 0.5 * best * n;
    geom.branch1 = geom.contactPoint - facetBodyPos;
    geom.branch2 = geom.contactPoint - pose.centroid;
    geom.converged = converged;
    geom.iterations = iterations;
    if (feature) *feature = feat;
    return best >= 0;
}

} // namespace pe
