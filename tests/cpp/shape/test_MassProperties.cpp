#include "shape/MassProperties.hpp"
#include "shape/Tessellation.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace pe;

namespace {
const PolyEllipsoid asym(1.0, 0.7, 0.6, 0.5, 0.5, 0.35);

double rel(const Matrix3r& a, const Matrix3r& b) {
    return (a - b).norm() / b.norm();
}

// Independent reference 1: the polyhedron of a fine mesh, split into tetrahedra from the origin
// (integral of x x^T over a tetrahedron = V/20 (sum v v^T + (sum v)(sum v)^T)); the mesh error is
// O(N^-2), so Richardson extrapolation of N and 2N removes its leading term.
struct Moments {
    double V;
    Vector3r first;
    Matrix3r second;
};
Moments meshMoments(const PolyEllipsoid& s, int N) {
    const TriangleMesh m = tessellate(s, N);
    Moments r{0, Vector3r::Zero(), Matrix3r::Zero()};
    for (const auto& t : m.triangles) {
        const Vector3r &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        const double V = a.dot(b.cross(c)) / 6;
        const Vector3r sum = a + b + c;
        r.V += V;
        r.first += V * sum / 4;
        r.second +=
            V / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
    return r;
}
MassProperties fromMoments(const Moments& m) {
    MassProperties p;
    p.volume = m.V;
    p.centroid = m.first / m.V;
    const Matrix3r Sc = m.second - m.V * p.centroid * p.centroid.transpose();
    p.inertia = Sc.trace() * Matrix3r::Identity() - Sc;
    return p;
}
MassProperties richardson(const PolyEllipsoid& s, int N) {
    const Moments a = meshMoments(s, N), b = meshMoments(s, 2 * N);
    Moments r{(4 * b.V - a.V) / 3, (4 * b.first - a.first) / 3, (4 * b.second - a.second) / 3};
    return fromMoments(r);
}
} // namespace

TEST(MassProperties, SphereLimit) {
    for (double r : {1e-3, 0.37, 1e3}) {
        const MassProperties m = massProperties(PolyEllipsoid(r, r, r, r, r, r));
        const double V = 4.0 / 3 * M_PI * r * r * r, I = 0.4 * V * r * r;
        EXPECT_NEAR(m.volume, V, 1e-14 * V);
        EXPECT_LE(m.centroid.norm(), 1e-15 * r);
        EXPECT_LT(rel(m.inertia, I * Matrix3r::Identity()), 1e-14);
    }
}

TEST(MassProperties, EllipsoidLimit) {
    const double a = 2, b = 0.9, c = 0.3;
    const MassProperties m = massProperties(PolyEllipsoid(a, a, b, b, c, c));
    const double V = 4.0 / 3 * M_PI * a * b * c;
    EXPECT_NEAR(m.volume, V, 1e-14 * V);
    EXPECT_LE(m.centroid.norm(), 1e-15);
    const Matrix3r I = (V / 5 * Vector3r(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
    EXPECT_LT(rel(m.inertia, I), 1e-14);
    EXPECT_LT(((m.principalInertia) - Vector3r(I(0, 0), I(1, 1), I(2, 2))).norm(), 1e-14 * I.norm());
}

TEST(MassProperties, HalfDomeCentroidAndParallelAxisSign) {
    // c- -> 0: a hemisphere of radius 1 on the +z side. Centroid 3/8 above the base; the moment
    // about a diameter through the centroid is 83/320 M r^2 (adding M d^2, as the paper's eq 11
    // does, would give 0.4 + 9/64 = 0.54 M r^2 instead).
    const MassProperties m = massProperties(PolyEllipsoid(1, 1, 1, 1, 1, 1e-9));
    const double M = 2.0 / 3 * M_PI;
    EXPECT_NEAR(m.volume, M, 1e-8);
    EXPECT_NEAR(m.centroid.z(), 3.0 / 8, 1e-8);
    EXPECT_NEAR(m.inertia(0, 0), 83.0 / 320 * M, 1e-8);
    EXPECT_NEAR(m.inertia(2, 2), 0.4 * M, 1e-8);
}

TEST(MassProperties, AsymmetricShapeAgreesWithMeshIntegration) {
    std::mt19937_64 rng(5);
    std::vector<PolyEllipsoid> shapes{asym, PolyEllipsoid(1, 0.2, 0.8, 0.3, 0.5, 0.02)};
    for (int k = 0; k < 3; ++k)
        shapes.push_back(test::randomShape(rng));
    for (const auto& s : shapes) {
        const MassProperties m = massProperties(s), ref = richardson(s, 200);
        EXPECT_NEAR(m.volume, ref.volume, 1e-8 * m.volume);
        EXPECT_LT((m.centroid - ref.centroid).norm(), 1e-8 * s.maxSemiAxis());
        EXPECT_LT(rel(m.inertia, ref.inertia), 1e-7);
    }
}

TEST(MassProperties, AsymmetricShapeHasProductsOfInertia) {
    const MassProperties m = massProperties(asym);
    // Off-diagonal terms far above round-off: the octant axes are not principal axes.
    EXPECT_GT(std::abs(m.inertia(0, 2)), 1e-3 * m.inertia.trace());
    EXPECT_GT(std::abs(m.inertia(0, 1)), 1e-4 * m.inertia.trace());
    const Matrix3r R = m.principalOrientation.toRotationMatrix();
    EXPECT_NEAR(R.determinant(), 1, 1e-14);
    const Matrix3r D = R.transpose() * m.inertia * R;
    EXPECT_LT((D - Matrix3r(m.principalInertia.asDiagonal())).norm(), 1e-14 * D.norm());
}

TEST(MassProperties, AgreesWithMonteCarlo) {
    // Independent reference 2: 1e7 uniform points in the bounding box, agreement within 5 sigma.
    const PolyEllipsoid& s = asym;
    const auto& a = s.semiAxes();
    const Vector3r lo(-a[1], -a[3], -a[5]), hi(a[0], a[2], a[4]);
    const double boxV = (hi - lo).prod();
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(0, 1);
    const long n = 10000000;
    double hits = 0;
    Vector3r first = Vector3r::Zero();
    Matrix3r second = Matrix3r::Zero(), second2 = Matrix3r::Zero();
    for (long i = 0; i < n; ++i) {
        const Vector3r x = lo + (hi - lo).cwiseProduct(Vector3r(u(rng), u(rng), u(rng)));
        if (s.F(x) > 0) continue;
        hits += 1;
        first += x;
        const Matrix3r xx = x * x.transpose();
        second += xx;
        second2 += xx.cwiseProduct(xx);
    }
    const MassProperties m = massProperties(s);
    const double p = hits / n, V = p * boxV, sigV = boxV * std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(m.volume, V, 5 * sigV);
    // Second moments about the geometric centre, element by element, each within 5 sigma.
    const Matrix3r S = secondMomentsAboutCentre(s);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double mean = second(i, j) / n * boxV;
            const double var = (second2(i, j) / n - std::pow(second(i, j) / n, 2)) * boxV * boxV / n;
            EXPECT_NEAR(S(i, j), mean, 5 * std::sqrt(var)) << i << j;
        }
    EXPECT_LT((m.centroid - first / hits).norm(), 1e-3);
}

TEST(MassProperties, ScaleInvariance) {
    const MassProperties m = massProperties(asym);
    for (double L : {1e-3, 1e3}) {
        const auto& a = asym.semiAxes();
        const MassProperties k =
            massProperties(PolyEllipsoid(L * a[0], L * a[1], L * a[2], L * a[3], L * a[4], L * a[5]));
        EXPECT_NEAR(k.volume, m.volume * L * L * L, 1e-14 * k.volume);
        EXPECT_LT((k.centroid - L * m.centroid).norm(), 1e-14 * L);
        EXPECT_LT(rel(k.inertia, std::pow(L, 5) * m.inertia), 1e-14);
        EXPECT_LT(
            (k.principalOrientation.toRotationMatrix() - m.principalOrientation.toRotationMatrix()).norm(),
            1e-12);
    }
}
