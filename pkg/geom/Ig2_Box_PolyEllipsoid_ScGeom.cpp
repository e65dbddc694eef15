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
    for (int i = 0; i < 3; ++i)
        for (int sg = -1; sg <= 1; sg += 2) {
            const Vector3r m = -sg * M.col(i);
            const Real g = E[i] + shape.supportFunction(m) - sg * y[i];
            if (g < best) {
                best = g;
                bestM = m;
            }
        }
    // Any particle point bounds g from below: z = the best face's deepest point, box frame.
    const Vector3r z = y + M.transpose() * shape.support(bestM);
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
                const bool mask[3] = {k != 0, k != 1, k != 2};
                if (coneMin(w, mask) >= best) continue;
                Vector3r p = Vector3r::Zero();
                p[j] = sj * E[j];
                p[l] = sl * E[l];
                const Vector3r x = M * (p - y); // an edge point, shape frame
                // n(theta) = cos sj a_j + sin sl a_l, theta in [0, pi/2]; m = -M n.
                const Vector3r u = -sj * M.col(j), v = -sl * M.col(l);
                const Vector3r mr = radialNormal(shape, x - x.dot(M.col(k)) * M.col(k), u + v);
                Real th0 = std::atan2(mr.dot(v), mr.dot(u));
                th0 = std::clamp(th0, 0.0, M_PI / 2);
                const SupportGap s = minimizeSupportGapOnCircle(shape, x, u, v, th0);
                iterations += s.iterations;
                if (s.theta < 0 || s.theta > M_PI / 2) continue;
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
        const Vector3r w = E - sg.cwiseProduct(z);
        const bool mask[3] = {true, true, true};
        if (coneMin(w, mask) >= best) continue;
        const Vector3r p = sg.cwiseProduct(E);
        const Vector3r x = M * (p - y);
        const SupportGap s = minimizeSupportGap(shape, x, radialNormal(shape, x, -(M * sg)));
        iterations += s.iterations;
        const Vector3r nb = -(M.transpose() * s.m); // normal, box frame
        if ((sg.cwiseProduct(nb).array() < 0).any()) continue;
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
