#include "shape/AngularMassProperties.hpp"
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/Descriptors.hpp"
#include "shape/MassProperties.hpp"
#include "support/ExactConvexity.hpp"
#include "support/RandomShapes.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace pe;

namespace {
const std::array<Real, 6> asym{1.0, 0.7, 0.6, 0.5, 0.5, 0.35};

std::vector<Vector3r> vertices(const AngularPolyEllipsoid& p) {
    return p.surface().vertices;
}

// Six independent semi-axes, log-uniform in [0.1, 1]: aspect ratios up to 10:1.
std::array<Real, 6> randomAxes(std::mt19937_64& rng) {
    return test::randomShape(rng, 0.1, 1.0).semiAxes();
}

// The mass properties' relative distance to the smooth particle's.
struct Errors {
    double V, centroid, inertia, area;
};
Errors errors(const std::array<Real, 6>& a, int level) {
    const AngularPolyEllipsoid p(a, level);
    const PolyEllipsoid s(a);
    const MassProperties mp = massProperties(p), ms = massProperties(s);
    const double L = s.maxSemiAxis();
    return {(ms.volume - mp.volume) / ms.volume, (ms.centroid - mp.centroid).norm() / L,
            (ms.inertia - mp.inertia).norm() / ms.inertia.norm(),
            (surfaceArea(s) - surfaceArea(p)) / surfaceArea(s)};
}
} // namespace

TEST(AngularPolyEllipsoid, RefusesBadInput) {
    const double bad[] = {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()};
    for (double b : bad)
        for (int i = 0; i < 6; ++i) {
            std::array<double, 6> a{1, 1, 1, 1, 1, 1};
            a[i] = b;
            EXPECT_THROW(AngularPolyEllipsoid(a, 2), std::invalid_argument) << "axis " << i << " = " << b;
        }
    try {
        AngularPolyEllipsoid({1, 1, 1, -2, 1, 1}, 1);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("AngularPolyEllipsoid: semi-axis b- = -2"), std::string::npos)
            << e.what();
    }
    for (int L : {-1, 5}) {
        try {
            AngularPolyEllipsoid(asym, L);
            FAIL();
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("AngularPolyEllipsoid: level = " + std::to_string(L)),
                      std::string::npos)
                << e.what();
        }
    }
    const AngularPolyEllipsoid p(asym, 1);
    EXPECT_THROW(p.supportVertex(Vector3r(1, 0, 0), 18), std::invalid_argument);
    EXPECT_THROW(p.supportVertex(Vector3r(1, 0, 0), -2), std::invalid_argument);
}

TEST(AngularPolyEllipsoid, VerticesOnTheSmoothParticle) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        const auto a = randomAxes(rng);
        const PolyEllipsoid s(a);
        for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
            const AngularPolyEllipsoid p(a, L);
            EXPECT_EQ(p.semiAxes(), a);
            EXPECT_EQ(p.level(), L);
            for (int k = 0; k < 6; ++k)
                EXPECT_EQ(p.vertex(k), (k % 2 ? -a[k] : a[k]) * Vector3r::Unit(k / 2));
            for (int i = 0; i < p.vertexCount(); ++i)
                EXPECT_NEAR(s.F(p.vertex(i)), 0, 1e-14);
        }
    }
}

// The header's argument, checked on 10^4 random shapes per level plus the 64 extreme ones with each
// semi-axis 0.1 or 1: every edge strictly convex, exactly, and CGAL's global test (about 1 ms a shape
// at level 4; 13 s for the whole test in Release on this 2-core host when idle).
TEST(AngularPolyEllipsoid, ConvexWithTheMeshFacesCGAL) {
    const int shapes = 10000;
    double total = 0;
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const auto t0 = std::chrono::steady_clock::now();
        const OctahedronMesh& m = OctahedronMesh::ofLevel(L);
        const auto quads = test::edgeQuads(m.faces());
        ASSERT_EQ(int(quads.size()), m.edgeCount());
        test::ExactSurface surface(m.vertexCount(), m.faces());
        ASSERT_EQ(int(surface.mesh().number_of_faces()), m.faceCount());
        ASSERT_TRUE(CGAL::is_closed(surface.mesh()));
        std::mt19937_64 rng(100 + L);
        int notStrict = 0, notConvex = 0;
        for (int k = 0; k < 64 + shapes; ++k) {
            std::array<Real, 6> a;
            if (k < 64)
                for (int i = 0; i < 6; ++i)
                    a[i] = (k >> i) & 1 ? 0.1 : 1.0;
            else
                a = randomAxes(rng);
            const auto x = vertices(AngularPolyEllipsoid(a, L));
            const bool strict = test::nonConvexEdges(x, quads) == 0;
            surface.setPoints(x);
            const bool convex = surface.isStronglyConvex();
            notStrict += !strict;
            notConvex += !convex;
            if ((!strict || !convex) && notStrict + notConvex <= 3)
                ADD_FAILURE() << "level " << L << (strict ? "" : ": an edge not strictly convex")
                              << (convex ? "" : ": CGAL says not strongly convex") << ", semi-axes " << a[0]
                              << " " << a[1] << " " << a[2] << " " << a[3] << " " << a[4] << " " << a[5];
        }
        EXPECT_EQ(notStrict, 0) << "level " << L;
        EXPECT_EQ(notConvex, 0) << "level " << L;
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        total += s;
        std::printf("[ convexity ] level %d: %d shapes, %d not strict, %d not convex (CGAL), %.2f s\n", L,
                    64 + shapes, notStrict, notConvex, s);
    }
    std::printf("[ convexity ] all levels: %.2f s\n", total);
}

// Why the per-octant affine map: the same mesh with its vertices pushed radially onto the smooth
// surface is not convex for an elongated particle.
TEST(AngularPolyEllipsoid, RadialProjectionWouldNotBeConvex) {
    const PolyEllipsoid s(1, 1, 0.1, 0.1, 0.1, 0.1);
    const OctahedronMesh& m = OctahedronMesh::ofLevel(2);
    std::vector<Vector3r> radial, affine;
    for (const auto& u : m.directions()) {
        radial.push_back(u / std::sqrt(s.F(u) + 1)); // F + 1 is homogeneous of degree 2
        affine.push_back(s.octantAxes(u).cwiseProduct(u));
    }
    for (const auto& x : radial)
        ASSERT_NEAR(s.F(x), 0, 1e-14);
    const auto quads = test::edgeQuads(m.faces());
    EXPECT_GT(test::nonConvexEdges(radial, quads), 0);
    EXPECT_EQ(test::nonConvexEdges(affine, quads), 0);
}

TEST(AngularPolyEllipsoid, SupportByHillClimbingIsTheMaxOverVertices) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g;
    int exact = 0, total = 0;
    for (int trial = 0; trial < 50; ++trial) {
        const auto a = randomAxes(rng);
        const PolyEllipsoid smooth(a);
        for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
            const AngularPolyEllipsoid p(a, L);
            int warm = -1;
            for (int d = 0; d < 40; ++d) {
                const Vector3r n(g(rng), g(rng), g(rng));
                double best = -1e300;
                for (int i = 0; i < p.vertexCount(); ++i)
                    best = std::max(best, n.dot(p.vertex(i)));
                // A warm start from the previous direction's answer, then a cold one.
                const double hWarm = p.supportFunction(n, warm);
                int cold = -1;
                const double hCold = p.supportFunction(n, cold);
                EXPECT_NEAR(hWarm, best, 1e-15 * n.norm());
                EXPECT_NEAR(hCold, best, 1e-15 * n.norm());
                exact += (hWarm == best) + (hCold == best);
                total += 2;
                // Inscribed: never beyond the smooth particle's support.
                EXPECT_LE(hWarm, smooth.supportFunction(n) * (1 + 1e-15));
            }
        }
    }
    // Ties within rounding are allowed by the assertion above; they must stay rare.
    EXPECT_GE(exact, total * 99 / 100);
}

TEST(AngularPolyEllipsoid, AabbIsTheSupportAlongTheAxes) {
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 30; ++trial) {
        const auto a = randomAxes(rng);
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Matrix3r R = q.toRotationMatrix();
        for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
            const AngularPolyEllipsoid p(a, L);
            const Eigen::AlignedBox3d box = p.aabb(q);
            for (int k = 0; k < 3; ++k) {
                int w = -1;
                const Vector3r e = R.transpose() * Vector3r::Unit(k);
                EXPECT_NEAR(box.max()[k], p.supportFunction(e, w), 1e-15);
                EXPECT_NEAR(box.min()[k], -p.supportFunction(-e, w), 1e-15);
            }
        }
    }
}

TEST(AngularPolyEllipsoid, SurfaceForVtk) {
    const AngularPolyEllipsoid p(asym, 3);
    const TriangleMesh m = p.surface();
    EXPECT_EQ(int(m.vertices.size()), 258);
    EXPECT_EQ(m.triangles, p.mesh().faces());
    EXPECT_DOUBLE_EQ(meshArea(m), surfaceArea(p));
}

// Mass properties of the polyhedron: invariant under moving the origin of the decomposition (the
// tetrahedra's apex), scaling as length^3 and ^5, and with the symmetries of the shape.
TEST(AngularMassProperties, InvariancesAndSymmetries) {
    for (int L = 0; L <= OctahedronMesh::maxLevel; ++L) {
        const AngularPolyEllipsoid p(asym, L);
        const MassProperties m = massProperties(p);
        // The same integrals with the apex at a far vertex instead of the origin.
        const Vector3r o = p.vertex(0);
        Real V = 0;
        Vector3r first = Vector3r::Zero();
        Matrix3r S = Matrix3r::Zero();
        for (const auto& f : p.mesh().faces()) {
            const Vector3r a = p.vertex(f[0]) - o, b = p.vertex(f[1]) - o, c = p.vertex(f[2]) - o;
            const Real v = a.dot(b.cross(c)) / 6;
            const Vector3r sum = a + b + c;
            V += v;
            first += v / 4 * sum;
            S += v / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
        }
        const MassProperties shifted = massPropertiesFromMoments(V, first, S);
        EXPECT_NEAR(shifted.volume, m.volume, 1e-14 * m.volume);
        EXPECT_LT((shifted.centroid + o - m.centroid).norm(), 1e-14);
        EXPECT_LT((shifted.inertia - m.inertia).norm(), 1e-14 * m.inertia.norm());

        std::array<Real, 6> big = asym;
        for (auto& x : big)
            x *= 1e3;
        const MassProperties mb = massProperties(AngularPolyEllipsoid(big, L));
        EXPECT_NEAR(mb.volume, 1e9 * m.volume, 1e-13 * mb.volume);
        EXPECT_LT((mb.inertia - 1e15 * m.inertia).norm(), 1e-13 * mb.inertia.norm());
        EXPECT_NEAR(surfaceArea(AngularPolyEllipsoid(big, L)), 1e6 * surfaceArea(p),
                    1e-13 * 1e6 * surfaceArea(p));

        // Principal frame diagonalises the inertia.
        const Matrix3r Rp = m.principalOrientation.toRotationMatrix();
        const Matrix3r D = Rp.transpose() * m.inertia * Rp;
        EXPECT_LT((D - Matrix3r(m.principalInertia.asDiagonal())).norm(), 1e-14 * m.inertia.norm());

        // An ellipsoid's polyhedron keeps the mesh's mirror symmetries: centred, no products of inertia.
        const MassProperties e = massProperties(AngularPolyEllipsoid({1, 1, .6, .6, .3, .3}, L));
        EXPECT_LT(e.centroid.norm(), 1e-15);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (i != j) {
                    EXPECT_LT(std::abs(e.inertia(i, j)), 1e-15 * e.inertia.norm());
                }
    }
}

// Inscribed polyhedra of a smooth convex body: volume, area and inertia errors fall as h^2, about 4x
// per level. The measured order is still rising at level 3 (1.89-1.95 here) and within 0.03 of 2 at
// level 4; asserted with margins around those.
//
// The relative volume error does not depend on the semi-axes at all: each octant of the polyhedron
// is D_s times the unit sphere's polyhedron's octant, and each smooth octant D_s times the unit ball's,
// so every octant, and the sum, keeps the sphere's ratio.
TEST(AngularMassProperties, ConvergesToTheSmoothParticleAtSecondOrder) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 6; ++trial) {
        const auto a = trial == 0 ? asym : randomAxes(rng);
        Errors prev = errors(a, 0);
        for (int L = 1; L <= OctahedronMesh::maxLevel; ++L) {
            const Errors e = errors(a, L);
            EXPECT_GT(e.V, 0) << "inscribed: smaller than the smooth particle";
            EXPECT_GT(e.area, 0);
            EXPECT_NEAR(e.V, errors({1, 1, 1, 1, 1, 1}, L).V, 1e-12) << "level " << L;
            const double pV = std::log2(prev.V / e.V), pA = std::log2(prev.area / e.area);
            const double pI = std::log2(prev.inertia / e.inertia);
            if (trial == 0)
                std::printf("[ order ] level %d: volume error %.3e (order %.3f), area %.3e (%.3f), "
                            "inertia %.3e (%.3f), centroid %.3e\n",
                            L, e.V, pV, e.area, pA, e.inertia, pI, e.centroid);
            if (L >= 2) {
                // Rising towards 2 from below, level after level.
                EXPECT_GT(pV, std::log2(errors(a, L - 2).V / prev.V));
                EXPECT_GT(pA, std::log2(errors(a, L - 2).area / prev.area));
            }
            const double margin = L == 3 ? 0.15 : 0.05;
            if (L >= 3) {
                EXPECT_NEAR(pV, 2, margin) << "level " << L;
                EXPECT_NEAR(pA, 2, margin) << "level " << L;
                EXPECT_NEAR(pI, 2, margin) << "level " << L;
            }
            prev = e;
        }
        // The centroid error at level 4 relative to the longest semi-axis (2.7e-4 for asym).
        EXPECT_LT(prev.centroid, 1e-3);
    }
}
