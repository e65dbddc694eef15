// The overlap minimiser's warm path: how many models and evaluations a warm start costs (a count that
// must not regress: it is the contact's run time), and the last step taken on the model (the support
// points, their rotated sum and g) against a full evaluation at the normal it returns.
#include "geom/ContactScenarios.hpp"
#include "geom/OverlapMinimiser.hpp"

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

Solved warmSolve(ShapeClass cls, Real angle, std::mt19937_64& rng) {
    const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 1e-2), rng);
    Solved s;
    s.pb.set(c.s1, c.s2, c.p1.ori, c.p2.ori, c.p2.centre - c.p1.centre);
    s.scale = c.scale;
    const Vector3r warm = scenario::perturb(c.normal, angle, rng);
    s.r = minimiseOverlap(s.pb, warm, OverlapMinimiserParams{1e-12 * c.scale, 50, true});
    return s;
}

// Warm starts 1e-5 rad off a shallow contact of a smooth class: one Newton step evaluated, the last
// one on the model, i.e. two models and two evaluations of g (the start's and the step's).
TEST(OverlapMinimiser, WarmStartCostsTwoModelsAndTwoEvaluations) {
    for (ShapeClass cls : {ShapeClass::Ellipsoid, ShapeClass::PolyEllipsoid, ShapeClass::Needle}) {
        std::mt19937_64 rng(71 + static_cast<int>(cls));
        int two = 0, n = 400;
        for (int i = 0; i < n; ++i) {
            const Solved s = warmSolve(cls, 1e-5, rng);
            ASSERT_EQ(s.r.status, OverlapStatus::Overlap) << scenario::name(cls) << " #" << i;
            EXPECT_LE(s.r.iterations, 3) << scenario::name(cls) << " #" << i;
            two += s.r.iterations == 2 && s.r.evaluations == 2;
        }
        std::printf("  %-14s warm 1e-5 rad: %d of %d in two models and two evaluations\n", scenario::name(cls), two, n);
        EXPECT_GE(two, 0.97 * n) << scenario::name(cls);
    }
}

// The model's last step against a real evaluation at the normal it returns: g within the tolerance,
// support points within 1e-9 of the scale, and turned = R1 s1 + R2 s2 of the returned points.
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
        EXPECT_LE((e1 - s.r.s1).norm(), 1e-9 * s.scale) << scenario::name(cls) << " #" << i;
        EXPECT_LE((e2 - s.r.s2).norm(), 1e-9 * s.scale) << scenario::name(cls) << " #" << i;
        EXPECT_LE((s.r.turned - turnedSum(s.pb, s.r.s1, s.r.s2)).norm(), 1e-13 * (s.r.s1.norm() + s.r.s2.norm()))
            << scenario::name(cls) << " #" << i;
    }
}

} // namespace
} // namespace pe
