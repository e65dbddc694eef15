// Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom against an independent long-double brute-force reference
// (verification/ContactReference.hpp), the definition of penetration depth, invariances, and the
// sphere formula.
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "support/PePeCases.hpp"
#include "verification/ContactReference.hpp"
#include "verification/ContactScenarios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pe {
namespace {

using Ig2 = Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom;
using scenario::Config;
using scenario::ShapeClass;

using test::shifted;
using test::solve;

TEST(Ig2PePe, SphereSphereIsYadeFormula) {
    std::mt19937_64 rng(11);
    for (int i = 0; i < 2000; ++i) {
        const Real r1 = scenario::logUniform(rng, 0.1, 2), r2 = scenario::logUniform(rng, 0.1, 2);
        const PolyEllipsoid s1(r1, r1, r1, r1, r1, r1), s2(r2, r2, r2, r2, r2, r2);
        const Vector3r c1 = scenario::randomUnit(rng), n = scenario::randomUnit(rng);
        const Real dist = (r1 + r2) * scenario::uniform(rng, 0.5, 1.2);
        const Vector3r c2 = c1 + dist * n;
        const Pose p1{c1, scenario::randomRotation(rng), c1}, p2{c2, scenario::randomRotation(rng), c2};
        ScGeom g;
        const bool touch = Ig2::go(s1, p1, s2, p2, nullptr, {}, g);
        const Vector3r d = c2 - c1;
        const Real depth = r1 + r2 - d.norm();
        ASSERT_EQ(touch, depth > 0);
        EXPECT_NEAR(g.penetrationDepth, depth, 1e-14);
        EXPECT_LE((g.normal - d / d.norm()).norm(), 1e-14);
        if (touch) {
            EXPECT_LE((g.contactPoint - (c1 + (r1 - depth / 2) * d / d.norm())).norm(), 1e-14);
            EXPECT_LE((g.branch1 - (g.contactPoint - c1)).norm(), 1e-14);
        }
    }
}

// Almost-spheres go through the general solver; they must land on the sphere result too.
TEST(Ig2PePe, NearSpheresReduceToSphereFormula) {
    std::mt19937_64 rng(12);
    for (int i = 0; i < 2000; ++i) {
        const Real r1 = scenario::logUniform(rng, 0.1, 2), r2 = scenario::logUniform(rng, 0.1, 2);
        // Ellipsoid path (isSymmetric, not a sphere) with a difference of one ulp-ish on one axis.
        const PolyEllipsoid s1(r1, r1, r1, r1, r1, r1),
            s2(r2, r2, r2, r2, std::nextafter(r2, 10.0), std::nextafter(r2, 10.0));
        const Vector3r c1 = scenario::randomUnit(rng), n = scenario::randomUnit(rng);
        const Vector3r c2 = c1 + (r1 + r2) * scenario::uniform(rng, 0.5, 0.999) * n;
        const Pose p1{c1, scenario::randomRotation(rng), c1}, p2{c2, scenario::randomRotation(rng), c2};
        ScGeom g;
        ASSERT_TRUE(Ig2::go(s1, p1, s2, p2, nullptr, {}, g));
        const Vector3r d = c2 - c1;
        const Real depth = r1 + r2 - d.norm();
        EXPECT_NEAR(g.penetrationDepth, depth, 1e-14 * 4);
        EXPECT_LE((g.normal - d / d.norm()).norm(), 1e-13);
        EXPECT_LE((g.contactPoint - (c1 + (r1 - depth / 2) * d / d.norm())).norm(), 1e-13);
    }
}

struct RefStats {
    int pairs = 0, ambiguous = 0;
    Real maxDepthErr = 0, maxNormalErr = 0;
};

// Depth to 1e-10 of the least semi-axis and normal to 1e-8 rad against the brute-force reference, cold
// and warm, for overlapping pairs of every class.
void checkAgainstReference(ShapeClass cls, int count, uint64_t seed) {
    std::mt19937_64 rng(seed);
    RefStats st;
    for (int i = 0; i < count; ++i) {
        const Real deltaRel = scenario::logUniform(rng, 1e-9, 0.5);
        const Config c = scenario::make(cls, deltaRel, rng);
        const auto ref = reference::signedDistance(c.s1, c.p1, c.s2, c.p2, {c.normal}, 3000, 8);
        ASSERT_GT(ref.best.g, 0) << "construction overlaps by design";
        const Vector3r warm = scenario::perturb(c.normal, scenario::logUniform(rng, 1e-6, 1e-2), rng);
        for (const Vector3r* w : {static_cast<const Vector3r*>(nullptr), &warm}) {
            ScGeom g;
            const bool touch = solve(c, w, g);
            ASSERT_TRUE(g.converged) << scenario::name(cls) << " #" << i << (w ? " warm" : " cold");
            ASSERT_TRUE(touch) << scenario::name(cls) << " #" << i;
            const Real depthErr = std::abs(g.penetrationDepth - static_cast<Real>(ref.best.g)) / c.scale;
            EXPECT_LE(depthErr, 1e-10)
                << scenario::name(cls) << " #" << i << (w ? " warm" : " cold") << " depth "
                << g.penetrationDepth << " ref " << (double)ref.best.g << " delta " << c.delta;
            st.maxDepthErr = std::max(st.maxDepthErr, depthErr);
            // The normal is defined only where the minimum is unique: skip pairs whose second-best
            // minimum is as deep within 1e-8 of the scale (near-symmetric configurations).
            if (ref.second.g - ref.best.g < 1e-8 * c.scale) {
                ++st.ambiguous;
                continue;
            }
            const Real nErr = reference::angle(g.normal, ref.best.n);
            EXPECT_LE(nErr, 1e-8) << scenario::name(cls) << " #" << i << (w ? " warm" : " cold");
            st.maxNormalErr = std::max(st.maxNormalErr, nErr);
            // Contact point midway between the reference touching points.
            const Vector3r mid = (0.5L * (ref.best.p1 + ref.best.p2)).cast<Real>();
            EXPECT_LE((g.contactPoint - mid).norm() / c.scale, 1e-6) << scenario::name(cls) << " #" << i;
            ++st.pairs;
        }
    }
    std::printf("  %-14s solves %5d  ambiguous %3d  max depth err %.2e  max normal err %.2e rad\n",
                scenario::name(cls), st.pairs, st.ambiguous, st.maxDepthErr, st.maxNormalErr);
}

TEST(Ig2PePe, AgainstReferenceEllipsoid) {
    checkAgainstReference(ShapeClass::Ellipsoid, 120, 101);
}
TEST(Ig2PePe, AgainstReferencePolyEllipsoid) {
    checkAgainstReference(ShapeClass::PolyEllipsoid, 200, 102);
}
TEST(Ig2PePe, AgainstReferenceNeedle) {
    checkAgainstReference(ShapeClass::Needle, 150, 103);
}
TEST(Ig2PePe, AgainstReferenceDisc) {
    checkAgainstReference(ShapeClass::Disc, 150, 104);
}
TEST(Ig2PePe, AgainstReferenceHalfDome) {
    checkAgainstReference(ShapeClass::HalfDome, 150, 105);
}
TEST(Ig2PePe, AgainstReferenceFlatFaces) {
    checkAgainstReference(ShapeClass::FlatFaces, 150, 106);
}
TEST(Ig2PePe, AgainstReferenceMixed) {
    checkAgainstReference(ShapeClass::Mixed, 200, 107);
}

} // namespace
} // namespace pe
