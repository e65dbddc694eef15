// The overlap minimiser's warm path: how many models and evaluations a warm start costs (a count that
// must not regress: it is the contact's run time), and the last step taken on the model, to second or
// third order (the support points, their rotated sum and g), against a full evaluation at the normal
// it returns and against a solve converged far below the tolerance.
#include "geom/OverlapMinimiser.hpp"
#include "verification/ContactScenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace pe {
namespace {

using scenario::Config;
using scenario::ShapeClass;

struct Solved {
    OverlapProblem pb;
    OverlapMinimiserResult r;
    Real scale;
};

// One model and one evaluation: the least a warm start takes (its own evaluation, no step evaluated).
bool inOne(const OverlapMinimiserResult& r) {
    return r.iterations == 1 && r.evaluations == 1;
}
// Two models and two evaluations: one Newton step evaluated.
bool inTwo(const OverlapMinimiserResult& r) {
    return r.iterations == 2 && r.evaluations == 2;
}

Solved warmSolve(ShapeClass cls, Real angle, std::mt19937_64& rng) {
    const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 1e-2), rng);
    Solved s;
    s.pb.set(c.s1, c.s2, c.p1.ori, c.p2.ori, c.p2.centre - c.p1.centre);
    s.scale = c.scale;
    const Vector3r warm = scenario::perturb(c.normal, angle, rng);
    s.r = minimiseOverlap(s.pb, warm, OverlapMinimiserParams{1e-12 * c.scale, 50, true});
    return s;
}

// Warm starts of a shallow contact of a smooth class, one model and one evaluation (the start's) when
// 1e-5 rad off, the step ended to third order (finishCubically); two of each when 1e-3 rad off, one
// Newton step evaluated and the last one on the model.
TEST(OverlapMinimiser, WarmStartCostsOneModelNearAndTwoFar) {
    struct Want {
        ShapeClass cls;
        double near, far;
    }; // least shares in one and in two
    for (const Want& w :
         {Want{ShapeClass::Ellipsoid, 0.97, 0.97}, Want{ShapeClass::PolyEllipsoid, 0.97, 0.97},
          Want{ShapeClass::Needle, 0.75, 0.95}}) {
        std::mt19937_64 rng(71 + static_cast<int>(w.cls));
        int one = 0, two = 0;
        const int n = 400;
        for (int i = 0; i < n; ++i) {
            const Solved s = warmSolve(w.cls, 1e-5, rng);
            ASSERT_EQ(s.r.status, OverlapStatus::Overlap) << scenario::name(w.cls) << " #" << i;
            EXPECT_LE(s.r.iterations, 2) << scenario::name(w.cls) << " #" << i;
            one += inOne(s.r);
            const Solved f = warmSolve(w.cls, 1e-3, rng);
            ASSERT_EQ(f.r.status, OverlapStatus::Overlap) << scenario::name(w.cls) << " #" << i;
            EXPECT_LE(f.r.iterations, 3) << scenario::name(w.cls) << " #" << i;
            two += inTwo(f.r);
        }
        std::printf(
            "  %-14s warm 1e-5 rad: %d of %d in one model and one evaluation; 1e-3 rad: %d in two of each\n",
            scenario::name(w.cls), one, n, two);
        EXPECT_GE(one, w.near * n) << scenario::name(w.cls);
        EXPECT_GE(two, w.far * n) << scenario::name(w.cls);
    }
}

// The third-order last step against a solve converged far below the tolerance, over every class, warm
// starts 1e-6..3e-5 rad off: those that ended in one model and one evaluation (most: counted) have
// the converged normal to within 100 tol/(h1 + h2) (the contact point's share, as finishLinearly's
// bound), g as an evaluation at their normal gives it to within the tolerance and support points to
// within 1e-10 of the scale (the model's h4 term is held to the tolerance).
TEST(OverlapMinimiser, AThirdOrderLastStepMatchesAConvergedSolve) {
    std::mt19937_64 rng(89);
    int one = 0;
    const int n = 3500;
    for (int i = 0; i < n; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 1e-2), rng);
        OverlapProblem pb;
        pb.set(c.s1, c.s2, c.p1.ori, c.p2.ori, c.p2.centre - c.p1.centre);
        const Real tol = 1e-12 * c.scale;
        const OverlapMinimiserResult r =
            minimiseOverlap(pb, scenario::perturb(c.normal, scenario::logUniform(rng, 1e-6, 3e-5), rng),
                            OverlapMinimiserParams{tol, 50, true});
        ASSERT_EQ(r.status, OverlapStatus::Overlap) << scenario::name(cls) << " #" << i;
        if (!inOne(r)) continue;
        ++one;
        const OverlapMinimiserResult ref =
            minimiseOverlap(pb, r.n, OverlapMinimiserParams{1e-4 * tol, 50, true});
        OverlapPoint pt;
        evaluateOverlap(pb, r.n, pt);
        EXPECT_LE((r.n - ref.n).norm(), 100 * tol / lanes::sum(pt.h)) << scenario::name(cls) << " #" << i;
        EXPECT_NEAR(pt.g, r.g, tol) << scenario::name(cls) << " #" << i;
        Vector3r e1, e2;
        supportPoints(pt, e1, e2);
        EXPECT_LE((e1 - r.s1).norm(), 1e-10 * c.scale) << scenario::name(cls) << " #" << i;
        EXPECT_LE((e2 - r.s2).norm(), 1e-10 * c.scale) << scenario::name(cls) << " #" << i;
    }
    std::printf("  warm 1e-6..3e-5 rad, every class: %d of %d ended in one model and one evaluation\n", one,
                n);
    EXPECT_GE(one, 0.5 * n);
}

// The model's last step against a real evaluation at the normal it returns: g within the tolerance,
// support points within 1e-10 of the scale, and turned = R1 s1 + R2 s2 of the returned points.
TEST(OverlapMinimiser, LastStepOnTheModelMatchesAnEvaluation) {
    std::mt19937_64 rng(73);
    for (int i = 0; i < 3000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Solved s = warmSolve(cls, scenario::logUniform(rng, 1e-6, 1e-2), rng);
        ASSERT_EQ(s.r.status, OverlapStatus::Overlap) << scenario::name(cls) << " #" << i;
        OverlapPoint pt;
        evaluateOverlap(s.pb, s.r.n, pt);
        EXPECT_NEAR(pt.g, s.r.g, 1e-12 * s.scale) << scenario::name(cls) << " #" << i;
        Vector3r e1, e2;
        supportPoints(pt, e1, e2);
        EXPECT_LE((e1 - s.r.s1).norm(), 1e-10 * s.scale) << scenario::name(cls) << " #" << i;
        EXPECT_LE((e2 - s.r.s2).norm(), 1e-10 * s.scale) << scenario::name(cls) << " #" << i;
        EXPECT_LE((s.r.turned - turnedSum(s.pb, s.r.s1, s.r.s2)).norm(),
                  1e-13 * (s.r.s1.norm() + s.r.s2.norm()))
            << scenario::name(cls) << " #" << i;
    }
}

// Solves c from warm at the default tolerance and checks the result: an overlap, g as an evaluation
// at its normal gives it, the normal the constructed one.
OverlapMinimiserResult solveConstructed(const Config& c, const Vector3r& warm, int i) {
    OverlapProblem pb;
    pb.set(c.s1, c.s2, c.p1.ori, c.p2.ori, c.p2.centre - c.p1.centre);
    const OverlapMinimiserParams prm{1e-12 * c.scale, 50, true};
    const OverlapMinimiserResult r = minimiseOverlap(pb, warm, prm);
    EXPECT_EQ(r.status, OverlapStatus::Overlap) << "#" << i;
    OverlapPoint pt;
    evaluateOverlap(pb, r.n, pt);
    EXPECT_NEAR(pt.g, r.g, 1e-12 * c.scale) << "#" << i;
    EXPECT_LE((r.n - c.normal).norm(), 1e-9) << "#" << i;
    return r;
}

// Ellipsoids whose contact normal lies in a principal plane of body 1 (its frame's z = 0), warm
// started 1e-5 rad off: about half the steps cross that plane, which changes no semi-axis of an
// ellipsoid, so they too end on the model (one model and one evaluation, the third-order step) and as
// exactly as an evaluation says. (Counted as crossings, 208 of these 400 needed another model and
// evaluation.)
TEST(OverlapMinimiser, AnEllipsoidsPrincipalPlanesDoNotStopTheLastStepOnTheModel) {
    std::mt19937_64 rng(79);
    int one = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
        const PolyEllipsoid s1 = scenario::randomShape(ShapeClass::Ellipsoid, rng);
        const PolyEllipsoid s2 = scenario::randomShape(ShapeClass::Ellipsoid, rng);
        const Eigen::Quaterniond q1 = scenario::randomRotation(rng), q2 = scenario::randomRotation(rng);
        const Real phi = scenario::uniform(rng, 0, 6.283185307179586);
        const Vector3r normal = q1 * Vector3r(std::cos(phi), std::sin(phi), 0);
        const Real scale = std::min(s1.minSemiAxis(), s2.minSemiAxis());
        const Real depth = scenario::logUniform(rng, 1e-9, 1e-2) * scale;
        const Config c = scenario::assemble(s1, s2, Vector3r::Zero(), q1, q2, normal, depth);
        OverlapProblem pb;
        pb.set(c.s1, c.s2, c.p1.ori, c.p2.ori, c.p2.centre - c.p1.centre);
        ASSERT_EQ(detail::asymmetricAxes(pb), 0);
        one += inOne(solveConstructed(c, scenario::perturb(c.normal, 1e-5, rng), i));
    }
    std::printf("  ellipsoids, normal in a principal plane, warm 1e-5 rad: %d of %d in one model and one "
                "evaluation\n",
                one, n);
    EXPECT_GE(one, 0.97 * n);
}

// A half-dome's flat pole lies on two principal planes with unequal semi-axes (a+ != a-, b+ != b-), and
// two flat faces pressed together put the minimum right there: Newton from one side lands on it to
// within its own error, a hair past the planes, and the last step is still taken on the model.
TEST(OverlapMinimiser, AMinimumOnAFlatPolesPrincipalPlanesEndsOnTheModel) {
    std::mt19937_64 rng(83);
    int two = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
        const PolyEllipsoid s1 = scenario::randomShape(ShapeClass::HalfDome, rng);
        const PolyEllipsoid s2 = scenario::randomShape(ShapeClass::HalfDome, rng);
        const Eigen::Quaterniond q1 = scenario::randomRotation(rng);
        const Vector3r normal = -(q1 * Vector3r::UnitZ());
        // Body 2's -z along -normal: its flat pole faces body 1's.
        const Eigen::Quaterniond q2 = (Eigen::Quaterniond::FromTwoVectors(Vector3r::UnitZ(), normal) *
                                       Eigen::Quaterniond(Eigen::AngleAxisd(
                                           scenario::uniform(rng, 0, 6.283185307179586), Vector3r::UnitZ())))
                                          .normalized();
        const Real scale = std::min(s1.minSemiAxis(), s2.minSemiAxis());
        const Real depth = scenario::logUniform(rng, 1e-9, 1e-2) * scale;
        const Config c = scenario::assemble(s1, s2, Vector3r::Zero(), q1, q2, normal, depth);
        const OverlapMinimiserResult r = solveConstructed(c, scenario::perturb(c.normal, 1e-5, rng), i);
        EXPECT_NEAR(r.g, depth, 1e-12 * c.scale) << "#" << i;
        two += inTwo(r);
    }
    std::printf(
        "  half-domes flat pole on flat pole, warm 1e-5 rad: %d of %d in two models and two evaluations\n",
        two, n);
    EXPECT_GE(two, 0.9 * n);
}

// The plane test's threshold: the support point's error dD delta / h against the contact point's share
// of the tolerance, or, where the Hessian's least eigenvalue lMin is below hSum, the normal's error
// dD delta / (h lMin) against tol/hSum; a plane whose two semi-axes are equal never counts.
TEST(OverlapMinimiser, ALandingPastAPlaneCountsByHowFarItsModelIsOff) {
    const PolyEllipsoid s1(std::array<Real, 6>{1.0, 0.6, 0.8, 0.8, 0.5, 0.01}),
        s2(std::array<Real, 6>{0.7, 0.7, 0.9, 0.4, 0.3, 0.3});
    OverlapProblem pb;
    pb.set(s1, s2, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), Vector3r(0, 0, -0.3));
    const lanes::D2 h{0.01, 0.3};
    const Real tol = 1e-14, hSum = 0.31;
    const auto lands = [&](Real x1, Real y2,
                           Real lMin) { // body 1's x and body 2's y components landed on, w = 1
        const lanes::D2 nu[3] = {{x1, 0.1}, {0.1, y2}, {-1, 1}};
        const lanes::D2 from[3] = {{1, 0.1}, {0.1, 1}, {-1, 1}};
        return detail::landsPastPlane(pb, nu, detail::octantKey(nu), detail::octantKey(from), 1, h, tol, hSum,
                                      lMin, 1);
    };
    // body 1, x: dD = 1 - 0.36 = 0.64; lMin = 20 > hSum: the support point's share decides
    const Real allowed = tol * 0.01 / 0.64;
    EXPECT_FALSE(lands(-0.5 * allowed, 1, 20));
    EXPECT_TRUE(lands(-2 * allowed, 1, 20));
    // lMin = 0.031 = hSum / 10: the normal's share, ten times smaller
    EXPECT_FALSE(lands(-0.05 * allowed, 1, 0.031));
    EXPECT_TRUE(lands(-0.2 * allowed, 1, 0.031));
    // body 2, y: 0.9 and 0.4 differ
    const Real allowed2 = tol * 0.3 / (0.81 - 0.16);
    EXPECT_FALSE(lands(1, -0.5 * allowed2, 20));
    EXPECT_TRUE(lands(1, -2 * allowed2, 20));
    // body 2, x: a+ = a-, any distance
    const lanes::D2 nu[3] = {{1, -0.5}, {0.1, 1}, {-1, 1}}, from[3] = {{1, 0.1}, {0.1, 1}, {-1, 1}};
    EXPECT_FALSE(detail::landsPastPlane(pb, nu, detail::octantKey(nu), detail::octantKey(from), 1, h, tol,
                                        hSum, 20, 1));
}

} // namespace
} // namespace pe
