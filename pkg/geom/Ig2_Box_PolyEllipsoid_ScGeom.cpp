#include "geom/Ig2_Box_PolyEllipsoid_ScGeom.hpp"

#include "geom/PointDistance.hpp"

#include <cmath>

namespace pe {

namespace {

// min over unit n = sum_i u_i sigma_i a_i, u >= 0 on the axes in mask, of n.(p - q), given
// w_i = sigma_i (p - q).a_i.
Real coneMin(const Vector3r& w, const bool mask[3]) {
    Real neg = 0, minPos = INFINITY;
    bool anyNeg = false;
    for (int i = 0; i < 3; ++i) {
        if (!mask[i]) continue;
        if (w[i] < 0) {
            anyNeg = true;
            neg += w[i] * w[i];
        } else {
            minPos = std::min(minPos, w[i]);
        }
    }
    return anyNeg ? -std::sqrt(neg) : minPos;
}

} // namespace

bool Ig2_Box_PolyEllipsoid_ScGeom::go(const Box& box, const PolyEllipsoid& shape, const Pose& pose,
                                      ScGeom& geom) {
    const Matrix3r Q = box.ori.toRotationMatrix(); // box -> global
    const Vector3r E = box.extents;
    const Vector3r y = Q.transpose() * (pose.centre - box.center); // particle centre, box frame
    {
        const Vector3r gap = (y.cwiseAbs() - E).cwiseMax(0.0);
        const Real dist = gap.norm();
        if (dist > shape.maxSemiAxis()) {
            geom.penetrationDepth = shape.maxSemiAxis() - dist;
            geom.iterations = 0;
            geom.converged = true;
            return false;
        }
    }
    const Matrix3r R = pose.ori.toRotationMatrix();
    const Matrix3r M = R.transpose() * Q; // box frame -> shape frame

    // Faces: n = sigma a_i, m = -R^T n = -sigma M col i.
    Real best = INFINITY;
    Vector3r bestM = Vector3r::UnitX();
    int faceAxis = 0, faceSign = 1;
    for (int i = 0; i < 3; ++i)
        for (int sg = -1; sg <= 1; sg += 2) {
            const Vector3r m = -sg * M.col(i);
            const Real g = E[i] + shape.supportFunction(m) - sg * y[i];
            if (g < best) {
                best = g;
                bestM = m;
                faceAxis = i;
                faceSign = sg;
            }
        }
    const Real faceBest = best;
    // Any particle point bounds g from below: z = the best face's deepest point, box frame. Along
    // that face's axis the bound's coefficient is the face value itself (h(m) = m.s(m)); using it
    // exactly lets the cones next to a face contact be pruned despite rounding.
    const Vector3r z = y + M.transpose() * shape.support(bestM);
    auto exactFace = [&](Vector3r& w, const Vector3r& signs) {
        if (signs[faceAxis] == faceSign) w[faceAxis] = faceBest;
    };
    // A second bound from the particle's support point along the cone's central normal n_c (box
    // frame): one point is loose for normals far from where it is deepest (a thin box: the point
    // deepest through the top face lies below the bottom face's plane), the central one is tight
    // across the cone. Either bound is valid, so the larger is taken.
    auto centralPoint = [&](const Vector3r& nc) {
        return Vector3r(y + M.transpose() * shape.support(-(M * nc)));
    };
    bool converged = true;
    int iterations = 0;

    // Edges along axis k at corner signs (sj, sl) of the two other axes j, l.
    for (int k = 0; k < 3; ++k) {
        const int j = (k + 1) % 3, l = (k + 2) % 3;
        for (int sj = -1; sj <= 1; sj += 2)
            for (int sl = -1; sl <= 1; sl += 2) {
                Vector3r w;
                w[k] = 0;
                w[j] = E[j] - sj * z[j];
                w[l] = E[l] - sl * z[l];
                Vector3r signs = Vector3r::Zero();
                signs[j] = sj;
                signs[l] = sl;
                exactFace(w, signs);
                const bool mask[3] = {k != 0, k != 1, k != 2};
                if (coneMin(w, mask) >= best) continue;
                {
                    const Vector3r zc = centralPoint(signs.normalized());
                    Vector3r wc;
                    wc[k] = 0;
                    wc[j] = E[j] - sj * zc[j];
                    wc[l] = E[l] - sl * zc[l];
                    if (coneMin(wc, mask) >= best) continue;
                }
                Vector3r p = Vector3r::Zero();
                p[j] = sj * E[j];
                p[l] = sl * E[l];
                const Vector3r x = M * (p - y); // an edge point, shape frame
                // n(theta) = cos sj a_j + sin sl a_l, theta in [0, pi/2]; m = -M n.
                const Vector3r u = -sj * M.col(j), v = -sl * M.col(l);
                const SupportGap s = minimizeSupportGapOnArc(shape, x, u, v, 0, M_PI / 2);
                iterations += s.iterations;
                converged = converged && s.converged;
                if (s.phi < best) {
                    best = s.phi;
                    bestM = s.m;
                }
            }
    }
    // Corners: n in the octant sigma, i.e. sigma_i (M^T m)_i <= 0.
    for (int c = 0; c < 8; ++c) {
        const Vector3r sg(c & 1 ? -1 : 1, c & 2 ? -1 : 1, c & 4 ? -1 : 1);
        Vector3r w = E - sg.cwiseProduct(z);
        exactFace(w, sg);
        const bool mask[3] = {true, true, true};
        if (coneMin(w, mask) >= best) continue;
        if (coneMin(Vector3r(E - sg.cwiseProduct(centralPoint(sg.normalized()))), mask) >= best) continue;
        const Vector3r p = sg.cwiseProduct(E);
        const Vector3r x = M * (p - y);
        // The cone sigma_i n.a_i >= 0 in the shape frame: c_i.m >= 0, c_i = -sigma_i M col i.
        const Vector3r cone[3] = {-sg[0] * M.col(0), -sg[1] * M.col(1), -sg[2] * M.col(2)};
        // Start from the least of the radial normal (if in the cone) and a grid over the cone: with
        // the corner inside the particle phi may have several minima, and only the cone's count.
        Vector3r m0 = radialNormal(shape, x, -(M * sg));
        Real phi0 = INFINITY;
        if (cone[0].dot(m0) > 0 && cone[1].dot(m0) > 0 && cone[2].dot(m0) > 0)
            phi0 = shape.supportFunction(m0) - m0.dot(x);
        // Barycentric grid over the octant's spherical triangle, pulled just inside its edges.
        for (int a = 0; a <= 4; ++a)
            for (int b2 = 0; a + b2 <= 4; ++b2) {
                const Vector3r wgt = Vector3r(a, b2, 4 - a - b2).cwiseMax(0.1);
                const Vector3r mg = -(M * sg.cwiseProduct(wgt)).normalized();
                const Real pg = shape.supportFunction(mg) - mg.dot(x);
                if (pg < phi0) {
                    phi0 = pg;
                    m0 = mg;
                }
            }
        const SupportGap s = minimizeSupportGap(shape, x, m0, cone, 3);
        iterations += s.iterations;
        // A boundary point is still in the closed cone: its value is g's (an edge's), valid.
        converged = converged && s.converged;
        if (s.phi < best) {
            best = s.phi;
            bestM = s.m;
        }
    }

    const Vector3r n = -(R * bestM);
    geom.normal = n;
    geom.penetrationDepth = best;
    const Vector3r q = pose.centre + R * shape.support(bestM);
    geom.contactPoint = q + 0.5 * best * n;
    geom.branch1 = geom.contactPoint - box.center;
    geom.branch2 = geom.contactPoint - pose.centroid;
    geom.converged = converged;
    geom.iterations = iterations;
    return best >= 0;
}

} // namespace pe
