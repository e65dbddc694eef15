#include "shape/Descriptors.hpp"
#include "shape/Tessellation.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace pe;

namespace {
// Independent reference: tensor-product Gauss-Legendre quadrature of the octant's area element
// |r_theta x r_phi| = sin(phi) sqrt(b^2c^2 sin^2 phi cos^2 t + a^2c^2 sin^2 phi sin^2 t + a^2b^2 cos^2 phi),
// analytic on the octant, so the rule converges exponentially.
double octantAreaQuadrature(double a, double b, double c, int n) {
    // Gauss-Legendre nodes on [0, pi/2] by Newton on P_n.
    std::vector<double> x(n), w(n);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = z;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        x[i] = M_PI / 4 * (z + 1);
        w[i] = M_PI / 4 * 2 / ((1 - z * z) * dp * dp);
    }
    double A = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double t = x[i], p = x[j], sp = std::sin(p), cp = std::cos(p);
            const double st = std::sin(t), ct = std::cos(t);
            A += w[i] * w[j] * sp *
                 std::sqrt(b * b * c * c * sp * sp * ct * ct + a * a * c * c * sp * sp * st * st +
                           a * a * b * b * cp * cp);
        }
    return A;
}
double areaQuadrature(const PolyEllipsoid& s, int n) {
    double A = 0;
    for (int k = 0; k < 8; ++k) {
        const Vector3r D = s.octantAxes(Vector3r((k & 1) ? -1 : 1, (k & 2) ? -1 : 1, (k & 4) ? -1 : 1));
        A += octantAreaQuadrature(D[0], D[1], D[2], n);
    }
    return A;
}
} // namespace

TEST(Descriptors, SphereAndSpheroidAreas) {
    const double r = 0.37;
    EXPECT_NEAR(surfaceArea(PolyEllipsoid(r, r, r, r, r, r)), 4 * M_PI * r * r, 1e-14 * r * r);
    EXPECT_NEAR(sphericity(PolyEllipsoid(r, r, r, r, r, r)), 1, 1e-14);
    // Oblate spheroid a = b = 1, c = 0.5: 2 pi a^2 (1 + (1 - e^2)/e atanh e).
    const double e = std::sqrt(1 - 0.25);
    EXPECT_NEAR(surfaceArea(PolyEllipsoid(1, 1, 1, 1, .5, .5)),
                2 * M_PI * (1 + (1 - e * e) / e * std::atanh(e)), 1e-13);
    // Prolate a = 2, b = c = 1: 2 pi b^2 (1 + a/(b e) asin e).
    const double ep = std::sqrt(1 - 0.25);
    EXPECT_NEAR(surfaceArea(PolyEllipsoid(2, 2, 1, 1, 1, 1)), 2 * M_PI * (1 + 2 / ep * std::asin(ep)), 1e-13);
}

TEST(Descriptors, AreaAgreesWithQuadratureTo1e10) {
    std::mt19937_64 rng(3);
    std::vector<PolyEllipsoid> shapes{PolyEllipsoid(1.0, 0.7, 0.6, 0.5, 0.5, 0.35),
                                      PolyEllipsoid(1, 1, .1, .1, .1, .1)};
    for (int k = 0; k < 5; ++k)
        shapes.push_back(test::randomShape(rng, 0.1, 1));
    for (const auto& s : shapes) {
        const double A = surfaceArea(s), Q = areaQuadrature(s, 200);
        EXPECT_NEAR(A, Q, 1e-10 * A);
    }
}

TEST(Descriptors, AreaAgreesWithFineMesh) {
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    // Mesh area converges from below as N^-2: Richardson of N and 2N.
    const double a1 = meshArea(tessellate(s, 200)), a2 = meshArea(tessellate(s, 400));
    EXPECT_LT(a1, a2);
    EXPECT_LT(a2, surfaceArea(s));
    EXPECT_NEAR((4 * a2 - a1) / 3, surfaceArea(s), 1e-8 * surfaceArea(s));
}

TEST(Descriptors, AspectRatiosAndScaleInvariance) {
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    const Eigen::Vector2d ar = aspectRatios(s);
    EXPECT_NEAR(ar[0], 1.7 / 0.85, 1e-15);
    EXPECT_NEAR(ar[1], 1.1 / 1.7, 1e-15);
    for (double L : {1e-3, 1e3}) {
        const PolyEllipsoid k(L * 1.0, L * 0.7, L * 0.6, L * 0.5, L * 0.5, L * 0.35);
        EXPECT_NEAR(surfaceArea(k), L * L * surfaceArea(s), 1e-14 * L * L * surfaceArea(s));
        EXPECT_NEAR(sphericity(k), sphericity(s), 1e-14);
        EXPECT_LT((aspectRatios(k) - ar).norm(), 1e-14);
    }
    EXPECT_LT(sphericity(s), 1);
    EXPECT_GT(sphericity(s), 0.8);
}

TEST(Tessellation, ClosedOutwardMeshOnTheSurface) {
    const PolyEllipsoid s(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);
    const int N = 6;
    const TriangleMesh m = tessellate(s, N);
    EXPECT_EQ(m.vertices.size(), size_t(4 * N * N + 2));
    EXPECT_EQ(m.triangles.size(), size_t(8 * N * N));
    for (const auto& v : m.vertices)
        EXPECT_LE(std::abs(s.F(v)), 1e-14);
    for (const auto& t : m.triangles) {
        const Vector3r &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        EXPECT_GT((b - a).cross(c - a).dot(a + b + c), 0);
    }
    EXPECT_THROW(tessellate(s, 0), std::invalid_argument);
}
