#include "geom/Ig2_Box_PolyEllipsoid_ScGeom.hpp"
#include "support/Poses.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <vector>

using namespace pe;

namespace {

using test::pose;

using test::scaled;

// Overlap along n from its definition: h_box(n) = sum e_i |n.a_i|.
Real overlap(const Box& b, const PolyEllipsoid& s, const Pose& p, const Vector3r& n) {
    const Vector3r nb = b.ori.conjugate() * n;
    return b.extents.dot(nb.cwiseAbs()) + s.supportFunction(p.ori.conjugate() * (-n)) -
           n.dot(p.centre - b.center);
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

// YADE's Ig2_Box_Sphere_ScGeom, transcribed from its definition; T = long double gives a reference
// that is not limited by the conditioning of the normal (error ~ eps |c - c_box| / distance).
template <class T>
void yadeBoxSphere(const Box& b, const Vector3r& cIn, Real rIn, Vector3r& cpOut, Vector3r& nOut,
                   Real& depthOut) {
    using V = Eigen::Matrix<T, 3, 1>;
    const Eigen::Matrix<T, 3, 3> Q = b.ori.cast<T>().toRotationMatrix();
    const V c = cIn.cast<T>(), center = b.center.cast<T>(), ext = b.extents.cast<T>();
    const T r = rIn;
    const V rel = Q.transpose() * (c - center);
    V on = rel, n, cp;
    T depth;
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
        if (on[i] < -ext[i]) {
            on[i] = -ext[i];
            inside = false;
        }
        if (on[i] > ext[i]) {
            on[i] = ext[i];
            inside = false;
        }
    }
    if (inside) {
        T minD = ext[0] - std::abs(on[0]);
        int idx = 0;
        for (int i = 1; i < 3; ++i)
            if (ext[i] - std::abs(on[i]) < minD) {
                minD = ext[i] - std::abs(on[i]);
                idx = i;
            }
        V nl = V::Zero();
        nl[idx] = on[idx] > 0 ? 1 : -1;
        n = Q * nl;
        const V pt1 = c + n * minD, pt2 = c - n * r;
        cp = T(0.5) * (pt1 + pt2);
        depth = (pt1 - pt2).norm();
    } else {
        const V onBox = Q * on;
        V toBox = onBox - (c - center);
        depth = r - toBox.norm();
        const V pt1 = onBox + center;
        toBox.normalize();
        const V pt2 = c + toBox * r;
        cp = T(0.5) * (pt1 + pt2);
        n = -toBox;
    }
    cpOut = cp.template cast<Real>();
    nOut = n.template cast<Real>();
    depthOut = Real(depth);
}

// The functor's documented early exit: the particle's bounding sphere misses the box.
bool missesBoundingSphere(const Box& b, const PolyEllipsoid& s, const Pose& p) {
    const Vector3r y = b.ori.conjugate() * (p.centre - b.center);
    return (y.cwiseAbs() - b.extents).cwiseMax(0.0).norm() > s.maxSemiAxis();
}

Box randomBox(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    return Box{Vector3r(u(rng), u(rng), u(rng)),
               Vector3r(0.2 + std::abs(u(rng)), 0.2 + std::abs(u(rng)), 0.05 + std::abs(u(rng))),
               test::randomRotation(rng)};
}

} // namespace

TEST(Ig2_Box_PolyEllipsoid_ScGeom, SphereIsYadeBoxSphere) {
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(-1, 1);
    int contacts = 0, inside = 0;
    Real errYade = 0, errOurs = 0;
    for (int k = 0; k < 3000; ++k) {
        const Box b = randomBox(rng);
        const Real r = 0.05 + 0.5 * std::abs(u(rng));
        const PolyEllipsoid s(r, r, r, r, r, r);
        const Vector3r c =
            b.center + b.ori * Vector3r((b.extents[0] + r) * 1.2 * u(rng), (b.extents[1] + r) * 1.2 * u(rng),
                                        (b.extents[2] + r) * 1.2 * u(rng));
        ScGeom g;
        const bool touch = Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, pose(c, test::randomRotation(rng)), g);
        Vector3r cp, n, cpL, nL;
        Real d, dL;
        yadeBoxSphere<Real>(b, c, r, cp, n, d);
        yadeBoxSphere<long double>(b, c, r, cpL, nL, dL);
        errYade = std::max(errYade, (n - nL).norm() / (1 + ((c - b.center).norm() + b.extents.norm()) /
                                                               std::max(r - d, 1e-300)));
        if (d < 0) {
            EXPECT_FALSE(touch);
            continue;
        }
        ++contacts;
        inside += (b.ori.conjugate() * (c - b.center)).cwiseAbs().cwiseQuotient(b.extents).maxCoeff() < 1;
        const Real scale = 1 + r;
        EXPECT_TRUE(touch);
        EXPECT_NEAR(g.penetrationDepth, d, 1e-14 * scale);
        // Outside, the normal is the direction from the nearest box point to the centre, known only
        // to eps times (coordinates / that distance) from double input, by YADE's formula as here.
        const bool outside =
            (b.ori.conjugate() * (c - b.center)).cwiseAbs().cwiseQuotient(b.extents).maxCoeff() > 1;
        const Real kappa = outside ? 1 + ((c - b.center).norm() + b.extents.norm()) / (r - d) : 1;
        errOurs = std::max(errOurs, (g.normal - nL).norm() / kappa);
        EXPECT_LT((g.normal - nL).norm(), 1e-14 * kappa) << g.normal.transpose() << " | " << nL.transpose();
        EXPECT_LT((g.normal - n).norm(), 2e-14 * kappa);
        EXPECT_LT((g.contactPoint - cp).norm(), 1e-14 * 4 * scale);
        EXPECT_LT((g.branch1 - (cp - b.center)).norm(), 1e-14 * 4 * scale);
        EXPECT_TRUE(g.converged);
    }
    EXPECT_GT(contacts, 500);
    EXPECT_GT(inside, 50);
    std::printf("normal error / conditioning vs long double: YADE formula %.3g, functor %.3g\n", errYade,
                errOurs);
}

TEST(Ig2_Box_PolyEllipsoid_ScGeom, FaceContactIsClosedForm) {
    // A particle resting on the +z face away from its edges: depth from the support function.
    std::mt19937_64 rng(32);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 300; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.02, 0.2);
        const Eigen::Quaterniond q = test::randomRotation(rng);
        const Box b{Vector3r(u(rng), u(rng), u(rng)), Vector3r(1, 1.2, 0.3), test::randomRotation(rng)};
        const Vector3r up = b.ori * Vector3r::UnitZ();
        const Real h = s.supportFunction(q.conjugate() * (-up));
        const Real depth = 0.01 * u(rng);
        const Vector3r c = b.center + b.ori * Vector3r(0.5 * u(rng), 0.5 * u(rng), 0.3) + (h - depth) * up;
        ScGeom g;
        const bool touch = Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, pose(c, q), g);
        EXPECT_EQ(touch, depth >= 0);
        if (missesBoundingSphere(b, s, pose(c, q))) {
            EXPECT_LT(g.penetrationDepth, 0);
            continue;
        }
        EXPECT_NEAR(g.penetrationDepth, depth, 1e-15 * 4);
        EXPECT_LT((g.normal - up).norm(), 1e-15 * 4);
        EXPECT_EQ(g.iterations, 0); // every edge and corner pruned by the bound
    }
}

TEST(Ig2_Box_PolyEllipsoid_ScGeom, RandomContactsAreGlobalMinima) {
    std::mt19937_64 rng(33);
    std::uniform_real_distribution<double> u(-1, 1);
    const auto dirs = fibonacciSphere(6000);
    int failures = 0, contacts = 0, edgeOrCorner = 0;
    for (int k = 0; k < 600; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 0.6);
        const Box b = randomBox(rng);
        // Particle centre near the box surface, often off an edge or a corner.
        const Vector3r y(b.extents[0] * 1.3 * u(rng), b.extents[1] * 1.3 * u(rng),
                         b.extents[2] * 1.3 * u(rng));
        const Vector3r onBox = y.cwiseMax(-b.extents).cwiseMin(b.extents);
        const Vector3r out = (y - onBox).norm() > 0 ? Vector3r((y - onBox).normalized()) : Vector3r::UnitZ();
        const Pose p = pose(b.center + b.ori * (onBox + s.maxSemiAxis() * std::abs(u(rng)) * out),
                            test::randomRotation(rng));
        ScGeom g;
        const bool touch = Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, p, g);
        Real sampled = INFINITY;
        for (const auto& n : dirs)
            sampled = std::min(sampled, overlap(b, s, p, n));
        if (missesBoundingSphere(b, s, p)) {
            EXPECT_FALSE(touch);
            EXPECT_LT(sampled, 0); // some direction separates: truly apart
            continue;
        }
        if (!std::isfinite(g.penetrationDepth) || !g.normal.allFinite() || !g.converged) ++failures;
        contacts += touch;
        const Vector3r nb = b.ori.conjugate() * g.normal;
        edgeOrCorner += touch && (nb.cwiseAbs().array() > 1e-9).count() > 1;
        EXPECT_NEAR(overlap(b, s, p, g.normal), g.penetrationDepth, 1e-13);
        EXPECT_GE(sampled, g.penetrationDepth - 1e-13) << k;
        EXPECT_LT(sampled - g.penetrationDepth, 0.05);
        // Depth definition: translating by depth -+ eps leaves depth +- eps.
        for (Real sgn : {1.0, -1.0}) {
            const Real eps = 1e-5 * s.minSemiAxis();
            Pose p2 = p;
            p2.centre += (g.penetrationDepth - sgn * eps) * g.normal;
            ScGeom g2;
            Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, p2, g2);
            EXPECT_NEAR(g2.penetrationDepth, sgn * eps, 1e-12) << k;
        }
    }
    EXPECT_EQ(failures, 0);
    EXPECT_GT(contacts, 200);
    EXPECT_GT(edgeOrCorner, 50);
}

TEST(Ig2_Box_PolyEllipsoid_ScGeom, ScaleAndRigidMotionInvariant) {
    std::mt19937_64 rng(34);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 300; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 0.6);
        const Box b = randomBox(rng);
        const Vector3r corner =
            b.extents.cwiseProduct(Vector3r(u(rng) > 0 ? 1 : -1, u(rng) > 0 ? 1 : -1, u(rng)));
        const Pose p = pose(b.center + b.ori * (corner + 0.8 * s.maxSemiAxis() *
                                                             Vector3r(u(rng), u(rng), u(rng)).normalized()),
                            test::randomRotation(rng));
        ScGeom g;
        Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, p, g);
        if (missesBoundingSphere(b, s, p)) continue;
        for (Real f : {1e-3, 1e3}) {
            ScGeom gf;
            Ig2_Box_PolyEllipsoid_ScGeom::go(Box{f * b.center, f * b.extents, b.ori}, scaled(s, f),
                                             Pose{f * p.centre, p.ori, f * p.centroid}, gf);
            EXPECT_NEAR(gf.penetrationDepth / f, g.penetrationDepth, 1e-12 * s.maxSemiAxis());
            EXPECT_LT((gf.normal - g.normal).norm(), 1e-12);
            EXPECT_LT((gf.contactPoint / f - g.contactPoint).norm(), 1e-12 * (1 + g.contactPoint.norm()));
        }
        const Eigen::Quaterniond Q = test::randomRotation(rng);
        const Vector3r T(u(rng), u(rng), u(rng));
        ScGeom gr;
        Ig2_Box_PolyEllipsoid_ScGeom::go(Box{Q * b.center + T, b.extents, Q * b.ori}, s,
                                         Pose{Q * p.centre + T, Q * p.ori, Q * p.centroid + T}, gr);
        EXPECT_NEAR(gr.penetrationDepth, g.penetrationDepth, 1e-13);
        EXPECT_LT((gr.normal - Q * g.normal).norm(), 1e-10);
        EXPECT_LT((gr.contactPoint - (Q * g.contactPoint + T)).norm(), 1e-11);
    }
}

TEST(Ig2_Box_PolyEllipsoid_ScGeom, ExtremeShapesOnEdgesAndCorners) {
    const PolyEllipsoid shapes[] = {PolyEllipsoid(0.3, 0.3, 0.3, 0.3, 0.3, 0.006),
                                    PolyEllipsoid(0.3, 0.3, 0.3, 0.3, 0.006, 0.006),
                                    PolyEllipsoid(0.6, 0.6, 0.015, 0.015, 0.015, 0.015)};
    const auto dirs = fibonacciSphere(20000);
    std::mt19937_64 rng(35);
    std::uniform_real_distribution<double> u(-1, 1);
    int failures = 0, n = 0;
    for (const auto& s : shapes)
        for (int k = 0; k < 60; ++k) {
            const Box b = randomBox(rng);
            const Vector3r corner =
                b.extents.cwiseProduct(Vector3r(u(rng) > 0 ? 1 : -1, u(rng) > 0 ? 1 : -u(rng), u(rng)));
            const Pose p =
                pose(b.center + b.ori * (corner + 0.3 * s.maxSemiAxis() * Vector3r(u(rng), u(rng), u(rng))),
                     test::randomRotation(rng));
            ScGeom g;
            Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, p, g);
            if (missesBoundingSphere(b, s, p)) continue;
            ++n;
            if (!std::isfinite(g.penetrationDepth) || !g.converged) ++failures;
            Real sampled = INFINITY;
            for (const auto& d : dirs)
                sampled = std::min(sampled, overlap(b, s, p, d));
            EXPECT_GE(sampled, g.penetrationDepth - 1e-13) << "shape " << &s - shapes << " k " << k;
            EXPECT_NEAR(overlap(b, s, p, g.normal), g.penetrationDepth, 1e-13);
        }
    EXPECT_EQ(failures, 0);
    EXPECT_GT(n, 100);
}

// aabbWalls(thickness=0) makes boxes of zero thickness: a particle on the middle of one must be a
// closed-form face contact, every edge and corner pruned (the bound of the deepest point alone does
// not prune them: that point lies beyond the opposite face's plane). Before that prune the functor
// ran all twelve edges and eight corners: ten times the cost.
TEST(Ig2_Box_PolyEllipsoid_ScGeom, FaceContactOnAZeroThicknessBoxPrunesEdgesAndCorners) {
    std::mt19937_64 rng(21);
    const Box b{Vector3r(0.5, 0.5, 0), Vector3r(0.5, 0.5, 0), Eigen::Quaterniond::Identity()};
    for (int k = 0; k < 200; ++k) {
        const PolyEllipsoid s = scaled(test::randomShape(rng, 0.3, 1.0), 0.02);
        const Pose p = pose(Vector3r(0.5, 0.5, 0), test::randomRotation(rng));
        Pose q = p;
        q.centre.z() = s.supportFunction(p.ori.conjugate() * Vector3r(0, 0, -1)) - 1e-3; // 1e-3 deep
        q.centroid = q.centre;
        ScGeom g;
        ASSERT_TRUE(Ig2_Box_PolyEllipsoid_ScGeom::go(b, s, q, g));
        EXPECT_NEAR(g.penetrationDepth, 1e-3, 1e-15);
        EXPECT_NEAR(g.normal.z(), 1, 1e-14); // rounding of the rotation matrices
        EXPECT_EQ(g.iterations, 0) << k;
    }
}
