#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"

#include "geom/OverlapMinimiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pe {

namespace {

// All six semi-axes equal: their extremes are (one comparison, not five).
bool isSphere(const PolyEllipsoid& s) {
    return s.maxSemiAxis() == s.minSemiAxis();
}

void fillBranches(const Pose& p1, const Pose& p2, ScGeom& out) {
    out.branch1 = out.contactPoint - p1.centroid;
    out.branch2 = out.contactPoint - p2.centroid;
}

// YADE's Ig2_Sphere_Sphere_ScGeom: depth r1 + r2 - |d|, normal d/|d|, point pos1 + (r1 - depth/2) n.
bool sphereSphere(Real r1, Real r2, const Pose& p1, const Pose& p2, const Vector3r& d, ScGeom& out) {
    const Real dist = d.norm();
    out.normal = dist > 0 ? Vector3r(d / dist) : Vector3r::UnitX();
    out.penetrationDepth = r1 + r2 - dist;
    out.converged = true;
    out.iterations = 0;
    if (!(out.penetrationDepth > 0)) return false;
    out.contactPoint = p1.centre + (r1 - 0.5 * out.penetrationDepth) * out.normal;
    fillBranches(p1, p2, out);
    out.radii1[0] = out.radii1[1] = r1;
    out.radii2[0] = out.radii2[1] = r2;
    return true;
}

void curvatureRadii(const PolyEllipsoid& s, const Vector3r& x, Real* radii) {
    const auto c = s.curvatures(x);
    radii[0] = 1 / c.k1;
    radii[1] = 1 / c.k2;
}

} // namespace

bool Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(const PolyEllipsoid& s1, const Pose& p1,
                                                const PolyEllipsoid& s2, const Pose& p2,
                                                const Vector3r* warmNormal, const Ig2Params& prm,
                                                ScGeom& out) {
    const Vector3r dG = p2.centre - p1.centre;
    if (isSphere(s1) && isSphere(s2))
        return sphereSphere(s1.maxSemiAxis(), s2.maxSemiAxis(), p1, p2, dG, out);

    // Bounding spheres apart: g(d/|d|) <= R1 + R2 - |d| < 0 already proves it.
    const Real rSum = s1.maxSemiAxis() + s2.maxSemiAxis();
    const Real dist2 = dG.squaredNorm();
    if (dist2 > rSum * rSum) {
        const Real dist = std::sqrt(dist2);
        out.normal = dG / dist;
        out.penetrationDepth = rSum - dist;
        out.converged = true;
        out.iterations = 0;
        return false;
    }

    OverlapProblem pb;
    pb.set(s1, s2, p1.ori, p2.ori, dG);
    const Real scale = std::min(s1.minSemiAxis(), s2.minSemiAxis());
    const OverlapMinimiserParams mp{prm.tolerance * scale, prm.maxIterations, true};

    // A converged overlap into out.
    const auto fill = [&](const OverlapMinimiserResult& r, int its) {
        out.iterations = its;
        out.converged = true;
        out.normal = r.n;
        out.penetrationDepth = r.g;
        // Midway between the touching points: for spheres exactly YADE's pos1 + (r1 - depth/2) n.
        out.contactPoint = 0.5 * (p1.centre + p2.centre + r.turned);
        fillBranches(p1, p2, out);
        if (prm.wantRadii) {
            curvatureRadii(s1, r.s1, out.radii1);
            curvatureRadii(s2, r.s2, out.radii2);
        }
        return true;
    };
    OverlapMinimiserResult best;
    best.status = OverlapStatus::NotConverged;
    int iterations = 0;
    bool haveWarm = false;
    if (warmNormal) {
        const Real wn2 = warmNormal->squaredNorm();
        if (wn2 > 0 && std::isfinite(wn2)) {
            haveWarm = true;
            // A separated pair usually stays separated by its last plane: this first g ends it.
            OverlapPoint start;
            RawOverlap raw;
            evaluateRaw(pb, *warmNormal, start, raw);
            if (raw.gm < 0) {
                const Real inv = 1 / std::sqrt(wn2);
                out.normal = *warmNormal * inv;
                out.penetrationDepth = raw.gm * inv;
                out.converged = true;
                out.iterations = 0;
                return false;
            }
            finishOverlap(*warmNormal, wn2, raw, start);
            // The result is used where it lands (a copy into best would sit between the solve and
            // the contact point on the common path).
            const OverlapMinimiserResult w = minimiseOverlap(pb, start, mp);
            if (w.status == OverlapStatus::Overlap) return fill(w, w.iterations);
            if (w.status == OverlapStatus::Separated) {
                out.normal = w.n;
                out.penetrationDepth = w.g;
                out.converged = true;
                out.iterations = w.iterations;
                return false;
            }
            best = w;
            iterations += w.iterations;
        }
    }
    if (!haveWarm || best.status == OverlapStatus::NotConverged) {
        // Candidate starts: centre line, then each particle's axes.
        constexpr int maxCand = 13;
        Vector3r cand[maxCand];
        int nc = 0;
        const Real dn = dG.norm();
        if (dn > 0) cand[nc++] = dG / dn;
        for (int i = 0; i < 3; ++i) {
            const Vector3r e1 = pb.axis(0, i), e2 = pb.axis(1, i);
            cand[nc++] = e1;
            cand[nc++] = -e1;
            cand[nc++] = e2;
            cand[nc++] = -e2;
        }
        Real val[maxCand];
        for (int k = 0; k < nc; ++k) {
            val[k] = overlapValue(pb, cand[k]);
            if (val[k] < 0) {
                out.normal = cand[k];
                out.penetrationDepth = val[k];
                out.converged = true;
                out.iterations = iterations;
                return false;
            }
        }
        bool used[maxCand] = {};
        const int firstRuns = std::max(1, prm.coldStarts); // at least one, or best would be empty
        for (int run = 0; run < std::max(firstRuns, prm.deepStarts); ++run) {
            if (run >= firstRuns &&
                !(best.status == OverlapStatus::Overlap && best.g > prm.deepOverlap * scale))
                break;
            // Next best candidate not within ~0.3 rad of one already used.
            int pick = -1;
            for (int k = 0; k < nc; ++k) {
                if (used[k] || (pick >= 0 && !(val[k] < val[pick]))) continue;
                bool near = false;
                for (int j = 0; j < nc && !near; ++j)
                    near = used[j] && cand[j].dot(cand[k]) > 0.955;
                if (!near) pick = k;
            }
            if (pick < 0) break;
            used[pick] = true;
            const OverlapMinimiserResult r = minimiseOverlap(pb, cand[pick], mp);
            iterations += r.iterations;
            if (r.status == OverlapStatus::Separated) {
                best = r;
                break;
            }
            if (r.status == OverlapStatus::Overlap && (best.status != OverlapStatus::Overlap || r.g < best.g))
                best = r;
        }
    }

    if (best.status == OverlapStatus::Overlap) return fill(best, iterations);
    out.iterations = iterations;
    out.converged = best.status != OverlapStatus::NotConverged;
    out.normal = best.n;
    out.penetrationDepth = best.g;
    return false;
}

} // namespace pe
