#include "geom/Ig2_Sphere_PolyEllipsoid_ScGeom.hpp"
#include "support/Poses.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace pe;

namespace {

using test::pose;

using test::scaled;

// Overlap along n from its definition, with the particle's support function written out.
Real overlap(const Sphere& sp, const PolyEllipsoid& s, const Pose& p, const Vector3r& n) {
    return sp.radius + s.supportFunction(p.ori.conjugate() * (-n)) - n.dot(p.centre - sp.center);
}

std::vector<Vector3r> fibonacciSphere(int n) {
    std::vector<Vector3r> v;
    const Real ga = M_PI * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const Real z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
        v.emplace_back(r * std::cos(ga * i), r * std::sin(ga * i), z);
    }
    return v;
}

} // namespace

TEST(Ig2_Sphere_PolyEllipsoid_ScGeom, EqualSemiAxesIsYadeSphereSphere) {
    // YADE Ig2_Sphere_Sphere_ScGeom: depth r1 + r2 - |d|, normal d/|d| from body 1 to 2,
    // contactPoint = c1 + (r1 - depth/2) normal.
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 2000; ++k) {
        const Real r1 = 0.1 + std::abs(u(rng)), r2 = 0.1 + std::abs(u(rng));
        const PolyEllipsoid s(r2, r2, r2, r2, r2, r2);
        const Sphere sp{Vector3r(u(rng), u(rng), u(rng)), r1};
        const Vector3r c = sp.center + (r1 + r2) * (0.5 + 0.55 * std::abs(u(rng))) *
                                           Vector3r(u(rng), u(rng), u(rng)).normalized();
        ScGeom g;
        const bool touch = Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, pose(c, test::randomRotation(rng)), g);
        const Vector3r d = c - sp.center;
        const Real depth = r1 + r2 - d.norm();
        if (depth < -0.0) {
            EXPECT_FALSE(touch);
            continue;
        }
        const Vector3r n = d.normalized();
        const Real scale = r1 + r2;
        EXPECT_TRUE(touch);
        EXPECT_NEAR(g.penetrationDepth, depth, 1e-14 * scale);
        EXPECT_LT((g.normal - n).norm(), 1e-14);
        EXPECT_LT((g.contactPoint - (sp.center + (r1 - 0.5 * depth) * n)).norm(), 1e-14 * scale);
        EXPECT_LT((g.branch1 - (g.contactPoint - sp.center)).norm(), 1e-15 * scale);
        EXPECT_TRUE(g.converged);
    }
}

TEST(Ig2_Sphere_PolyEllipsoid_ScGeom, RandomContactsAreGlobalMinimaAndConverge) {
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto dirs = fibonacciSphere(4000);
    int failures = 0, contacts = 0;
    for (int k = 0; k < 400; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 1);
        const Pose p = pose(Vector3r(u(rng), u(rng), u(rng)), test::randomRotation(rng));
        const Real r = 0.02 + 0.5 * std::abs(u(rng));
        // Sphere centre near the surface: a surface point pushed out or in along the normal.
        const Vector3r y = s.surfacePoint(M_PI * (1 + u(rng)), 0.5 * M_PI * (1 + u(rng)));
        const Vector3r x = y + (r * (1 + 0.3 * u(rng))) * s.normalAt(y);
        const Sphere sp{p.centre + p.ori * x, r};
        ScGeom g;
        const bool touch = Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p, g);
        contacts += touch;
        Real sampled = INFINITY;
        for (const auto& n : dirs)
            sampled = std::min(sampled, overlap(sp, s, p, n));
        if (g.iterations == 0) {
            // Early exit: bounding spheres apart.
            EXPECT_FALSE(touch);
            EXPECT_LT(g.penetrationDepth, 0);
            EXPECT_LT(sampled, 0); // some direction separates: truly apart
            continue;
        }
        if (!std::isfinite(g.penetrationDepth) || !g.normal.allFinite() || !g.converged) ++failures;
        EXPECT_NEAR(g.normal.norm(), 1, 1e-14);
        // The result is the overlap along its normal, and no sampled direction overlaps less.
        EXPECT_NEAR(overlap(sp, s, p, g.normal), g.penetrationDepth, 1e-14 * (1 + r));
        EXPECT_GE(sampled, g.penetrationDepth - 1e-13);
        EXPECT_LT(sampled - g.penetrationDepth, 0.05 * s.maxSemiAxis());
        // Translating the particle by depth -+ eps along the normal leaves depth +- eps.
        for (Real sgn : {1.0, -1.0}) {
            const Real eps = 1e-5 * s.minSemiAxis();
            Pose p2 = p;
            p2.centre += (g.penetrationDepth - sgn * eps) * g.normal;
            ScGeom g2;
            Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p2, g2);
            EXPECT_NEAR(g2.penetrationDepth, sgn * eps, 1e-12 * (1 + r));
        }
    }
    EXPECT_EQ(failures, 0);
    EXPECT_GT(contacts, 100);
}

TEST(Ig2_Sphere_PolyEllipsoid_ScGeom, ScaleRotationAndWarmStartInvariant) {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 300; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 1);
        const Pose p = pose(Vector3r(u(rng), u(rng), u(rng)), test::randomRotation(rng));
        const Vector3r y = s.surfacePoint(M_PI * (1 + u(rng)), 0.5 * M_PI * (1 + u(rng)));
        const Real r = 0.3 * std::abs(u(rng)) + 0.01;
        const Sphere sp{p.centre + p.ori * (y + 0.9 * r * s.normalAt(y)), r};
        ScGeom g;
        Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p, g);
        for (Real f : {1e-3, 1e3}) {
            ScGeom gf;
            Ig2_Sphere_PolyEllipsoid_ScGeom::go(Sphere{f * sp.center, f * r}, scaled(s, f),
                                                Pose{f * p.centre, p.ori, f * p.centroid}, gf);
            EXPECT_NEAR(gf.penetrationDepth / f, g.penetrationDepth, 1e-12 * r);
            EXPECT_LT((gf.normal - g.normal).norm(), 1e-12);
            EXPECT_LT((gf.contactPoint / f - g.contactPoint).norm(), 1e-12 * (1 + g.contactPoint.norm()));
        }
        const Eigen::Quaterniond Q = test::randomRotation(rng);
        const Vector3r T(u(rng), u(rng), u(rng));
        ScGeom gr;
        Ig2_Sphere_PolyEllipsoid_ScGeom::go(Sphere{Q * sp.center + T, r}, s,
                                            Pose{Q * p.centre + T, Q * p.ori, Q * p.centroid + T}, gr);
        EXPECT_NEAR(gr.penetrationDepth, g.penetrationDepth, 1e-13);
        EXPECT_LT((gr.normal - Q * g.normal).norm(), 1e-11);
        EXPECT_LT((gr.contactPoint - (Q * g.contactPoint + T)).norm(), 1e-12);
        // A warm start, even a poor one, gives the same contact.
        for (const Vector3r& w :
             {g.normal, Vector3r((g.normal + 0.3 * Vector3r(u(rng), u(rng), u(rng))).normalized()),
              Vector3r(-g.normal)}) {
            ScGeom gw;
            Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p, gw, &w);
            EXPECT_NEAR(gw.penetrationDepth, g.penetrationDepth, 1e-14);
            EXPECT_LT((gw.normal - g.normal).norm(), 1e-10);
        }
        ScGeom gw;
        Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p, gw, &g.normal);
        EXPECT_LE(gw.iterations, 2);
    }
}

TEST(Ig2_Sphere_PolyEllipsoid_ScGeom, ExtremeShapesAndDeepCentres) {
    const PolyEllipsoid shapes[] = {PolyEllipsoid(1, 1, 1, 1, 1, 0.02), PolyEllipsoid(1, 1, 1, 1, 0.02, 0.02),
                                    PolyEllipsoid(2, 2, 0.05, 0.05, 0.05, 0.05),
                                    PolyEllipsoid(1, 0.1, 0.6, 0.05, 0.4, 0.3)};
    const auto dirs = fibonacciSphere(20000);
    std::mt19937_64 rng(24);
    std::uniform_real_distribution<double> u(-1, 1);
    int failures = 0;
    for (const auto& s : shapes)
        for (int k = 0; k < 40; ++k) {
            const Pose p = pose(Vector3r(u(rng), u(rng), u(rng)), test::randomRotation(rng));
            // Centres anywhere in the box around the particle, including deep inside it.
            const Vector3r x(s.semiAxes()[0] * 1.3 * u(rng), s.semiAxes()[2] * 1.3 * u(rng),
                             s.semiAxes()[4] * 1.3 * u(rng));
            const Sphere sp{p.centre + p.ori * x, 0.05};
            ScGeom g;
            Ig2_Sphere_PolyEllipsoid_ScGeom::go(sp, s, p, g);
            if (!std::isfinite(g.penetrationDepth) || !g.converged) ++failures;
            Real sampled = INFINITY;
            for (const auto& n : dirs)
                sampled = std::min(sampled, overlap(sp, s, p, n));
            if (g.iterations == 0) {
                EXPECT_LT(sampled, 0);
                EXPECT_LT(g.penetrationDepth, 0);
                continue;
            }
            EXPECT_GE(sampled, g.penetrationDepth - 1e-13) << "shape " << &s - shapes << " k " << k;
            EXPECT_NEAR(overlap(sp, s, p, g.normal), g.penetrationDepth, 1e-13);
        }
    EXPECT_EQ(failures, 0);
}
