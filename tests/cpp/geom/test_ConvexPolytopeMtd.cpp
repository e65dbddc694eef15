// The polytope MTD solver against CGAL's hull of the Minkowski difference, its invariances, and the
// stability of its contact point for a box resting on a box.
#include "geom/ConvexPolytopeMtd.hpp"
#include "verification/PolytopeMtdReference.hpp"
#include "verification/PolytopeScenarios.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace pe;
namespace ps = pe::polytope_scenario;

namespace {

constexpr Real depthTol = 1e-10;  // of the size (smaller inradius)
constexpr Real normalTol = 1e-8;  // rad
constexpr Real tieMargin = 1e-11; // of the size: facets this close are equally good answers

Real angle(const Vector3r& a, const Vector3r& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

PolytopeMtd solve(const ps::Config& c, const PolytopeMtdParams& prm = {},
                  const PolytopeMtdWarm* warm = nullptr) {
    return convexPolytopeMtd(PosedPolytope(*c.A->shape, c.posA, c.oriA),
                             PosedPolytope(*c.B->shape, c.posB, c.oriB), prm, warm);
}

reference::PolytopeMtdRef referenceOf(const ps::Config& c) {
    return reference::polytopeMtdReference(ps::worldVertices(*c.A, c.posA, c.oriA),
                                           ps::worldVertices(*c.B, c.posB, c.oriB), tieMargin * c.size,
                                           c.size);
}

Real normalError(const reference::PolytopeMtdRef& ref, const Vector3r& n) {
    Real e = M_PI;
    for (const auto& m : ref.normals)
        e = std::min(e, angle(m, n));
    return e;
}

const ps::Pool& smallPool() {
    static std::mt19937_64 rng(7);
    static const ps::Pool pool(rng, 12, 120);
    return pool;
}

} // namespace

// Every class against the reference: depth within 1e-10 of the size, normal within 1e-8 rad of a
// facet normal that ties for the least (all of them where the minimum is unique). No converged answer
// may be wrong (an unreported failure), and none may be reported as not converged: a pair a hair
// (< 1e-9 of the size) apart facing an edge or vertex of A - B is finished by the closest-feature step.
TEST(ConvexPolytopeMtd, MatchesCgalMinkowskiHullInEveryClass) {
    const int perClass = 1500;
    for (int cls = 0; cls < ps::NumClasses; ++cls) {
        std::mt19937_64 rng(1000 + cls);
        int unreported = 0, notConverged = 0, compared = 0, contacts = 0, patches = 0;
        Real maxDepthErr = 0, maxNormalErr = 0;
        for (int i = 0; i < perClass; ++i) {
            const ps::Config c = ps::draw(cls, rng, smallPool());
            const PolytopeMtd r = solve(c);
            if (!r.converged) {
                ++notConverged;
                continue;
            }
            const auto ref = referenceOf(c);
            const Real de = std::abs(r.depth - ref.depth) / c.size;
            const Real ne = normalError(ref, r.normal);
            maxDepthErr = std::max(maxDepthErr, de);
            if (ref.normalComparable) {
                ++compared;
                maxNormalErr = std::max(maxNormalErr, ne);
            }
            if (r.depth > 1e-9 * c.size) {
                ++contacts;
                patches += r.rule == ContactPointRule::PatchCentroid;
            }
            const bool bad = !std::isfinite(r.depth) || de > depthTol ||
                             (ref.normalComparable && ne > normalTol) || r.touching != (ref.depth >= 0) ||
                             !r.contactPoint.allFinite();
            if (bad && ++unreported <= 3)
                ADD_FAILURE() << ps::className(cls) << " #" << i << ": depth " << r.depth << " vs "
                              << ref.depth << " (size " << c.size << "), normal error " << ne << ", "
                              << c.A->kind << " / " << c.B->kind;
        }
        std::printf("%-12s %5d configurations, max depth error %.2e of size, max normal error %.2e rad (%d "
                    "compared), %d unreported failures, %d not converged, patch rule %d of %d contacts\n",
                    ps::className(cls), perClass, maxDepthErr, maxNormalErr, compared, unreported,
                    notConverged, patches, contacts);
        EXPECT_EQ(unreported, 0) << ps::className(cls);
        EXPECT_EQ(patches, contacts) << ps::className(cls);
        EXPECT_EQ(notConverged, 0) << ps::className(cls);
    }
}

// Box (half sizes 1, 1, 0.5) under a box (0.5, 0.5, 0.5) pressed 1e-3 into it and shifted: the
// overlap patch is [0.2, 1] x [-0.2, 0.8], its centre (0.6, 0.3). Tilting the top box by +-1e-9
// rad about any horizontal axis must leave the point there (no torque spike), and the normal
// within the tilt of the vertical, in any frame.
TEST(ConvexPolytopeMtd, BoxOnBoxContactPointIsPatchCentreAndStableUnderTinyTilts) {
    const ps::TestPolytope lower = ps::makeBox(Vector3r(1, 1, 0.5)),
                           upper = ps::makeBox(Vector3r(0.5, 0.5, 0.5));
    const Real delta = 1e-3;
    std::mt19937_64 rng(3);
    for (int frame = 0; frame < 4; ++frame) {
        const Eigen::Quaterniond g = frame == 0 ? Eigen::Quaterniond::Identity() : ps::randomRotation(rng);
        const Vector3r shift = frame == 0 ? Vector3r::Zero() : Vector3r(0.3, -0.2, 0.1);
        const Vector3r expected = shift + g * Vector3r(0.6, 0.3, 0.5 - delta / 2);
        for (const Real tilt : {0.0, 1e-9, -1e-9}) {
            for (const Vector3r& axis :
                 {Vector3r(1, 0, 0), Vector3r(0, 1, 0), Vector3r(Vector3r(1, 1, 0).normalized())}) {
                const Eigen::Quaterniond q = g * Eigen::Quaterniond(Eigen::AngleAxisd(tilt, axis));
                const PosedPolytope a(*lower.shape, shift, g);
                const PosedPolytope b(*upper.shape, shift + g * Vector3r(0.7, 0.3, 1 - delta), q);
                const PolytopeMtd r = convexPolytopeMtd(a, b);
                ASSERT_TRUE(r.converged);
                EXPECT_EQ(r.rule, ContactPointRule::PatchCentroid);
                EXPECT_LT((r.contactPoint - expected).norm(), 1e-8) << "tilt " << tilt << " frame " << frame;
                EXPECT_LT(angle(r.normal, g * Vector3r::UnitZ()), std::abs(tilt) + 1e-12);
                EXPECT_NEAR(r.depth, delta, 1e-9);
                EXPECT_NEAR(r.patchArea, 0.8 * 1.0, 1e-6);
            }
        }
    }
}

// Rocking the top box from face to edge (tilts -0.01..0.01 rad about y, steps of 1e-5 rad): the
// contact point and normal move continuously. The point's fastest motion is about (depth/tilt^2)
// per rad where the patch narrows to a strip; a rule that jumped between face centre and edge
// (witness points) would move ~0.4 in one step.
TEST(ConvexPolytopeMtd, RockingFromFaceToEdgeMovesContactPointContinuously) {
    const ps::TestPolytope lower = ps::makeBox(Vector3r(1, 1, 0.5)),
                           upper = ps::makeBox(Vector3r(0.5, 0.5, 0.5));
    const PosedPolytope a(*lower.shape, Vector3r::Zero(), Eigen::Quaterniond::Identity());
    Vector3r lastPoint = Vector3r::Zero(), lastNormal = Vector3r::UnitZ();
    Real maxStep = 0, maxTurn = 0;
    const Real step = 1e-5;
    for (int k = -1000; k <= 1000; ++k) {
        const Real tilt = k * step;
        const PosedPolytope b(*upper.shape, Vector3r(0.3, 0.1, 1 - 2e-3),
                              Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Vector3r::UnitY())));
        const PolytopeMtd r = convexPolytopeMtd(a, b);
        ASSERT_TRUE(r.converged && r.depth > 0) << tilt;
        ASSERT_EQ(r.rule, ContactPointRule::PatchCentroid) << tilt;
        if (k > -1000) {
            maxStep = std::max(maxStep, (r.contactPoint - lastPoint).norm());
            maxTurn = std::max(maxTurn, angle(r.normal, lastNormal));
        }
        lastPoint = r.contactPoint;
        lastNormal = r.normal;
    }
    std::printf("rocking: largest contact point step %.3e, largest normal turn %.3e rad per %.0e rad\n",
                maxStep, maxTurn, step);
    EXPECT_LT(maxStep, 0.02);
    EXPECT_LT(maxTurn, step + 1e-12);
}

// Same input, same bits; the pair swapped, the normal flipped and the same depth and point; all
// lengths scaled by 1e-3..1e3, the same answer scaled.
TEST(ConvexPolytopeMtd, DeterministicSwapAndScaleInvariant) {
    std::mt19937_64 rng(11);
    int n = 0;
    for (int i = 0; i < 350; ++i) {
        const int cls = i % ps::NumClasses;
        const ps::Config c = ps::draw(cls, rng, smallPool());
        const PolytopeMtd r1 = solve(c), r2 = solve(c);
        EXPECT_EQ(r1.converged, r2.converged);
        if (!r1.converged) continue; // a touching hair the solver reports as unresolved
        EXPECT_EQ(r1.depth, r2.depth);
        EXPECT_EQ(r1.normal, r2.normal);
        EXPECT_EQ(r1.contactPoint, r2.contactPoint);
        ps::Config s = c;
        std::swap(s.A, s.B);
        std::swap(s.posA, s.posB);
        std::swap(s.oriA, s.oriB);
        const PolytopeMtd rs = solve(s);
        if (!rs.converged) continue;
        EXPECT_NEAR(rs.depth, r1.depth, 1e-12 * c.size) << ps::className(cls);
        const auto ref = referenceOf(c);
        if (ref.normalComparable) {
            EXPECT_LT(normalError(ref, -rs.normal), normalTol) << ps::className(cls);
        }
        if (r1.depth > 0) {
            EXPECT_LT((rs.contactPoint - r1.contactPoint).norm(), 1e-9) << ps::className(cls);
        }
        for (const Real scale : {1e-3, 1e-1, 1e1, 1e3}) {
            const auto scaled = [scale](const ps::TestPolytope& p) {
                std::vector<Vector3r> v;
                for (int k = 0; k < p.shape->numVertices(); ++k)
                    v.push_back(scale * p.shape->vertex(k));
                return ps::makePolytope(v, p.faces, p.kind);
            };
            const ps::TestPolytope A = scaled(*c.A), B = scaled(*c.B);
            const PolytopeMtd rk = convexPolytopeMtd(PosedPolytope(*A.shape, scale * c.posA, c.oriA),
                                                     PosedPolytope(*B.shape, scale * c.posB, c.oriB));
            if (!rk.converged) continue;
            EXPECT_NEAR(rk.depth / scale, r1.depth, depthTol * c.size)
                << ps::className(cls) << " scale " << scale;
            if (ref.normalComparable) {
                EXPECT_LT(normalError(ref, rk.normal), normalTol) << ps::className(cls) << " scale " << scale;
            }
            if (r1.depth > 0) {
                EXPECT_LT((rk.contactPoint / scale - r1.contactPoint).norm(), 1e-8 * c.size)
                    << ps::className(cls);
            }
        }
        ++n;
    }
    EXPECT_GT(n, 340);
}

// Warm start from the previous answer after a small motion: the same answer, in fewer iterations.
TEST(ConvexPolytopeMtd, WarmStartGivesTheSameAnswerInFewerIterations) {
    std::mt19937_64 rng(5);
    long cold = 0, warm = 0;
    for (int i = 0; i < 400; ++i) {
        const int cls = i % ps::NumClasses;
        ps::Config c = ps::draw(cls, rng, smallPool());
        const PolytopeMtd before = solve(c);
        if (!before.converged) continue;
        c.posB += Vector3r(1e-6, -2e-6, 1e-6) * c.size;
        c.oriB = c.oriB * Eigen::Quaterniond(Eigen::AngleAxisd(1e-6, Vector3r::UnitX()));
        const PolytopeMtd rc = solve(c), rw = solve(c, {}, &before.warm);
        if (!rc.converged || !rw.converged) continue;
        EXPECT_NEAR(rw.depth, rc.depth, 1e-12 * c.size);
        cold += rc.iterations;
        warm += rw.iterations;
    }
    std::printf("iterations: cold %ld, warm %ld\n", cold, warm);
    EXPECT_LT(warm, cold);
}

// Iteration limits too small to finish are reported, not hidden behind a number.
TEST(ConvexPolytopeMtd, ReportsNonConvergence) {
    std::mt19937_64 rng(9);
    const ps::TestPolytope A = ps::makeRandomHull(rng, 400, Vector3r(1, .5, .3)),
                           B = ps::makeRandomHull(rng, 400, Vector3r(1, .8, .6));
    const PosedPolytope a(*A.shape, Vector3r::Zero(), ps::randomRotation(rng));
    const PosedPolytope deep(*B.shape, Vector3r(0.1, 0.05, 0), ps::randomRotation(rng));
    const PosedPolytope apart(*B.shape, Vector3r(3, 0.5, 0.2), ps::randomRotation(rng));
    PolytopeMtdParams prm;
    prm.maxEpaIterations = 2;
    const PolytopeMtd r = convexPolytopeMtd(a, deep, prm);
    EXPECT_FALSE(r.converged);
    EXPECT_FALSE(r.warm.valid);
    prm = PolytopeMtdParams{};
    prm.maxGjkIterations = 1;
    EXPECT_FALSE(convexPolytopeMtd(a, apart, prm).converged);
    EXPECT_TRUE(convexPolytopeMtd(a, apart).converged);
    EXPECT_TRUE(convexPolytopeMtd(a, deep).converged);
}

TEST(ConvexPolytope, RejectsBadSurfaces) {
    const std::vector<Vector3r> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    EXPECT_NO_THROW(ConvexPolytope(v, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}));
    EXPECT_THROW(ConvexPolytope(v, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}}), std::invalid_argument);
    EXPECT_THROW(ConvexPolytope(v, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 4}}), std::invalid_argument);
    EXPECT_THROW(ConvexPolytope({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 1}}),
                 std::invalid_argument);
    EXPECT_THROW(ConvexPolytope(v, {{0, 2}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}), std::invalid_argument);
}
