// Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom: the definition of penetration depth, invariances (swap, scale,
// rigid motion), curvature radii, and a 2e5-configuration stress run with exact sides (the benchmark
// runs the full 1e6).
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

// Moving body 2 out along the normal by depth + eps separates the pair, by depth - eps it does not
// (judged by the reference and by the solver itself): the depth is the least separating translation.
TEST(Ig2PePeProperties, DepthIsTheLeastSeparatingShift) {
    std::mt19937_64 rng(201);
    for (int i = 0; i < 300; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-6, 0.5), rng);
        ScGeom g;
        ASSERT_TRUE(solve(c, nullptr, g));
        const Real eps = 1e-9 * c.scale;
        const Config out = shifted(c, (g.penetrationDepth + eps) * g.normal);
        const Config in = shifted(c, (g.penetrationDepth - eps) * g.normal);
        EXPECT_LT(reference::signedDistance(out.s1, out.p1, out.s2, out.p2, {g.normal}, 2000, 6).best.g, 0)
            << scenario::name(cls) << " #" << i;
        EXPECT_GT(reference::signedDistance(in.s1, in.p1, in.s2, in.p2, {g.normal}, 2000, 6).best.g, 0)
            << scenario::name(cls) << " #" << i;
        ScGeom go, gi;
        EXPECT_FALSE(solve(out, nullptr, go)) << scenario::name(cls) << " #" << i;
        EXPECT_FALSE(solve(out, &g.normal, go)) << scenario::name(cls) << " #" << i;
        EXPECT_TRUE(solve(in, nullptr, gi)) << scenario::name(cls) << " #" << i;
        EXPECT_NEAR(gi.penetrationDepth, eps, 1e-12 * c.scale) << scenario::name(cls) << " #" << i;
    }
}

TEST(Ig2PePeProperties, SwapFlipsNormalKeepsDepthAndPoint) {
    std::mt19937_64 rng(202);
    for (int i = 0; i < 3000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 0.5), rng);
        ScGeom a, b;
        ASSERT_TRUE(solve(c, nullptr, a));
        ASSERT_TRUE(Ig2::go(c.s2, c.p2, c.s1, c.p1, nullptr, {}, b));
        EXPECT_NEAR(a.penetrationDepth, b.penetrationDepth, 1e-12 * c.scale)
            << scenario::name(cls) << " #" << i;
        EXPECT_LE((a.normal + b.normal).norm(), 1e-8) << scenario::name(cls) << " #" << i;
        EXPECT_LE((a.contactPoint - b.contactPoint).norm(), 1e-8 * c.scale)
            << scenario::name(cls) << " #" << i;
        EXPECT_LE((a.branch1 - b.branch2).norm(), 1e-8 * c.scale);
    }
}

Config scaled(const Config& c, Real k) {
    std::array<Real, 6> a1 = c.s1.semiAxes(), a2 = c.s2.semiAxes();
    for (auto& x : a1)
        x *= k;
    for (auto& x : a2)
        x *= k;
    Config r{PolyEllipsoid(a1), PolyEllipsoid(a2), c.p1, c.p2, c.normal, c.delta * k, c.scale * k};
    for (Pose* p : {&r.p1, &r.p2}) {
        p->centre *= k;
        p->centroid *= k;
    }
    return r;
}

TEST(Ig2PePeProperties, ScalingScalesDepthAndPoint) {
    std::mt19937_64 rng(203);
    for (int i = 0; i < 2000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 0.5), rng);
        ScGeom a;
        ASSERT_TRUE(solve(c, nullptr, a));
        for (Real k : {1e-3, 1e3}) {
            const Config ck = scaled(c, k);
            ScGeom b;
            ASSERT_TRUE(solve(ck, nullptr, b)) << k;
            // Relative to the particle size: the depth itself can be 1e-9 of it.
            EXPECT_NEAR(b.penetrationDepth / k, a.penetrationDepth, 1e-12 * c.scale)
                << scenario::name(cls) << " #" << i;
            EXPECT_LE((b.contactPoint / k - a.contactPoint).norm(), 1e-12 * (a.contactPoint.norm() + c.scale))
                << scenario::name(cls) << " #" << i;
            EXPECT_LE((b.normal - a.normal).norm(), 1e-10);
        }
    }
}

TEST(Ig2PePeProperties, RigidMotionMovesTheResult) {
    std::mt19937_64 rng(204);
    for (int i = 0; i < 2000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 0.5), rng);
        const Eigen::Quaterniond Q = scenario::randomRotation(rng);
        const Vector3r t(scenario::uniform(rng, -10, 10), scenario::uniform(rng, -10, 10),
                         scenario::uniform(rng, -10, 10));
        Config m = c;
        for (Pose* p : {&m.p1, &m.p2}) {
            p->centre = Q * p->centre + t;
            p->centroid = Q * p->centroid + t;
            p->ori = (Q * p->ori).normalized();
        }
        ScGeom a, b;
        ASSERT_TRUE(solve(c, nullptr, a));
        ASSERT_TRUE(solve(m, nullptr, b));
        EXPECT_NEAR(a.penetrationDepth, b.penetrationDepth, 1e-12 * c.scale)
            << scenario::name(cls) << " #" << i;
        EXPECT_LE((Q * a.normal - b.normal).norm(), 1e-10) << scenario::name(cls) << " #" << i;
        EXPECT_LE((Q * a.contactPoint + t - b.contactPoint).norm(), 1e-11 * (1 + t.norm()))
            << scenario::name(cls) << " #" << i;
        EXPECT_LE((Q * a.branch1 - b.branch1).norm(), 1e-11 * (1 + t.norm()));
    }
}

// An ellipsoid touching at its +z pole has radii a^2/c and b^2/c there.
TEST(Ig2PePeProperties, CurvatureRadiiAtPoles) {
    const PolyEllipsoid e(0.8, 0.8, 0.5, 0.5, 0.2, 0.2), h(1, 1, 1, 1, 0.9, 0.018);
    const Vector3r c1 = Vector3r::Zero(), c2(0, 0, 0.2 + 0.018 - 1e-3);
    const Pose p1{c1, Eigen::Quaterniond::Identity(), c1}, p2{c2, Eigen::Quaterniond::Identity(), c2};
    Ig2Params prm;
    prm.wantRadii = true;
    ScGeom g;
    ASSERT_TRUE(Ig2::go(e, p1, h, p2, nullptr, prm, g));
    EXPECT_NEAR(g.penetrationDepth, 1e-3, 1e-14);
    EXPECT_NEAR(g.radii1[0], 0.5 * 0.5 / 0.2, 1e-9);
    EXPECT_NEAR(g.radii1[1], 0.8 * 0.8 / 0.2, 1e-9);
    EXPECT_NEAR(g.radii2[0], 1 / 0.018, 1e-7);
    EXPECT_NEAR(g.radii2[1], 1 / 0.018, 1e-7);
}

// 2e5 seeded configurations of every class, overlaps 1e-9..0.5 and gaps 1e-9..0.1 of the least
// semi-axis, each solved cold and warm: no failure to converge, no NaN, never the wrong side, never a
// depth above the constructed upper bound.
TEST(Ig2PePeProperties, StressTwoHundredThousand) {
    std::mt19937_64 rng(205);
    int failures = 0, overlaps = 0;
    for (int i = 0; i < 200000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::randomDelta(rng), rng);
        const Vector3r warm = scenario::perturb(c.normal, scenario::logUniform(rng, 1e-6, 1e-1), rng);
        overlaps += c.delta > 0;
        for (const Vector3r* w : {static_cast<const Vector3r*>(nullptr), &warm}) {
            ScGeom g;
            const bool touch = solve(c, w, g);
            const bool ok =
                g.converged && std::isfinite(g.penetrationDepth) && g.normal.allFinite() &&
                touch == (c.delta > 0) &&
                (!touch || (g.penetrationDepth <= c.delta + 1e-10 * c.scale && g.contactPoint.allFinite())) &&
                (touch || g.penetrationDepth <= 0);
            if (!ok && ++failures <= 10)
                ADD_FAILURE() << scenario::name(cls) << " #" << i << (w ? " warm" : " cold")
                              << " delta/scale " << c.delta / c.scale << " depth/scale "
                              << g.penetrationDepth / c.scale << " converged " << g.converged;
        }
    }
    EXPECT_EQ(failures, 0);
    EXPECT_GT(overlaps, 90000);
}

// The default cold start runs Newton once below Ig2Params::deepOverlap: extra runs from the next
// candidates (up to all of them) must not find a deeper minimum.
TEST(Ig2PePeProperties, OneShallowColdRunFindsTheDeepestMinimum) {
    std::mt19937_64 rng(206);
    Ig2Params many;
    many.coldStarts = 13;
    int shallow = 0;
    for (int i = 0; i < 14000; ++i) {
        const ShapeClass cls = static_cast<ShapeClass>(i % scenario::numShapeClasses);
        const Config c = scenario::make(cls, scenario::logUniform(rng, 1e-9, 0.5), rng);
        ScGeom one, all;
        ASSERT_TRUE(solve(c, nullptr, one)) << scenario::name(cls) << " #" << i;
        ASSERT_TRUE(solve(c, nullptr, all, many)) << scenario::name(cls) << " #" << i;
        shallow += one.penetrationDepth <= Ig2Params{}.deepOverlap * c.scale;
        EXPECT_NEAR(one.penetrationDepth, all.penetrationDepth, 1e-12 * c.scale)
            << scenario::name(cls) << " #" << i;
    }
    EXPECT_GT(shallow, 10000);
}

} // namespace
} // namespace pe
