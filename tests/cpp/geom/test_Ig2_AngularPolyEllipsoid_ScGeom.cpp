// The angular particle's contact functors against CGAL's hull of the Minkowski difference (all vertex
// differences), per mesh level and configuration class; their invariances (swapped bodies, rigid
// motion, scale, determinism, warm start) and the stability of face-face contacts.
#include "geom/BoundaryPolytopes.hpp"
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Box_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Facet_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Sphere_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Wall_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"
#include "verification/AngularScenarios.hpp"
#include "verification/PolytopeMtdReference.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace pe;
namespace as = pe::angular_scenario;

namespace {

constexpr Real depthTol = 1e-10;  // of the size (smaller least semi-axis)
constexpr Real normalTol = 1e-8;  // rad
constexpr Real tieMargin = 1e-11; // of the size: facets this close are equally good answers

Real angle(const Vector3r& a, const Vector3r& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

Pose poseOf(const Vector3r& c, const Eigen::Quaterniond& q) {
    return {c, q, c + q * Vector3r(0.01, -0.02, 0.03)}; // a centroid off the centre, for the branches
}

bool solve(const as::Config& c, ScGeom& g, AngularContactWarm* warm = nullptr) {
    return Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(*c.A, poseOf(c.posA, c.oriA), *c.B,
                                                                    poseOf(c.posB, c.oriB), warm, g);
}

reference::PolytopeMtdRef referenceOf(const as::Config& c) {
    return reference::polytopeMtdReference(as::worldVertices(*c.A, c.posA, c.oriA),
                                           as::worldVertices(*c.B, c.posB, c.oriB), tieMargin * c.size,
                                           c.size);
}

Real normalError(const reference::PolytopeMtdRef& ref, const Vector3r& n) {
    Real e = M_PI;
    for (const auto& m : ref.normals)
        e = std::min(e, angle(m, n));
    return e;
}

const as::Pool& poolOf(int level) {
    static std::vector<std::unique_ptr<as::Pool>> pools;
    if (pools.empty())
        for (int l = 0; l <= 3; ++l) {
            std::mt19937_64 rng(40 + l);
            pools.push_back(std::make_unique<as::Pool>(rng, l, 6));
        }
    return *pools[level];
}

// Bound rejections give minus a lower bound of the gap (>= the true signed depth, < 0); anything
// else is the MTD and must match the reference.
struct Tally {
    int n = 0, unreported = 0, notConverged = 0, compared = 0, rejected = 0;
    Real maxDe = 0, maxNe = 0;
    void check(const char* what, int i, const ScGeom& g, bool contact, const reference::PolytopeMtdRef& ref,
               Real size, bool rejectedByBound) {
        ++n;
        if (!g.converged) {
            ++notConverged;
            return;
        }
        bool bad;
        if (rejectedByBound) {
            ++rejected;
            bad =
                !(ref.depth < 0 && g.penetrationDepth < 0 && g.penetrationDepth >= ref.depth - 1e-14 * size);
        } else {
            const Real de = std::abs(g.penetrationDepth - ref.depth) / size, ne = normalError(ref, g.normal);
            maxDe = std::max(maxDe, de);
            if (ref.normalComparable) {
                ++compared;
                maxNe = std::max(maxNe, ne);
            }
            bad = !(de <= depthTol) || (ref.normalComparable && !(ne <= normalTol)) ||
                  contact != (ref.depth > 0 && g.penetrationDepth > 0) || !g.contactPoint.allFinite();
        }
        if (bad && ++unreported <= 3)
            ADD_FAILURE() << what << " #" << i << ": depth " << g.penetrationDepth << " vs " << ref.depth
                          << " (size " << size << "), normal error " << normalError(ref, g.normal);
    }
};

} // namespace

// Every level 0..3 and class against the reference: depth within 1e-10 of the size, normal within
// 1e-8 rad of a facet normal tying for the least; no converged answer wrong, none unconverged.
// Level 3 (258 vertices: 66564 differences per hull) gets fewer configurations.
TEST(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom, MatchesCgalMinkowskiHullPerLevelAndClass) {
    const int perClass[4] = {200, 100, 30, 4};
    for (int level = 0; level <= 3; ++level) {
        for (int cls = 0; cls < as::NumClasses; ++cls) {
            std::mt19937_64 rng(100 * level + cls);
            Tally t;
            for (int i = 0; i < perClass[level]; ++i) {
                const as::Config c = as::draw(cls, rng, poolOf(level));
                ScGeom g;
                const bool contact = solve(c, g);
                t.check(as::className(cls), i, g, contact, referenceOf(c), c.size,
                        g.converged && g.iterations == 0);
                if (contact) {
                    EXPECT_LT((g.branch1 - (g.contactPoint - poseOf(c.posA, c.oriA).centroid)).norm(), 1e-15);
                    EXPECT_LT((g.branch2 - (g.contactPoint - poseOf(c.posB, c.oriB).centroid)).norm(), 1e-15);
                }
            }
            std::printf("level %d %-12s %4d: max depth error %.2e, max normal error %.2e rad (%d compared), "
                        "%d rejected by bounds, %d unreported, %d not converged\n",
                        level, as::className(cls), t.n, t.maxDe, t.maxNe, t.compared, t.rejected,
                        t.unreported, t.notConverged);
            EXPECT_EQ(t.unreported, 0) << level << " " << as::className(cls);
            EXPECT_EQ(t.notConverged, 0) << level << " " << as::className(cls);
        }
    }
}

// Swapped bodies: flipped normal, same depth and point. Rigid motion of both: the same depth, the
// normal and point moved. Semi-axes and positions scaled by 1e-3..1e3: the answer scaled. The same
// input twice: the same bits; warm-started from the last answer after a tiny motion: the cold answer.
TEST(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom, SwapRigidMotionScaleAndDeterminism) {
    std::mt19937_64 rng(17);
    int n = 0;
    for (int i = 0; i < 140; ++i) {
        const int cls = i % as::NumClasses, level = (i / as::NumClasses) % 3;
        const as::Config c = as::draw(cls, rng, poolOf(level));
        ScGeom g1, g2;
        const bool k1 = solve(c, g1), k2 = solve(c, g2);
        ASSERT_TRUE(g1.converged) << as::className(cls);
        EXPECT_EQ(k1, k2);
        EXPECT_EQ(g1.penetrationDepth, g2.penetrationDepth);
        EXPECT_EQ(g1.normal, g2.normal);
        EXPECT_EQ(g1.contactPoint, g2.contactPoint);
        if (!k1) continue;
        const auto ref = referenceOf(c);
        as::Config s = c;
        std::swap(s.A, s.B);
        std::swap(s.posA, s.posB);
        std::swap(s.oriA, s.oriB);
        ScGeom gs;
        EXPECT_TRUE(solve(s, gs));
        EXPECT_NEAR(gs.penetrationDepth, g1.penetrationDepth, 1e-12 * c.size) << as::className(cls);
        if (ref.normalComparable) {
            EXPECT_LT(normalError(ref, -gs.normal), normalTol) << as::className(cls);
        }
        EXPECT_LT((gs.contactPoint - g1.contactPoint).norm(), 1e-9 * c.size) << as::className(cls);

        const Eigen::Quaterniond q = as::randomRotation(rng);
        const Vector3r t(0.7, -1.3, 2.1);
        as::Config m = c;
        m.posA = q * c.posA + t;
        m.posB = q * c.posB + t;
        m.oriA = q * c.oriA;
        m.oriB = q * c.oriB;
        ScGeom gm;
        EXPECT_TRUE(solve(m, gm));
        EXPECT_NEAR(gm.penetrationDepth, g1.penetrationDepth, 1e-12 * c.size) << as::className(cls);
        if (ref.normalComparable) {
            EXPECT_LT(normalError(ref, q.inverse() * gm.normal), normalTol);
        }
        EXPECT_LT((q.inverse() * (gm.contactPoint - t) - g1.contactPoint).norm(), 1e-9 * c.size)
            << as::className(cls);

        for (const Real scale : {1e-3, 1e-1, 1e1, 1e3}) {
            std::array<Real, 6> a = c.A->semiAxes(), b = c.B->semiAxes();
            for (auto& x : a)
                x *= scale;
            for (auto& x : b)
                x *= scale;
            const AngularPolyEllipsoid A(a, c.A->level()), B(b, c.B->level());
            ScGeom gk;
            EXPECT_TRUE(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(
                A, poseOf(scale * c.posA, c.oriA), B, poseOf(scale * c.posB, c.oriB), nullptr, gk));
            EXPECT_NEAR(gk.penetrationDepth / scale, g1.penetrationDepth, depthTol * c.size)
                << as::className(cls) << " scale " << scale;
            if (ref.normalComparable) {
                EXPECT_LT(normalError(ref, gk.normal), normalTol);
            }
            EXPECT_LT((gk.contactPoint / scale - g1.contactPoint).norm(), 1e-8 * c.size)
                << as::className(cls);
        }

        AngularContactWarm warm;
        ScGeom first;
        solve(c, first, &warm);
        as::Config moved = c;
        moved.posB += Vector3r(1e-7, -2e-7, 1e-7) * c.size;
        moved.oriB = c.oriB * Eigen::Quaterniond(Eigen::AngleAxisd(1e-7, Vector3r::UnitX()));
        ScGeom cold, hot;
        solve(moved, cold);
        solve(moved, hot, &warm);
        ASSERT_TRUE(hot.converged);
        EXPECT_NEAR(hot.penetrationDepth, cold.penetrationDepth, 1e-12 * c.size) << as::className(cls);
        ++n;
    }
    EXPECT_GT(n, 70);
}

// Cheap rejections: pairs whose smooth circumscribing particles are apart never run the solver, and
// their reported depth is negative and no deeper than the exact one.
TEST(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom, SmoothBoundRejectsOnlySeparatedPairs) {
    std::mt19937_64 rng(23);
    int rejected = 0;
    for (int i = 0; i < 300; ++i) {
        const as::Config c = as::draw(as::Separated, rng, poolOf(2));
        ScGeom g;
        EXPECT_FALSE(solve(c, g));
        const PolytopeMtd r = convexPolytopeMtd(as::posedA(c), as::posedB(c));
        ASSERT_TRUE(r.converged);
        EXPECT_LT(g.penetrationDepth, 0);
        EXPECT_GE(g.penetrationDepth, r.depth - 1e-14);
        rejected += g.iterations == 0;
    }
    EXPECT_GT(rejected, 30);
}

namespace {

// A particle turned so that mesh face f faces -z, its face centroid at height zFace above (x0, y0).
as::Config restingOnFace(const AngularPolyEllipsoid& s, int f, Real zFace) {
    as::Config c;
    c.A = c.B = &s;
    c.oriB = Eigen::Quaterniond::FromTwoVectors(as::faceNormal(s, f), -Vector3r::UnitZ());
    c.posB = Vector3r(0.1, -0.2, zFace) - c.oriB * as::faceCentroid(s, f);
    return c;
}

} // namespace

// Exact against the lowest vertex by brute force, every sense; a face resting on the wall gets the
// centroid of the particle's section (the face patch, up to the depth), continuous under +-1e-9 rad
// tilts: the point moves by no more than the tilt's own effect (tilt x size), the torque arm too.
TEST(Ig2_Wall_AngularPolyEllipsoid_ScGeom, ExactDepthAndStableFacePatch) {
    std::mt19937_64 rng(31);
    for (int i = 0; i < 200; ++i) {
        const AngularPolyEllipsoid& s = poolOf(i % 4).pick(rng);
        const Eigen::Quaterniond q = as::randomRotation(rng);
        const Vector3r c(0.3, -0.1, std::uniform_real_distribution<double>(-0.8, 0.8)(rng));
        for (const int sense : {-1, 0, 1}) {
            const Wall wall{2, 0.05, sense};
            ScGeom g;
            int warm = -1;
            Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(wall, s, poseOf(c, q), g, &warm);
            Real lo = 1e300, hi = -1e300;
            for (const auto& x : as::worldVertices(s, c, q)) {
                lo = std::min(lo, x.z());
                hi = std::max(hi, x.z());
            }
            const Real dPlus = wall.position - lo, dMinus = hi - wall.position;
            const bool plus = sense == 1 || (sense == 0 && dPlus < dMinus);
            EXPECT_EQ(g.penetrationDepth, plus ? dPlus : dMinus);
            EXPECT_EQ(g.normal, Vector3r(0, 0, plus ? 1 : -1));
            EXPECT_NEAR(g.normal.dot(g.contactPoint),
                        (plus ? 1 : -1) * wall.position - g.penetrationDepth / 2, 1e-14);
        }
    }
    for (int level = 1; level <= 3; ++level) {
        const AngularPolyEllipsoid& s = poolOf(level).pick(rng);
        const int f = std::uniform_int_distribution<int>(0, s.mesh().faceCount() - 1)(rng);
        const Real delta = 1e-6;
        const as::Config c = restingOnFace(s, f, -delta);
        const Wall wall{2, 0, 1};
        ScGeom g0;
        ASSERT_TRUE(Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(wall, s, poseOf(c.posB, c.oriB), g0));
        const Vector3r faceCentre = c.posB + c.oriB * as::faceCentroid(s, f);
        // The section at delta/2 above the face is the face grown by O(delta).
        EXPECT_LT((g0.contactPoint - faceCentre).head<2>().norm(), 1e3 * delta) << level;
        for (int k = 0; k < 8; ++k) {
            const Real tilt = (k % 2 ? 1 : -1) * 1e-9;
            const Vector3r axis(std::cos(0.7 * k), std::sin(0.7 * k), 0);
            const Eigen::Quaterniond t(Eigen::AngleAxisd(tilt, axis));
            const Pose p = poseOf(faceCentre + t * (c.posB - faceCentre), t * c.oriB);
            ScGeom g;
            ASSERT_TRUE(Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(wall, s, p, g));
            EXPECT_LT((g.contactPoint - g0.contactPoint).norm(), 10 * 1e-9) << level;
            EXPECT_LT((g.branch2.cross(g.normal) - g0.branch2.cross(g0.normal)).norm(), 10 * 1e-9) << level;
        }
    }
}

// One angular particle resting on another's face (B's face f onto A's face h, pressed 1e-6): under
// +-1e-9 rad tilts of B the normal stays within the tilt of A's face normal (no jitter between the two
// faces' directions beyond their own angle), the contact point and the torque arm move by no more
// than the tilt's own effect.
TEST(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom, FaceOnFaceIsStableUnderTinyTilts) {
    std::mt19937_64 rng(37);
    for (int level = 1; level <= 3; ++level) {
        const AngularPolyEllipsoid& lower = poolOf(level).pick(rng);
        const AngularPolyEllipsoid& upper = poolOf(level).pick(rng);
        const int h = std::uniform_int_distribution<int>(0, lower.mesh().faceCount() - 1)(rng);
        const int f = std::uniform_int_distribution<int>(0, upper.mesh().faceCount() - 1)(rng);
        const Eigen::Quaterniond qa =
            Eigen::Quaterniond::FromTwoVectors(as::faceNormal(lower, h), Vector3r::UnitZ());
        const Vector3r top = qa * as::faceCentroid(lower, h);
        // Upper's face (smaller or not) centred on lower's, pressed 1e-6.
        as::Config c = restingOnFace(upper, f, top.z() - 1e-6);
        c.posB += Vector3r(top.x(), top.y(), 0) - Vector3r(0.1, -0.2, 0);
        const Pose pa = poseOf(Vector3r::Zero(), qa);
        ScGeom g0;
        ASSERT_TRUE(Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(
            lower, pa, upper, poseOf(c.posB, c.oriB), nullptr, g0));
        EXPECT_LT(angle(g0.normal, Vector3r::UnitZ()), 1e-12) << level;
        EXPECT_NEAR(g0.penetrationDepth, 1e-6, 1e-12);
        const Vector3r pivot(top.x(), top.y(), top.z());
        c.size = std::min(as::leastSemiAxis(lower), as::leastSemiAxis(upper));
        Real minSin = 1;
        const Eigen::Vector3i tA = lower.mesh().faces()[h], tB = upper.mesh().faces()[f];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                const Vector3r eA = qa * (lower.vertex(tA[(i + 1) % 3]) - lower.vertex(tA[i]));
                const Vector3r eB = c.oriB * (upper.vertex(tB[(j + 1) % 3]) - upper.vertex(tB[j]));
                minSin = std::min(minSin, eA.normalized().cross(eB.normalized()).norm());
            }
        for (int k = 0; k < 8; ++k) {
            const Real tilt = (k % 2 ? 1 : -1) * 1e-9;
            const Eigen::Quaterniond t(
                Eigen::AngleAxisd(tilt, Vector3r(std::cos(0.9 * k), std::sin(0.9 * k), 0)));
            ScGeom g;
            AngularContactWarm warm;
            const Pose pb = poseOf(pivot + t * (c.posB - pivot), t * c.oriB);
            ASSERT_TRUE(
                Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(lower, pa, upper, pb, &warm, g));
            // The normal is a CSO facet's: A's face (z), B's (tilted by the tilt) or an edge-edge one
            // between them, e_A x e_B, off z by at most tilt / sin(angle of the edges).
            EXPECT_LT(angle(g.normal, Vector3r::UnitZ()), 1e-9 / minSin + 1e-12) << level;
            const auto ref = reference::polytopeMtdReference(as::worldVertices(lower, pa.centre, pa.ori),
                                                             as::worldVertices(upper, pb.centre, pb.ori),
                                                             tieMargin * c.size, c.size);
            EXPECT_LT(normalError(ref, g.normal), normalTol) << level;
            EXPECT_NEAR(g.penetrationDepth, ref.depth, depthTol * c.size) << level;
            EXPECT_LT((g.contactPoint - g0.contactPoint).norm(), 10 * 1e-9) << level;
            EXPECT_LT((g.branch2.cross(g.normal) - g0.branch2.cross(g0.normal)).norm(), 10 * 1e-9) << level;
        }
    }
}

// Box, sphere, facet and PFacet against the reference hull of their vertices (the point, the triangle)
// minus the particle's, the radius added: the same accuracy as the angular pair.
TEST(Ig2_Boundary_AngularPolyEllipsoid_ScGeom, MatchesCgalMinkowskiHull) {
    std::mt19937_64 rng(41);
    std::normal_distribution<double> gauss;
    Tally box, sphere, facet;
    for (int i = 0; i < 240; ++i) {
        const int level = i % 3;
        const AngularPolyEllipsoid& s = poolOf(level).pick(rng);
        const Eigen::Quaterniond q = as::randomRotation(rng);
        const Vector3r c(gauss(rng), gauss(rng), gauss(rng));
        const Real size = as::leastSemiAxis(s);
        const Vector3r u = Vector3r(gauss(rng), gauss(rng), gauss(rng)).normalized();
        const PosedAngularPolyEllipsoid p(s, c, q);
        const Real hB = -u.dot(p.vertex(p.support(-u)) - c); // particle's reach against u
        // Overlaps from -0.3 to 0.3 of the size, half of them tiny.
        const Real delta =
            (i % 2 ? 1 : -1) * (i % 4 < 2 ? as::logUniform(rng, 1e-9, 1e-3) : 0.3 * (i % 7) / 6) * size;
        const auto check = [&](Tally& t, const char* what, const std::vector<Vector3r>& A, Real radius,
                               const ScGeom& g, bool contact) {
            auto ref = reference::polytopeMtdReference(A, as::worldVertices(s, c, q), tieMargin * size, size);
            ref.depth += radius;
            t.check(what, i, g, contact, ref, size, g.converged && g.iterations == 0);
        };
        {
            const Box b{c - u * (hB + 0.4 - delta), Vector3r(0.4, 0.6, 0.4), as::randomRotation(rng)};
            ScGeom g;
            AngularContactWarm w;
            const bool k = Ig2_Box_AngularPolyEllipsoid_ScGeom::go(b, s, poseOf(c, q), &w, g);
            std::vector<Vector3r> v;
            const PosedBox pb(b);
            for (int j = 0; j < 8; ++j)
                v.push_back(pb.vertex(j));
            check(box, "box", v, 0, g, k);
        }
        {
            const Real r = 0.2;
            const Sphere sp{c - u * (hB + r - delta), r};
            ScGeom g;
            const bool k = Ig2_Sphere_AngularPolyEllipsoid_ScGeom::go(sp, s, poseOf(c, q), nullptr, g);
            check(sphere, "sphere", {sp.center}, r, g, k);
            // The overlap along u bounds the minimum over directions.
            if (k) {
                EXPECT_LE(g.penetrationDepth, delta + 1e-12 * size);
            }
        }
        {
            const Real r = i % 3 == 0 ? 0.0 : 0.05;
            const Vector3r t1 = u.unitOrthogonal(), t2 = u.cross(t1);
            const Vector3r base = c - u * (hB + r - delta) + 0.1 * gauss(rng) * t1;
            Facet fa{{base - 0.5 * t1 - 0.4 * t2, base + 0.6 * t1 - 0.3 * t2, base + 0.1 * t1 + 0.7 * t2}, r};
            ScGeom g;
            const bool k = Ig2_Facet_AngularPolyEllipsoid_ScGeom::go(fa, base, s, poseOf(c, q), nullptr, g);
            check(facet, "facet", {fa.v[0], fa.v[1], fa.v[2]}, r, g, k);
        }
    }
    for (const auto& [name, t] :
         {std::pair<const char*, Tally*>{"box", &box}, {"sphere", &sphere}, {"facet", &facet}}) {
        std::printf(
            "%-7s %4d: max depth error %.2e, max normal error %.2e rad (%d compared), %d rejected, %d "
            "unreported, %d not converged\n",
            name, t->n, t->maxDe, t->maxNe, t->compared, t->rejected, t->unreported, t->notConverged);
        EXPECT_EQ(t->unreported, 0) << name;
        EXPECT_EQ(t->notConverged, 0) << name;
    }
}

// A face resting on a large facet (radius 0) or PFacet (0.05), pressed 1e-6: normal +z, depth 1e-6,
// the contact point over the face's centre (the section at the mid-plane is the face grown by O(depth))
// and continuous under +-1e-9 rad tilts, as on a wall.
TEST(Ig2_Facet_AngularPolyEllipsoid_ScGeom, FaceRestingOnFacetIsStable) {
    std::mt19937_64 rng(43);
    for (const Real r : {0.0, 0.05}) {
        for (int level = 1; level <= 3; ++level) {
            const AngularPolyEllipsoid& s = poolOf(level).pick(rng);
            const int f = std::uniform_int_distribution<int>(0, s.mesh().faceCount() - 1)(rng);
            const as::Config c = restingOnFace(s, f, r - 1e-6);
            const Facet facet{{Vector3r(-5, -5, 0), Vector3r(5, -5, 0), Vector3r(0, 5, 0)}, r};
            const Vector3r faceCentre = c.posB + c.oriB * as::faceCentroid(s, f);
            ScGeom g0;
            ASSERT_TRUE(Ig2_Facet_AngularPolyEllipsoid_ScGeom::go(facet, Vector3r::Zero(), s,
                                                                  poseOf(c.posB, c.oriB), nullptr, g0));
            EXPECT_LT(angle(g0.normal, Vector3r::UnitZ()), 1e-12);
            EXPECT_NEAR(g0.penetrationDepth, 1e-6, 1e-12);
            EXPECT_LT((g0.contactPoint - faceCentre).head<2>().norm(), 1e-3) << level;
            EXPECT_NEAR(g0.contactPoint.z(), r - 0.5e-6, 1e-12);
            for (int k = 0; k < 6; ++k) {
                const Real tilt = (k % 2 ? 1 : -1) * 1e-9;
                const Eigen::Quaterniond t(Eigen::AngleAxisd(tilt, Vector3r(std::cos(k), std::sin(k), 0)));
                ScGeom g;
                ASSERT_TRUE(Ig2_Facet_AngularPolyEllipsoid_ScGeom::go(
                    facet, Vector3r::Zero(), s, poseOf(faceCentre + t * (c.posB - faceCentre), t * c.oriB),
                    nullptr, g));
                EXPECT_LT((g.contactPoint - g0.contactPoint).norm(), 10 * 1e-9) << level << " r " << r;
                EXPECT_LT((g.branch2.cross(g.normal) - g0.branch2.cross(g0.normal)).norm(), 10 * 1e-9);
            }
        }
    }
}

// Rocking a level-2 particle resting on a face from -0.02 to 0.02 rad about a horizontal axis through
// the face centre, pressed 1e-4 into a wall: the contact point moves continuously. With steps of 2e-5
// and of 5e-6 rad the largest step of the point shrinks with the step (a jump, as the lowest-vertex
// rule makes when the lowest vertex changes, would stay the same size, about a face's).
TEST(Ig2_Wall_AngularPolyEllipsoid_ScGeom, RockingFromFaceToEdgeMovesContactPointContinuously) {
    const AngularPolyEllipsoid s({0.9, 0.7, 0.6, 0.8, 0.5, 0.45}, 2);
    const int f = 5;
    const as::Config c = restingOnFace(s, f, -1e-4);
    const Vector3r faceCentre = c.posB + c.oriB * as::faceCentroid(s, f);
    const Wall wall{2, 0, 1};
    const auto largestStep = [&](int steps) {
        Vector3r last = Vector3r::Zero();
        Real maxStep = 0;
        int warm = -1;
        for (int k = -steps; k <= steps; ++k) {
            const Eigen::Quaterniond t(Eigen::AngleAxisd(0.02 * k / steps, Vector3r(0.6, 0.8, 0)));
            ScGeom g;
            EXPECT_TRUE(Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(
                wall, s, poseOf(faceCentre + t * (c.posB - faceCentre), t * c.oriB), g, &warm));
            if (k > -steps) maxStep = std::max(maxStep, (g.contactPoint - last).norm());
            last = g.contactPoint;
        }
        return maxStep;
    };
    const Real coarse = largestStep(1000), fine = largestStep(4000);
    std::printf("wall rocking: largest contact point step %.3e per 2e-5 rad, %.3e per 5e-6 rad\n", coarse,
                fine);
    EXPECT_LT(fine, 0.5 * coarse);
}
