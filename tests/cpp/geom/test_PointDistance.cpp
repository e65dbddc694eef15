// The support-gap solvers' early stop (stopBelow): at the first point below the value, else the
// very result of a full solve.
#include "geom/PointDistance.hpp"
#include "support/RandomShapes.hpp"

#include <gtest/gtest.h>
#include <random>

using namespace pe;

namespace {

TEST(PointDistance, StopBelowEndsAtTheFirstPointUnderIt) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int stoppedArc = 0, stoppedCone = 0;
    for (int k = 0; k < 300; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.2, 1.0);
        const Vector3r x = 2.5 * Vector3r(u(rng), u(rng), u(rng)).normalized(); // outside: phi < 0 somewhere
        const Vector3r a = Vector3r(u(rng), u(rng), u(rng)).normalized();
        const Vector3r w = a.unitOrthogonal(), v = a.cross(w);
        const SupportGap full = minimizeSupportGapOnArc(s, x, w, v, 0, M_PI);
        const SupportGap below = minimizeSupportGapOnArc(s, x, w, v, 0, M_PI, 9, full.phi - 1);
        EXPECT_FALSE(below.stopped);
        EXPECT_EQ(below.phi, full.phi);
        EXPECT_EQ(below.m, full.m);
        if (full.phi < 0) {
            const Real stop = 0.5 * full.phi;
            const SupportGap early = minimizeSupportGapOnArc(s, x, w, v, 0, M_PI, 9, stop);
            EXPECT_LT(early.phi, stop);
            EXPECT_GE(early.phi, full.phi - 1e-15);
            EXPECT_LE(early.iterations, full.iterations);
            EXPECT_NEAR(s.supportFunction(early.m) - early.m.dot(x), early.phi, 1e-14);
            stoppedArc += early.stopped;
        }
        const Vector3r m0 = radialNormal(s, x, Vector3r::UnitZ());
        const SupportGap all = minimizeSupportGap(s, x, m0);
        const SupportGap same = minimizeSupportGap(s, x, m0, nullptr, 0, all.phi - 1);
        EXPECT_FALSE(same.stopped);
        EXPECT_EQ(same.phi, all.phi);
        EXPECT_EQ(same.m, all.m);
        const Real stop = 0.5 * all.phi; // x outside: all.phi < 0, and the radial start already below 0
        const SupportGap early = minimizeSupportGap(s, x, m0, nullptr, 0, stop);
        EXPECT_TRUE(early.stopped);
        EXPECT_LT(early.phi, stop);
        EXPECT_GE(early.phi, all.phi - 1e-15);
        stoppedCone += early.stopped;
    }
    EXPECT_GT(stoppedArc, 50);
    EXPECT_EQ(stoppedCone, 300);
}

} // namespace
