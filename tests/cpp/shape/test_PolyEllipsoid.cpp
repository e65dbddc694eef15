#include "shape/PolyEllipsoid.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>

using namespace pe;

namespace {
const PolyEllipsoid asym(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
}

TEST(PolyEllipsoid, RefusesBadSemiAxes) {
    const double bad[] = {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()};
    for (double b : bad)
        for (int i = 0; i < 6; ++i) {
            std::array<double, 6> a{1, 1, 1, 1, 1, 1};
            a[i] = b;
            EXPECT_THROW(PolyEllipsoid{a}, std::invalid_argument) << "axis " << i << " = " << b;
        }
    try {
        PolyEllipsoid(1, 1, 1, -2, 1, 1);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("b- = -2"), std::string::npos) << e.what();
    }
}

TEST(PolyEllipsoid, OctantRuleFollowsPaper) {
    EXPECT_EQ(asym.octantAxes(Vector3r(1, 1, 1)), Vector3r(1.0, 0.6, 0.5));
    EXPECT_EQ(asym.octantAxes(Vector3r(-1, -1, -1)), Vector3r(0.7, 0.5, 0.35));
    // Zero counts as "not > 0": the minus axis (paper, after eq 15).
    EXPECT_EQ(asym.octantAxes(Vector3r(0, 0, 0)), Vector3r(0.7, 0.5, 0.35));
    EXPECT_EQ(PolyEllipsoid::octant(Vector3r(1, -1, 1)), 2);
}

TEST(PolyEllipsoid, SurfacePointsSatisfyImplicitFunction) {
    for (double th = 0; th < 2 * M_PI; th += 0.1)
        for (double ph = 0; ph <= M_PI; ph += 0.1) {
            const Vector3r x = asym.surfacePoint(th, ph);
            EXPECT_NEAR(asym.F(x), 0, 1e-14);
            // The parametric normal is the implicit one.
            EXPECT_LT((asym.surfaceNormal(th, ph) - asym.normalAt(x)).norm(), 1e-13);
        }
    // Paper eq 2 puts sin(theta) on x and cos(theta) on y.
    EXPECT_LT((asym.surfacePoint(M_PI / 2, M_PI / 2) - Vector3r(1.0, 0, 0)).norm(), 1e-15);
    EXPECT_LT((asym.surfacePoint(0, M_PI / 2) - Vector3r(0, 0.6, 0)).norm(), 1e-15);
    EXPECT_LT((asym.surfacePoint(0, M_PI) - Vector3r(0, 0, -0.35)).norm(), 1e-15);
}

TEST(PolyEllipsoid, GradientAndHessianMatchFiniteDifferences) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 200; ++k) {
        Vector3r x(u(rng), u(rng), u(rng));
        const double h = 1e-6;
        Vector3r fd;
        for (int i = 0; i < 3; ++i) {
            Vector3r e = Vector3r::Zero();
            e[i] = h;
            fd[i] = (asym.F(x + e) - asym.F(x - e)) / (2 * h);
        }
        if (x.cwiseAbs().minCoeff() > 10 * h) {
            EXPECT_LT((fd - asym.gradF(x)).norm(), 1e-7 * asym.gradF(x).norm());
            Matrix3r H;
            for (int i = 0; i < 3; ++i) {
                Vector3r e = Vector3r::Zero();
                e[i] = h;
                H.col(i) = (asym.gradF(x + e) - asym.gradF(x - e)) / (2 * h);
            }
            EXPECT_LT((H - asym.hessianF(x)).norm(), 1e-6 * asym.hessianF(x).norm());
        }
    }
}

TEST(PolyEllipsoid, SupportPointIsOnSurfaceWithNormalN) {
    std::mt19937_64 rng(11);
    for (int k = 0; k < 10000; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.02, 1.0);
        const Vector3r n = test::randomRotation(rng) * Vector3r::UnitX();
        const Vector3r p = s.support(n);
        EXPECT_LE(std::abs(s.F(p)), 1e-13);
        EXPECT_LT((s.normalAt(p) - n).norm(), 1e-12);
        EXPECT_NEAR(s.supportFunction(n), n.dot(p), 1e-15 * s.maxSemiAxis());
    }
}

TEST(PolyEllipsoid, SupportFunctionIsTheMaximumOverTheSurface) {
    std::mt19937_64 rng(13);
    for (int k = 0; k < 50; ++k) {
        const PolyEllipsoid s = test::randomShape(rng);
        const Vector3r n = test::randomRotation(rng) * Vector3r::UnitZ();
        double best = -1e9;
        for (double th = 0; th < 2 * M_PI; th += 0.01)
            for (double ph = 0; ph <= M_PI; ph += 0.01)
                best = std::max(best, n.dot(s.surfacePoint(th, ph)));
        EXPECT_GE(s.supportFunction(n), best - 1e-15);
        EXPECT_LT(s.supportFunction(n) - best, 1e-3 * s.maxSemiAxis());
        // Homogeneous of degree 1.
        EXPECT_NEAR(s.supportFunction(3.5 * n), 3.5 * s.supportFunction(n), 1e-14);
    }
}

TEST(PolyEllipsoid, SphereCurvatureIsInverseRadius) {
    const double r = 0.37;
    const PolyEllipsoid s(r, r, r, r, r, r);
    for (double th = 0.05; th < 2 * M_PI; th += 0.3)
        for (double ph = 0.05; ph < M_PI; ph += 0.3) {
            const auto c = s.curvatures(s.surfacePoint(th, ph));
            EXPECT_NEAR(c.k1, 1 / r, 1e-13 / r);
            EXPECT_NEAR(c.k2, 1 / r, 1e-13 / r);
        }
}

TEST(PolyEllipsoid, EllipsoidCurvaturesAtAxisTips) {
    // At the tip (a, 0, 0) of an ellipsoid the principal curvatures are a/b^2 and a/c^2.
    const double a = 2, b = 1, c = 0.5;
    const PolyEllipsoid s(a, a, b, b, c, c);
    const auto k = s.curvatures(Vector3r(a, 0, 0));
    EXPECT_NEAR(k.k1, a / (c * c), 1e-13);
    EXPECT_NEAR(k.k2, a / (b * b), 1e-13);
    EXPECT_NEAR(std::abs(k.dir1.z()), 1, 1e-13);
    // Gaussian curvature of an ellipsoid: 1 / (a b c)^2 / (x^2/a^4 + y^2/b^4 + z^2/c^4)^2.
    const Vector3r x = s.surfacePoint(0.7, 1.1);
    const double q =
        x[0] * x[0] / std::pow(a, 4) + x[1] * x[1] / std::pow(b, 4) + x[2] * x[2] / std::pow(c, 4);
    const auto kk = s.curvatures(x);
    EXPECT_NEAR(kk.k1 * kk.k2, 1 / (std::pow(a * b * c, 2) * q * q), 1e-12 * kk.k1 * kk.k2);
}

TEST(PolyEllipsoid, InvariantUnderScaling) {
    for (double L : {1e-3, 1e3}) {
        const auto& a = asym.semiAxes();
        const PolyEllipsoid s(L * a[0], L * a[1], L * a[2], L * a[3], L * a[4], L * a[5]);
        const Vector3r n(0.3, -0.5, 0.8);
        EXPECT_NEAR(s.supportFunction(n), L * asym.supportFunction(n), 1e-15 * L);
        EXPECT_LT((s.support(n) - L * asym.support(n)).norm(), 1e-15 * L);
        const Vector3r x = asym.surfacePoint(1.0, 2.0);
        EXPECT_NEAR(s.F(L * x), asym.F(x), 1e-14);
        EXPECT_NEAR(s.curvatures(L * x).k1, asym.curvatures(x).k1 / L, 1e-12 / L);
    }
}
