#include "geom/Ig2_Wall_PolyEllipsoid_ScGeom.hpp"
#include "support/Poses.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace pe;

namespace {

using test::pose;

// YADE's Ig2_Wall_Sphere_ScGeom, transcribed from its definition: contact point = centre projected
// onto the plane, depth = r - |dist|, normal = sense (or the centre's side for sense 0).
void yadeWallSphere(const Wall& w, const Vector3r& c, Real r, Vector3r& cp, Vector3r& n, Real& depth) {
    const Real dist = c[w.axis] - w.position;
    cp = c;
    cp[w.axis] = w.position;
    n = Vector3r::Zero();
    n[w.axis] = w.sense == 0 ? (dist > 0 ? 1. : -1.) : (w.sense == 1 ? 1. : -1.);
    depth = -(std::abs(dist) - r);
}

} // namespace

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, SphereIsYadeWallSphere) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    int n = 0;
    for (int k = 0; k < 2000; ++k) {
        const Real r = 0.1 + std::abs(u(rng));
        const PolyEllipsoid sph(r, r, r, r, r, r);
        const Wall w{int(k % 3), u(rng), int(k % 3) - 1};
        Vector3r c(u(rng), u(rng), u(rng));
        // YADE and this functor agree while the centre is on the interacting side.
        const Real dist = c[w.axis] - w.position;
        if (w.sense != 0 && dist * w.sense < 0) c[w.axis] = w.position - dist;
        ScGeom g;
        const bool touch = Ig2_Wall_PolyEllipsoid_ScGeom::go(w, sph, pose(c, test::randomRotation(rng)), g);
        Vector3r cp, nn;
        Real d;
        yadeWallSphere(w, c, r, cp, nn, d);
        EXPECT_EQ(touch, d >= 0);
        EXPECT_NEAR(g.penetrationDepth, d, 1e-14 * 4);
        EXPECT_EQ(g.normal, nn);
        EXPECT_LT((g.contactPoint - cp).norm(), 1e-14 * 4);
        EXPECT_TRUE(g.converged);
        n += touch;
    }
    EXPECT_GT(n, 300);
}

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, EllipsoidClosedForm) {
    // Ellipsoid x^T A^-1 x <= 1 with A = R D^2 R^T: its support function is sqrt(n^T A n).
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 500; ++k) {
        const Vector3r D(0.1 + std::abs(u(rng)), 0.1 + std::abs(u(rng)), 0.1 + std::abs(u(rng)));
        const PolyEllipsoid e(D[0], D[0], D[1], D[1], D[2], D[2]);
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Matrix3r A =
            q.toRotationMatrix() * D.cwiseProduct(D).asDiagonal() * q.toRotationMatrix().transpose();
        const Vector3r c(u(rng), u(rng), u(rng));
        const Wall w{k % 3, 0.3 * u(rng), 1};
        ScGeom g;
        Ig2_Wall_PolyEllipsoid_ScGeom::go(w, e, pose(c, q), g);
        const Vector3r n = Vector3r::Unit(w.axis);
        const Real expect = std::sqrt(n.dot(A * n)) - (c[w.axis] - w.position);
        EXPECT_NEAR(g.penetrationDepth, expect, 1e-14);
        // Deepest point: c - A n / sqrt(n^T A n), projected onto the plane.
        Vector3r cp = c - A * n / std::sqrt(n.dot(A * n));
        cp[w.axis] = w.position;
        EXPECT_LT((g.contactPoint - cp).norm(), 1e-14);
    }
}

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, DepthIsTheSeparatingTranslation) {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 300; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 1);
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Wall w{k % 3, u(rng), (k / 3) % 3 - 1};
        const Vector3r c(u(rng), u(rng), u(rng));
        ScGeom g;
        Ig2_Wall_PolyEllipsoid_ScGeom::go(w, s, pose(c, q), g);
        const Real eps = 1e-6;
        for (Real sgn : {1.0, -1.0}) {
            const Vector3r c2 = c + (g.penetrationDepth + sgn * eps) * g.normal;
            ScGeom g2;
            Ig2_Wall_PolyEllipsoid_ScGeom::go(
                Wall{w.axis, w.position, w.sense == 0 ? int(g.normal[w.axis]) : w.sense}, s, pose(c2, q), g2);
            EXPECT_NEAR(g2.penetrationDepth, -sgn * eps, 1e-13);
        }
        // The deepest point is on the surface, and the surface's normal there is -normal.
        const Vector3r q0 = q.conjugate() * (g.contactPoint - g.penetrationDepth * g.normal - c);
        EXPECT_NEAR(s.F(q0), 0, 1e-12);
        EXPECT_LT((q * s.normalAt(q0) + g.normal).norm(), 1e-10);
        EXPECT_LT((g.branch2 - (g.contactPoint - pose(c, q).centroid)).norm(), 1e-15);
    }
}

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, SenseZeroTakesTheShallowerSide) {
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    ScGeom g;
    Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{2, 0, 0}, s,
                                      pose(Vector3r(0, 0, 0.3), Eigen::Quaterniond::Identity()), g);
    EXPECT_EQ(g.normal, Vector3r(0, 0, 1));
    EXPECT_NEAR(g.penetrationDepth, 0.35 - 0.3, 1e-15);
    Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{2, 0, 0}, s,
                                      pose(Vector3r(0, 0, -0.3), Eigen::Quaterniond::Identity()), g);
    EXPECT_EQ(g.normal, Vector3r(0, 0, -1));
    EXPECT_NEAR(g.penetrationDepth, 0.5 - 0.3, 1e-15);
    // One-sided walls: the depth keeps growing past the plane.
    Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{2, 0, 1}, s,
                                      pose(Vector3r(0, 0, -0.3), Eigen::Quaterniond::Identity()), g);
    EXPECT_EQ(g.normal, Vector3r(0, 0, 1));
    EXPECT_NEAR(g.penetrationDepth, 0.35 + 0.3, 1e-15);
}

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, ScaleAndTranslationInvariant) {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 200; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.02, 1);
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Vector3r c(u(rng), u(rng), u(rng));
        const Wall w{k % 3, 0.5 * u(rng), k % 2 ? 1 : -1};
        ScGeom g;
        Ig2_Wall_PolyEllipsoid_ScGeom::go(w, s, pose(c, q), g);
        for (Real f : {1e-3, 1e3}) {
            const auto& a = s.semiAxes();
            const PolyEllipsoid sf(f * a[0], f * a[1], f * a[2], f * a[3], f * a[4], f * a[5]);
            ScGeom gf;
            Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{w.axis, f * w.position, w.sense}, sf, pose(f * c, q), gf);
            EXPECT_NEAR(gf.penetrationDepth / f, g.penetrationDepth,
                        1e-12 * (1 + std::abs(g.penetrationDepth)));
            EXPECT_LT((gf.contactPoint / f - g.contactPoint).norm(), 1e-12 * (1 + g.contactPoint.norm()));
        }
        // A translation in the wall's plane moves the contact point with it.
        Vector3r t(u(rng), u(rng), u(rng));
        t[w.axis] = 0;
        ScGeom gt;
        Ig2_Wall_PolyEllipsoid_ScGeom::go(w, s, pose(c + t, q), gt);
        EXPECT_NEAR(gt.penetrationDepth, g.penetrationDepth, 1e-14);
        EXPECT_LT((gt.contactPoint - t - g.contactPoint).norm(), 1e-14);
    }
}

TEST(Ig2_Wall_PolyEllipsoid_ScGeom, ExtremeShapesAgreeWithSampledSurface) {
    // Half-dome, disc, needle: the depth bounds every sampled surface point and is reached.
    const PolyEllipsoid shapes[] = {PolyEllipsoid(1, 1, 1, 1, 1, 0.02), PolyEllipsoid(1, 1, 1, 1, 0.02, 0.02),
                                    PolyEllipsoid(2, 2, 0.05, 0.05, 0.05, 0.05)};
    std::mt19937_64 rng(15);
    for (const auto& s : shapes)
        for (int k = 0; k < 30; ++k) {
            const Eigen::Quaterniond q = test::randomRotation(rng);
            const Vector3r c(0.1, -0.2, 0.4);
            const Wall w{k % 3, 0, 1};
            ScGeom g;
            Ig2_Wall_PolyEllipsoid_ScGeom::go(w, s, pose(c, q), g);
            Real deepest = -INFINITY;
            for (int i = 0; i <= 200; ++i)
                for (int j = 0; j <= 100; ++j) {
                    const Vector3r p = c + q * s.surfacePoint(2 * M_PI * i / 200, M_PI * j / 100);
                    deepest = std::max(deepest, w.position - p[w.axis]);
                }
            EXPECT_GE(g.penetrationDepth, deepest - 1e-14);
            EXPECT_LT(g.penetrationDepth - deepest, 2e-3 * s.maxSemiAxis());
        }
}
