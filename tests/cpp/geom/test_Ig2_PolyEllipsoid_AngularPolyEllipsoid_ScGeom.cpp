// The smooth-angular contact (Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom) against the brute-force
// minimisation of the overlap over unit directions (verification/SmoothAngularReference.hpp), per mesh
// level and configuration class; its invariances (scale, rigid motion of the frame, swapped bodies,
// determinism), the warm start, and the separation bound the engine's sleeping pairs rely on.
#include "geom/Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "verification/SmoothAngularReference.hpp"
#include "verification/SmoothAngularScenarios.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

using namespace pe;
namespace sas = pe::smooth_angular_scenario;

namespace {

constexpr Real depthTol = 1e-10; // of the size (smaller least semi-axis)
constexpr Real normalTol = 1e-8; // rad

Real angle(const Vector3r& a, const Vector3r& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

Pose poseOf(const Vector3r& c, const Eigen::Quaterniond& q) {
    return {c, q, c + q * Vector3r(0.01, -0.02, 0.03)}; // a centroid off the centre, for the branches
}

AngularSmoothParams exact() {
    AngularSmoothParams p;
    p.stopWhenSeparated = false;
    return p;
}

SmoothAngularMtd solveExact(const sas::Config& c, const AngularContactWarm* warm = nullptr) {
    return smoothAngularMtd(c.A, poseOf(c.posA, c.oriA), c.B, poseOf(c.posB, c.oriB), warm, exact());
}

// Configurations per class and level: PE_SMOOTH_ANGULAR_CONFIGS overrides (the measurement runs).
int configsPerCell() {
    const char* e = std::getenv("PE_SMOOTH_ANGULAR_CONFIGS");
    return e ? std::max(1, std::atoi(e)) : 40;
}

} // namespace

TEST(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom, MatchesBruteForcePerLevelAndClass) {
    const int n = configsPerCell();
    long total = 0, failures = 0, notConverged = 0, refMissed = 0;
    long byFeature[3] = {0, 0, 0};
    Real worstDepth = 0, worstNormal = 0;
    for (int level = 0; level <= OctahedronMesh::maxLevel; ++level)
        for (int cls = 0; cls < sas::NumClasses; ++cls) {
            std::mt19937_64 rng(1000 * level + cls);
            Real cellDepth = 0, cellNormal = 0, deepest = -INFINITY, shallowest = INFINITY;
            for (int i = 0; i < n; ++i) {
                const sas::Config c = sas::draw(cls, level, rng);
                const SmoothAngularMtd r = solveExact(c);
                const reference::SmoothAngularRef ref =
                    reference::smoothAngularReference(c.A, c.posA, c.oriA, c.B, c.posB, c.oriB, c.size);
                ++total;
                if (!r.converged) {
                    ++notConverged;
                    ADD_FAILURE() << "not converged: level " << level << " " << sas::className(cls) << " #"
                                  << i;
                    continue;
                }
                ++byFeature[int(r.feature)];
                deepest = std::max(deepest, r.depth / c.size);
                shallowest = std::min(shallowest, r.depth / c.size);
                const Real de = (r.depth - Real(ref.depth)) / c.size;
                // The solver below the reference: the reference's samples missed the basin (its value is
                // a true g too, so the solver's is the better minimum).
                if (de < -depthTol) {
                    ++refMissed;
                    continue;
                }
                const Real ne = angle(r.normal, ref.normal);
                cellDepth = std::max(cellDepth, de);
                cellNormal = std::max(cellNormal, ne);
                if (de > depthTol || ne > normalTol) {
                    ++failures;
                    ADD_FAILURE() << "level " << level << " " << sas::className(cls) << " #" << i
                                  << ": depth " << r.depth << " reference " << double(ref.depth) << " (error "
                                  << de << " of the size), normal error " << ne << " rad, feature "
                                  << int(r.feature) << " (reference's active vertices " << ref.activeVertices
                                  << "), steps " << r.steps;
                }
            }
            worstDepth = std::max(worstDepth, cellDepth);
            worstNormal = std::max(worstNormal, cellNormal);
            std::printf(
                "level %d %-15s depth error %.2e normal error %.2e rad (depths %.2g..%.2g of the size)\n",
                level, sas::className(cls), cellDepth, cellNormal, shallowest, deepest);
        }
    std::printf("%ld configurations (vertex %ld, edge %ld, face %ld contacts): worst depth error %.2e of the "
                "size, normal %.2e rad; %ld failures, %ld not converged, %ld where the reference missed\n",
                total, byFeature[0], byFeature[1], byFeature[2], worstDepth, worstNormal, failures,
                notConverged, refMissed);
    EXPECT_EQ(refMissed, 0);
}

TEST(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom, ContactAndSeparationBoundAsTheEngineCallsIt) {
    // go (stopping at the first separating direction) against the exact minimum: the same contact when
    // they overlap; apart, -penetrationDepth a lower bound of the distance (sleeping pairs).
    for (int level = 0; level <= OctahedronMesh::maxLevel; ++level)
        for (int cls = 0; cls < sas::NumClasses; ++cls) {
            std::mt19937_64 rng(77 + 1000 * level + cls);
            for (int i = 0; i < 30; ++i) {
                const sas::Config c = sas::draw(cls, level, rng);
                const SmoothAngularMtd r = solveExact(c);
                ASSERT_TRUE(r.converged);
                ScGeom g;
                const bool touching = Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(
                    c.A, poseOf(c.posA, c.oriA), c.B, poseOf(c.posB, c.oriB), nullptr, g);
                ASSERT_TRUE(g.converged);
                if (r.depth > depthTol * c.size) {
                    ASSERT_TRUE(touching);
                    EXPECT_NEAR(g.penetrationDepth, r.depth, depthTol * c.size);
                    EXPECT_LT(angle(g.normal, r.normal), normalTol);
                    const Vector3r mid = (r.witnessA + r.witnessB) / 2;
                    EXPECT_LT((g.contactPoint - mid).norm(), 1e-9 * c.size);
                    EXPECT_LT((g.branch1 - (g.contactPoint - poseOf(c.posA, c.oriA).centroid)).norm(), 1e-15);
                } else if (r.depth < -depthTol * c.size) {
                    ASSERT_FALSE(touching);
                    EXPECT_LE(g.penetrationDepth, 0);
                    EXPECT_GE(g.penetrationDepth, r.depth - depthTol * c.size); // -pd <= distance
                }
            }
        }
}

TEST(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom, ScaleFrameSwapAndDeterminism) {
    Real worstScale = 0, worstFrame = 0, worstSwap = 0, worstPoint = 0;
    for (int level = 0; level <= OctahedronMesh::maxLevel; ++level)
        for (int cls = 0; cls < sas::NumClasses; ++cls) {
            std::mt19937_64 rng(500 + 1000 * level + cls);
            for (int i = 0; i < 15; ++i) {
                const sas::Config c = sas::draw(cls, level, rng);
                ScGeom g0;
                const Pose pa = poseOf(c.posA, c.oriA), pb = poseOf(c.posB, c.oriB);
                const bool t0 =
                    Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, nullptr, g0);
                ASSERT_TRUE(g0.converged);
                // Determinism: the same call, the same bits.
                ScGeom g1;
                Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, nullptr, g1);
                EXPECT_EQ(g0.penetrationDepth, g1.penetrationDepth);
                EXPECT_EQ(g0.normal, g1.normal);
                if (!t0) continue;
                // Swapped bodies: the same depth and point, the normal reversed, the branches exchanged.
                ScGeom gs;
                ASSERT_TRUE(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::goSwapped(
                    c.B, pb, c.A, pa, nullptr, AngularSmoothParams{}, gs));
                worstSwap = std::max({worstSwap, std::abs(gs.penetrationDepth - g0.penetrationDepth) / c.size,
                                      angle(-gs.normal, g0.normal)});
                EXPECT_LT((gs.branch1 - (gs.contactPoint - pb.centroid)).norm(), 1e-15);
                // Scales 1e-3..1e3: every length times s.
                for (Real s : {1e-3, 1e-1, 10.0, 1e3}) {
                    std::array<Real, 6> ax = c.A.semiAxes(), bx = c.B.semiAxes();
                    for (Real& x : ax)
                        x *= s;
                    for (Real& x : bx)
                        x *= s;
                    const PolyEllipsoid A(ax);
                    const AngularPolyEllipsoid B(bx, level);
                    ScGeom gk;
                    const Pose qa{pa.centre * s, pa.ori, pa.centroid * s},
                        qb{pb.centre * s, pb.ori, pb.centroid * s};
                    ASSERT_TRUE(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(A, qa, B, qb, nullptr, gk));
                    worstScale = std::max({worstScale,
                                           std::abs(gk.penetrationDepth / s - g0.penetrationDepth) / c.size,
                                           angle(gk.normal, g0.normal)});
                    worstPoint =
                        std::max(worstPoint, (gk.contactPoint / s - g0.contactPoint).norm() / c.size);
                }
                // The whole scene turned about a point and moved.
                const Eigen::Quaterniond Q = sas::randomRotation(rng);
                const Vector3r T(0.3, -1.2, 2.1);
                const auto move = [&](const Pose& p) {
                    return Pose{Q * p.centre + T, Q * p.ori, Q * p.centroid + T};
                };
                ScGeom gq;
                ASSERT_TRUE(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, move(pa), c.B, move(pb),
                                                                              nullptr, gq));
                worstFrame =
                    std::max({worstFrame, std::abs(gq.penetrationDepth - g0.penetrationDepth) / c.size,
                              angle(gq.normal, Q * g0.normal)});
                worstPoint =
                    std::max(worstPoint, (gq.contactPoint - (Q * g0.contactPoint + T)).norm() / c.size);
                worstPoint = std::max(worstPoint, (gs.contactPoint - g0.contactPoint).norm() / c.size);
            }
        }
    std::printf("worst relative differences: scale %.2e, frame %.2e, swap %.2e, contact point %.2e\n",
                worstScale, worstFrame, worstSwap, worstPoint);
    EXPECT_LT(worstScale, depthTol);
    EXPECT_LT(worstFrame, depthTol);
    EXPECT_LT(worstSwap, depthTol);
    EXPECT_LT(worstPoint, 1e-9);
}

TEST(Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom, WarmStartFollowsAMovingContact) {
    // A pair moved a little per step, warm-started from its last answer, stays on the cold answer (on
    // a minimum at least as deep, where the overlap is deep).
    for (int level = 0; level <= OctahedronMesh::maxLevel; ++level) {
        std::mt19937_64 rng(900 + level);
        for (int i = 0; i < 20; ++i) {
            sas::Config c = sas::draw(i % 3, level, rng);
            AngularContactWarm warm;
            const Eigen::Quaterniond spin(Eigen::AngleAxisd(1e-3, Vector3r(0.3, 0.5, 0.8).normalized()));
            for (int step = 0; step < 30; ++step) {
                c.oriB = spin * c.oriB;
                c.posB += Vector3r(1e-4, -2e-4, 0.5e-4) * c.size;
                ScGeom gw, gc;
                const Pose pa = poseOf(c.posA, c.oriA), pb = poseOf(c.posB, c.oriB);
                const bool tw =
                    Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, &warm, gw);
                const bool tc =
                    Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(c.A, pa, c.B, pb, nullptr, gc);
                ASSERT_TRUE(gw.converged && gc.converged);
                ASSERT_EQ(tw, tc);
                if (!tc) continue;
                EXPECT_GE(warm.vertex[1], 0);
                // Deep, the warm start follows the minimum it had, which a rival may undercut.
                EXPECT_GE(gw.penetrationDepth, gc.penetrationDepth - depthTol * c.size);
                if (gc.penetrationDepth > AngularSmoothParams{}.deepOverlap * c.size) continue;
                EXPECT_NEAR(gw.penetrationDepth, gc.penetrationDepth, depthTol * c.size);
                EXPECT_LT(angle(gw.normal, gc.normal), normalTol);
            }
        }
    }
}
