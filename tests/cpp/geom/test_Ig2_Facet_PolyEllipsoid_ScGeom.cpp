#include "geom/FacetContacts.hpp"
#include "geom/Ig2_Facet_PolyEllipsoid_ScGeom.hpp"
#include "geom/PointDistance.hpp"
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

// Overlap along n from its definition: h_tri(n) = max_k n.v_k, plus the facet's radius.
Real overlap(const Facet& f, const PolyEllipsoid& s, const Pose& p, const Vector3r& n) {
    const Real h = std::max({n.dot(f.v[0]), n.dot(f.v[1]), n.dot(f.v[2])});
    return h + f.radius + s.supportFunction(p.ori.conjugate() * (-n)) - n.dot(p.centre);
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

// Nearest triangle point, independently of the functor: the plane projection if inside, else
// the nearest of the three segments.
Vector3r nearestOnTriangle(const Facet& f, const Vector3r& c) {
    const Vector3r N = (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]).normalized();
    const Vector3r pr = c - N.dot(c - f.v[0]) * N;
    bool inside = true;
    for (int k = 0; k < 3; ++k)
        inside = inside && (f.v[(k + 1) % 3] - f.v[k]).cross(pr - f.v[k]).dot(N) >= 0;
    if (inside) return pr;
    Vector3r best;
    Real bd = INFINITY;
    for (int k = 0; k < 3; ++k) {
        const Vector3r a = f.v[k], e = f.v[(k + 1) % 3] - a;
        const Vector3r q = a + std::clamp((c - a).dot(e) / e.squaredNorm(), 0.0, 1.0) * e;
        if ((c - q).norm() < bd) {
            bd = (c - q).norm();
            best = q;
        }
    }
    return best;
}

Facet randomFacet(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (;;) {
        Facet f{{Vector3r(u(rng), u(rng), u(rng)), Vector3r(u(rng), u(rng), u(rng)),
                 Vector3r(u(rng), u(rng), u(rng))},
                0};
        // Counter-clockwise seen from +N by construction; skip slivers.
        const Real area = 0.5 * (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]).norm();
        if (area > 0.1) return f;
    }
}

bool missesBoundingSphere(const Facet& f, const PolyEllipsoid& s, const Pose& p) {
    return (p.centre - nearestOnTriangle(f, p.centre)).norm() > s.maxSemiAxis() + f.radius;
}

// The same contact to the last bit: geometry and the feature the mesh rule reads.
void expectSameContact(const ScGeom& a, const FacetFeature& fa, const ScGeom& b, const FacetFeature& fb,
                       int k) {
    EXPECT_EQ(a.penetrationDepth, b.penetrationDepth) << k;
    EXPECT_EQ(a.normal, b.normal) << k;
    EXPECT_EQ(a.contactPoint, b.contactPoint) << k;
    EXPECT_EQ(a.branch1, b.branch1) << k;
    EXPECT_EQ(a.branch2, b.branch2) << k;
    EXPECT_EQ(fa.type, fb.type) << k;
    EXPECT_EQ(fa.index, fb.index) << k;
}

} // namespace

// A random facet (every third one a PFacet of radius up to 0.05) and a particle beside it: its
// centre within reach times its longest semi-axis of a point of the triangle or near its boundary.
struct FacetScene {
    Facet f;
    PolyEllipsoid s;
    Pose p;
};
FacetScene besideFacet(std::mt19937_64& rng, int k, Real reach) {
    std::uniform_real_distribution<double> u(-1, 1);
    Facet f = randomFacet(rng);
    f.radius = k % 3 ? 0.0 : 0.05 * std::abs(u(rng));
    const PolyEllipsoid s = test::randomShape(rng, 0.05, 0.5);
    const Real a = 1.3 * std::abs(u(rng)), b = 1.3 * std::abs(u(rng)) * (1 - std::min(a, 1.0));
    const Vector3r on = f.v[0] + a * (f.v[1] - f.v[0]) + b * (f.v[2] - f.v[0]);
    const Pose p =
        pose(on + reach * s.maxSemiAxis() * std::abs(u(rng)) * Vector3r(u(rng), u(rng), u(rng)).normalized(),
             test::randomRotation(rng));
    return {f, s, p};
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, SphereIsYadeFacetSphere) {
    // YADE Ig2_Facet_Sphere_ScGeom (shrinkFactor 0): depth r - distance to the triangle, normal from
    // the nearest triangle point to the centre, contactPoint = c - (r - depth/2) normal. A PFacet
    // adds its radius. The normal's accuracy is limited by eps times coordinates / distance.
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(-1, 1);
    int contacts = 0, faces = 0;
    for (int k = 0; k < 3000; ++k) {
        Facet f = randomFacet(rng);
        f.radius = k % 2 ? 0.0 : 0.1 * std::abs(u(rng));
        const Real r = 0.05 + 0.5 * std::abs(u(rng));
        const PolyEllipsoid s(r, r, r, r, r, r);
        const Vector3r c = (f.v[0] + f.v[1] + f.v[2]) / 3 + 1.2 * Vector3r(u(rng), u(rng), u(rng));
        ScGeom g;
        FacetFeature feat;
        const Vector3r bodyPos(0.3, 0.2, 0.1);
        const bool touch =
            Ig2_Facet_PolyEllipsoid_ScGeom::go(f, bodyPos, s, pose(c, test::randomRotation(rng)), g, &feat);
        const Vector3r q = nearestOnTriangle(f, c);
        const Real dist = (c - q).norm();
        const Real depth = r + f.radius - dist;
        if (depth < 0) {
            EXPECT_FALSE(touch);
            continue;
        }
        ++contacts;
        faces += feat.type == FacetFeature::Face;
        const Vector3r n = (c - q) / dist;
        const Real kappa = 1 + (c.norm() + 2) / dist;
        EXPECT_TRUE(touch);
        EXPECT_NEAR(g.penetrationDepth, depth, 1e-14 * 4);
        EXPECT_LT((g.normal - n).norm(), 2e-14 * kappa);
        EXPECT_LT((g.contactPoint - (c - (r - 0.5 * depth) * n)).norm(), 2e-14 * kappa);
        EXPECT_LT((g.branch1 - (g.contactPoint - bodyPos)).norm(), 1e-15 * 4);
        EXPECT_TRUE(g.converged);
    }
    EXPECT_GT(contacts, 250);
    EXPECT_GT(faces, 50);
    EXPECT_LT(faces, contacts - 50);
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, SphereClosedFormIsTheGeneralSolversAnswer) {
    // goSphere (which go() takes for a sphere) against goGeneral on the same sphere: the same feature
    // for the mesh rule, depth, normal and contact point when they touch, the same signed distance
    // apart (goGeneral's bounding-sphere exit is exact for a sphere), PFacets and plain facets.
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> u(-1, 1);
    int touching = 0, apart = 0, byType[3] = {0, 0, 0};
    for (int k = 0; k < 6000; ++k) {
        Facet f = randomFacet(rng);
        f.radius = k % 2 ? 0.0 : 0.1 * std::abs(u(rng));
        const Real r = 0.05 + 0.5 * std::abs(u(rng));
        const PolyEllipsoid s(r, r, r, r, r, r);
        const Vector3r c = (f.v[0] + f.v[1] + f.v[2]) / 3 + 1.2 * Vector3r(u(rng), u(rng), u(rng));
        const Pose p = pose(c, test::randomRotation(rng));
        ScGeom gs, gg;
        FacetFeature fs, fg;
        const Vector3r bodyPos(0.3, 0.2, 0.1);
        const bool ts = Ig2_Facet_PolyEllipsoid_ScGeom::goSphere(f, bodyPos, r, p, gs, &fs);
        const bool tg = Ig2_Facet_PolyEllipsoid_ScGeom::goGeneral(f, bodyPos, s, p, gg, &fg, false, nullptr);
        ASSERT_TRUE(gg.converged);
        EXPECT_EQ(ts, tg) << k;
        EXPECT_NEAR(gs.penetrationDepth, gg.penetrationDepth, 1e-12 * r) << k;
        if (!ts) {
            ++apart;
            continue;
        }
        EXPECT_EQ(int(fs.type), int(fg.type)) << k;
        EXPECT_EQ(fs.index, fg.index) << k;
        EXPECT_LT((gs.normal - gg.normal).norm(), 1e-8) << k;
        EXPECT_LT((gs.contactPoint - gg.contactPoint).norm(), 1e-9 * r) << k;
        EXPECT_EQ(gs.iterations, 0);
        ++touching;
        ++byType[int(fs.type)];
    }
    EXPECT_GT(touching, 500);
    EXPECT_GT(apart, 200);
    for (int t = 0; t < 3; ++t)
        EXPECT_GT(byType[t], 30) << "feature type " << t;
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, SphereCentreOnThePlaneIsRefusedByTheClosedForm) {
    Facet f;
    f.v[0] = Vector3r(0, 0, 0);
    f.v[1] = Vector3r(1, 0, 0);
    f.v[2] = Vector3r(0, 1, 0);
    f.radius = 0;
    ScGeom g;
    EXPECT_THROW(Ig2_Facet_PolyEllipsoid_ScGeom::goSphere(
                     f, Vector3r::Zero(), 0.1, pose(Vector3r(0.2, 0.2, 0), Eigen::Quaterniond::Identity()), g,
                     nullptr),
                 std::invalid_argument);
    // go() hands that case to the general solver, which gives one of the two face normals
    const PolyEllipsoid s(0.1, 0.1, 0.1, 0.1, 0.1, 0.1);
    EXPECT_TRUE(Ig2_Facet_PolyEllipsoid_ScGeom::go(
        f, Vector3r::Zero(), s, pose(Vector3r(0.2, 0.2, 0), Eigen::Quaterniond::Identity()), g));
    EXPECT_NEAR(std::abs(g.normal[2]), 1, 1e-15);
    EXPECT_NEAR(g.penetrationDepth, 0.1, 1e-15);
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, RandomContactsAreGlobalMinima) {
    std::mt19937_64 rng(42);
    const auto dirs = fibonacciSphere(6000);
    int failures = 0, contacts = 0, deepCases = 0, deepMisses = 0;
    int byType[3] = {0, 0, 0};
    for (int k = 0; k < 600; ++k) {
        const auto [f, s, p] = besideFacet(rng, k, 1.0);
        ScGeom g;
        FacetFeature feat;
        const bool touch = Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g, &feat);
        Real sampled = INFINITY;
        for (const auto& n : dirs)
            sampled = std::min(sampled, overlap(f, s, p, n));
        if (missesBoundingSphere(f, s, p)) {
            EXPECT_FALSE(touch);
            EXPECT_LT(sampled, 0);
            continue;
        }
        if (!std::isfinite(g.penetrationDepth) || !g.normal.allFinite() || !g.converged) ++failures;
        contacts += touch;
        byType[feat.type] += touch;
        EXPECT_NEAR(overlap(f, s, p, g.normal), g.penetrationDepth, 1e-13);
        if (feat.type == FacetFeature::Face) {
            // The face's deepest point lies over the triangle: the mesh's contact, by definition
            // (a single facet might be escaped sideways for less).
            const Vector3r q = g.contactPoint - 0.5 * g.penetrationDepth * g.normal;
            const Vector3r N = (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]).normalized();
            EXPECT_LT(g.normal.cross(N).norm(), 1e-15);
            const Vector3r pr = q - N.dot(q - f.v[0]) * N;
            EXPECT_LT((nearestOnTriangle(f, pr) - pr).norm(), 1e-14);
            continue;
        }
        // A vertex or edge buried deeper than half the smallest semi-axis can show several local
        // minima (the documented failure mode): there misses are counted, not excluded.
        const bool deep = g.penetrationDepth > 0.5 * s.minSemiAxis();
        deepCases += deep;
        bool miss = sampled < g.penetrationDepth - 1e-13;
        for (Real sgn : {1.0, -1.0}) {
            const Real eps = 1e-5 * s.minSemiAxis();
            Pose p2 = p;
            p2.centre += (g.penetrationDepth - sgn * eps) * g.normal;
            ScGeom g2;
            Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p2, g2);
            miss = miss || std::abs(g2.penetrationDepth - sgn * eps) > 1e-12;
        }
        if (deep)
            deepMisses += miss;
        else
            EXPECT_FALSE(miss) << k << " sampled " << sampled << " depth " << g.penetrationDepth;
        EXPECT_LT(sampled - g.penetrationDepth, 0.05);
        // Reversing the vertex order (the facet's normal) changes nothing.
        ScGeom gs;
        Ig2_Facet_PolyEllipsoid_ScGeom::go(Facet{{f.v[0], f.v[2], f.v[1]}, f.radius}, Vector3r::Zero(), s, p,
                                           gs);
        EXPECT_NEAR(gs.penetrationDepth, g.penetrationDepth, 1e-13);
        EXPECT_LT((gs.normal - g.normal).norm(), 1e-7);
    }
    EXPECT_EQ(failures, 0);
    std::printf("deep (> minSemiAxis/2) contacts: %d, not the global minimum: %d\n", deepCases, deepMisses);
    EXPECT_LE(deepMisses, deepCases / 20);
    EXPECT_GT(contacts, 150);
    EXPECT_GT(byType[FacetFeature::Face], 30);
    EXPECT_GT(byType[FacetFeature::Edge], 30);
    EXPECT_GT(byType[FacetFeature::Vertex], 10);
}

// stopWhenSeparated (the engine's setting): a contact comes out the very same; a separated pair
// stops at the first direction that proves it, with a negative upper bound of its signed distance
// (at or above the exact one), and a face normal that proves it ends the call before any edge or
// vertex is solved.
TEST(Ig2_Facet_PolyEllipsoid_ScGeom, StoppingWhenSeparatedKeepsContactsAndBoundsGaps) {
    std::mt19937_64 rng(7);
    int contacts = 0, separated = 0, byFace = 0, bounded = 0;
    for (int k = 0; k < 2000; ++k) {
        const auto [f, s, p] = besideFacet(rng, k, 1.2);
        if (missesBoundingSphere(f, s, p)) continue;
        ScGeom exact, fast;
        FacetFeature fe, ff;
        const bool te = Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, exact, &fe);
        const bool tf = Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, fast, &ff, true);
        ASSERT_EQ(te, tf) << k;
        if (te) {
            ++contacts;
            expectSameContact(fast, ff, exact, fe, k);
            continue;
        }
        ++separated;
        EXPECT_LT(fast.penetrationDepth, 0) << k;
        EXPECT_GE(fast.penetrationDepth, exact.penetrationDepth - 1e-15) << k;
        EXPECT_TRUE(fast.converged) << k;
        // the value is g along the normal it reports
        EXPECT_NEAR(overlap(f, s, p, fast.normal), fast.penetrationDepth, 1e-13) << k;
        bounded += fast.penetrationDepth > exact.penetrationDepth;
        const Vector3r N = (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]).normalized();
        if (fast.normal.cross(N).norm() < 1e-15) {
            ++byFace;
            EXPECT_EQ(fast.iterations, 0) << k;
        }
    }
    std::printf(
        "  %d contacts, %d separated (%d stopped by a face normal, %d with a bound above the exact gap)\n",
        contacts, separated, byFace, bounded);
    EXPECT_GT(contacts, 200);
    EXPECT_GT(byFace, 200);
    EXPECT_GT(bounded, 100);
}

// A warm normal (the engine's: the pair's last one) that still separates ends the call there, with g
// along it; one that does not changes nothing, contacts being the same bits as a cold call. Warm
// normals: a separated pair's own stopping normal turned by up to 0.1 rad (a pair that moved a little
// since), and random directions (mostly useless: they must cost nothing but the test).
TEST(Ig2_Facet_PolyEllipsoid_ScGeom, AWarmNormalThatStillSeparatesEndsTheCall) {
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(-1, 1);
    int contacts = 0, separated = 0, endedWarm = 0, turnedTried = 0, turnedEnded = 0;
    for (int k = 0; k < 3000; ++k) {
        const auto [f, s, p] = besideFacet(rng, k, 1.2);
        if (missesBoundingSphere(f, s, p)) continue;
        ScGeom cold, exact;
        FacetFeature fc, fe;
        const bool tc = Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, cold, &fc, true);
        Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, exact, &fe);
        Vector3r warm = Vector3r(u(rng), u(rng), u(rng)).normalized();
        const bool turned = !tc && k % 2 == 0;
        if (turned) {
            const Vector3r axis = cold.normal.cross(Vector3r(u(rng), u(rng), u(rng))).normalized();
            warm = Eigen::AngleAxisd(0.1 * std::abs(u(rng)), axis) * cold.normal;
        }
        ScGeom g;
        FacetFeature fw;
        const bool tw = Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g, &fw, true, &warm);
        ASSERT_EQ(tw, tc) << k;
        // Without stopWhenSeparated the warm normal is not used: the exact signed distance comes out.
        ScGeom ge;
        Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, ge, nullptr, false, &warm);
        EXPECT_EQ(ge.penetrationDepth, exact.penetrationDepth) << k;
        EXPECT_EQ(ge.normal, exact.normal) << k;
        if (tc) {
            ++contacts;
            expectSameContact(g, fw, cold, fc, k);
            continue;
        }
        ++separated;
        turnedTried += turned;
        EXPECT_LT(g.penetrationDepth, 0) << k;
        EXPECT_GE(g.penetrationDepth, exact.penetrationDepth - 1e-15) << k;
        EXPECT_NEAR(overlap(f, s, p, g.normal), g.penetrationDepth, 1e-13) << k;
        const bool byWarm = g.normal == warm;
        if (byWarm) {
            EXPECT_EQ(g.iterations, 0) << k;
            EXPECT_EQ(fw.type, FacetFeature::Face) << k;
        } else {
            // not ended by the warm normal: the cold call's very result
            EXPECT_EQ(g.penetrationDepth, cold.penetrationDepth) << k;
            EXPECT_EQ(g.normal, cold.normal) << k;
        }
        endedWarm += byWarm;
        turnedEnded += byWarm && turned;
    }
    std::printf(
        "  %d contacts, %d separated: %d ended by the warm normal (%d of %d turned by up to 0.1 rad)\n",
        contacts, separated, endedWarm, turnedEnded, turnedTried);
    EXPECT_GT(contacts, 300);
    EXPECT_GT(turnedTried, 300);
    EXPECT_GT(turnedEnded, 0.5 * turnedTried);
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, ScaleAndRigidMotionInvariant) {
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> u(-1, 1);
    int n = 0;
    for (int k = 0; k < 300; ++k) {
        Facet f = randomFacet(rng);
        f.radius = k % 2 ? 0.0 : 0.03;
        const PolyEllipsoid s = test::randomShape(rng, 0.05, 0.5);
        const Vector3r on = f.v[k % 3] + 0.2 * (f.v[(k + 1) % 3] - f.v[k % 3]) * std::abs(u(rng));
        const Pose p = pose(on + 0.8 * s.maxSemiAxis() * Vector3r(u(rng), u(rng), u(rng)).normalized(),
                            test::randomRotation(rng));
        if (missesBoundingSphere(f, s, p)) continue;
        ++n;
        ScGeom g;
        Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g);
        for (Real fs : {1e-3, 1e3}) {
            ScGeom gf;
            Ig2_Facet_PolyEllipsoid_ScGeom::go(Facet{{fs * f.v[0], fs * f.v[1], fs * f.v[2]}, fs * f.radius},
                                               Vector3r::Zero(), scaled(s, fs),
                                               Pose{fs * p.centre, p.ori, fs * p.centroid}, gf);
            EXPECT_NEAR(gf.penetrationDepth / fs, g.penetrationDepth, 1e-12);
            EXPECT_LT((gf.normal - g.normal).norm(), 1e-12);
            EXPECT_LT((gf.contactPoint / fs - g.contactPoint).norm(), 1e-12 * (1 + g.contactPoint.norm()));
        }
        const Eigen::Quaterniond Q = test::randomRotation(rng);
        const Vector3r T(u(rng), u(rng), u(rng));
        ScGeom gr;
        Ig2_Facet_PolyEllipsoid_ScGeom::go(Facet{{Q * f.v[0] + T, Q * f.v[1] + T, Q * f.v[2] + T}, f.radius},
                                           T, s, Pose{Q * p.centre + T, Q * p.ori, Q * p.centroid + T}, gr);
        EXPECT_NEAR(gr.penetrationDepth, g.penetrationDepth, 1e-13);
        EXPECT_LT((gr.normal - Q * g.normal).norm(), 1e-10);
        EXPECT_LT((gr.contactPoint - (Q * g.contactPoint + T)).norm(), 1e-11);
    }
    EXPECT_GT(n, 100);
}

namespace {

// Total kept depth, kept count and the kept normals of one particle against a mesh.
struct MeshResult {
    Real depth = 0;
    int count = 0;
    Vector3r normal = Vector3r::Zero();
};

MeshResult meshContact(const std::vector<Facet>& mesh, const PolyEllipsoid& s, const Pose& p) {
    std::vector<FacetContactRef> refs;
    for (const auto& f : mesh) {
        ScGeom g;
        FacetFeature feat;
        if (Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g, &feat))
            refs.push_back({&f, feat, g.normal, g.penetrationDepth});
    }
    bool keep[16];
    selectFacetContacts(refs.data(), int(refs.size()), keep, 1e-12);
    MeshResult r;
    for (size_t i = 0; i < refs.size(); ++i)
        if (keep[i]) {
            r.depth += refs[i].depth;
            ++r.count;
            r.normal += refs[i].depth * refs[i].normal;
        }
    return r;
}

} // namespace

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, FlatMeshSlideIsContinuousAndNeverDoubled) {
    // Two coplanar triangles sharing the diagonal of the unit square, and a fan of six around a
    // vertex: a particle sliding across the shared edge, through the shared vertex and along the
    // shared edge itself keeps exactly one contact with the plane's depth and normal.
    std::vector<Facet> square{Facet{{Vector3r(0, 0, 0), Vector3r(1, 0, 0), Vector3r(0, 1, 0)}, 0},
                              Facet{{Vector3r(1, 0, 0), Vector3r(1, 1, 0), Vector3r(0, 1, 0)}, 0}};
    std::vector<Facet> fan;
    for (int i = 0; i < 6; ++i)
        fan.push_back(Facet{
            {Vector3r(0.5, 0.5, 0),
             Vector3r(0.5, 0.5, 0) + Vector3r(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0),
             Vector3r(0.5, 0.5, 0) + Vector3r(std::cos((i + 1) * M_PI / 3), std::sin((i + 1) * M_PI / 3), 0)},
            0});
    std::mt19937_64 rng(44);
    const PolyEllipsoid shapes[] = {PolyEllipsoid(0.1, 0.07, 0.06, 0.05, 0.05, 0.035),
                                    PolyEllipsoid(0.1, 0.1, 0.1, 0.1, 0.1, 0.002),
                                    PolyEllipsoid(0.15, 0.15, 0.01, 0.01, 0.01, 0.01)};
    int checked = 0;
    for (const auto& s : shapes)
        for (int trial = 0; trial < 6; ++trial) {
            const Eigen::Quaterniond q = test::randomRotation(rng);
            const Real h = s.supportFunction(q.conjugate() * Vector3r(0, 0, -1));
            const Real depth = 0.004;
            // Paths: across the diagonal, through the square's... and the fan's centre, along the diagonal.
            const Vector3r starts[] = {Vector3r(0.2, 0.3, 0), Vector3r(0.2, 0.5, 0), Vector3r(0.8, 0.2, 0)};
            const Vector3r ends[] = {Vector3r(0.7, 0.8, 0), Vector3r(0.8, 0.5, 0), Vector3r(0.2, 0.8, 0)};
            for (int path = 0; path < 3; ++path)
                for (int i = 0; i <= 400; ++i) {
                    // The particle's deepest point moves along the path.
                    const Vector3r deepest = q * s.support(q.conjugate() * Vector3r(0, 0, -1));
                    Vector3r at = starts[path] + (ends[path] - starts[path]) * (i / 400.0);
                    at.z() = h - depth;
                    const Pose p = pose(at - Vector3r(deepest.x(), deepest.y(), 0), q);
                    for (const auto* mesh : {&square, &fan}) {
                        const MeshResult r = meshContact(*mesh, s, p);
                        ASSERT_EQ(r.count, 1) << "path " << path << " i " << i;
                        EXPECT_NEAR(r.depth, depth, 1e-14);
                        EXPECT_LT((r.normal / r.depth - Vector3r::UnitZ()).norm(), 1e-12);
                        ++checked;
                    }
                }
        }
    EXPECT_GT(checked, 10000);
}

TEST(Ig2_Facet_PolyEllipsoid_ScGeom, RidgeAndValley) {
    // Convex ridge along the y axis (two facets tilted down by 20 degrees): sliding over it, one
    // contact, depth and normal continuous. Concave valley: both faces kept where both touch.
    const Real t = 20 * M_PI / 180;
    auto mesh = [&](Real sgn) {
        const Vector3r l(-std::cos(t), 0, -sgn * std::sin(t)), r(std::cos(t), 0, -sgn * std::sin(t));
        return std::vector<Facet>{
            Facet{{Vector3r(0, -1, 0), Vector3r(0, 1, 0), l + Vector3r(0, 1, 0)}, 0},
            Facet{{Vector3r(0, -1, 0), l + Vector3r(0, 1, 0), l + Vector3r(0, -1, 0)}, 0},
            Facet{{Vector3r(0, -1, 0), r + Vector3r(0, -1, 0), r + Vector3r(0, 1, 0)}, 0},
            Facet{{Vector3r(0, -1, 0), r + Vector3r(0, 1, 0), Vector3r(0, 1, 0)}, 0}};
    };
    const std::vector<Facet> ridge = mesh(1), valley = mesh(-1);
    const PolyEllipsoid s(0.1, 0.07, 0.06, 0.05, 0.05, 0.035);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Vector3r(1, 2, 3).normalized()));
    MeshResult prev;
    Real maxJump = 0;
    const int steps = 6000;
    int touching = 0;
    const Vector3r nL(-std::sin(t), 0, std::cos(t)), nR(std::sin(t), 0, std::cos(t));
    const Real hL = s.supportFunction(q.conjugate() * (-nL)), hR = s.supportFunction(q.conjugate() * (-nR));
    for (int i = 0; i <= steps; ++i) {
        const Real x = -0.3 + 0.6 * i / steps;
        // Centre height: 0.003 into the lower of the two face planes, the ridge surface (continuous).
        const Real z = std::min((hL - 0.003 - nL.x() * x) / nL.z(), (hR - 0.003 - nR.x() * x) / nR.z());
        const Pose p = pose(Vector3r(x, 0.1, z), q);
        const MeshResult r = meshContact(ridge, s, p);
        // Near the ridge this path can lift the particle off the mesh: a contact may end, but
        // only by its depth going to zero, and there is never more than one.
        ASSERT_LE(r.count, 1) << i;
        if (r.count != prev.count && i > 0) {
            EXPECT_LT(std::max(r.depth, prev.depth), 2e-4) << i;
        }
        touching += r.count;
        if (prev.count == 1 && r.count == 1)
            maxJump = std::max(maxJump, std::abs(r.depth - prev.depth) +
                                            (r.normal / r.depth - prev.normal / prev.depth).norm());
        prev = r;
    }
    // Smooth motion of step 1e-4: over the ridge the normal turns by 2t within about the particle's
    // local radius, a few 1e-3 per step; a lost, doubled or wrong contact would jump by far more.
    EXPECT_LT(maxJump, 1e-2);
    EXPECT_GT(touching, steps / 2);
    // A particle sitting in the valley touching both faces keeps both contacts.
    const PolyEllipsoid ball(0.1, 0.1, 0.1, 0.1, 0.1, 0.1);
    const MeshResult v = meshContact(valley, ball, pose(Vector3r(0, 0.1, 0.1 / std::cos(t) - 0.005), q));
    EXPECT_EQ(v.count, 2);
}

// A particle over the middle of an edge: its vertices' cones hold no interior minimum, and the
// search must find that out at once (it used to creep to the cone's boundary in ~25 halvings per
// vertex, ten times the cost of the edge itself).
TEST(Ig2_Facet_PolyEllipsoid_ScGeom, EdgeContactFindsVertexConesEmptyQuickly) {
    std::mt19937_64 rng(22);
    const Facet f{{Vector3r(0, 0, 0), Vector3r(4, 0, 0), Vector3r(2, 3.5, 0)}, 0.1};
    int worst = 0;
    for (int k = 0; k < 200; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.5, 1.0);
        const Pose p0 = pose(Vector3r::Zero(), test::randomRotation(rng));
        // over the edge v0-v1 (y = 0), outside the triangle, 0.05 deep below the swept surface
        Pose p = p0;
        p.centre = Vector3r(2, -0.5 * s.minSemiAxis(),
                            0.1 - 0.05 + s.supportFunction(p.ori.conjugate() * Vector3r(0, 0, -1)));
        p.centroid = p.centre;
        ScGeom g;
        FacetFeature feat;
        if (!Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g, &feat)) continue;
        EXPECT_TRUE(g.converged);
        const auto dirs = fibonacciSphere(4000);
        Real gMin = INFINITY;
        for (const Vector3r& n : dirs)
            gMin = std::min(gMin, overlap(f, s, p, n));
        EXPECT_LE(g.penetrationDepth, gMin + 1e-12) << k; // a global minimum: no sampled normal below it
        worst = std::max(worst, g.iterations);
    }
    EXPECT_LE(worst, 40);
}

// The same particles over the middle of the PFacet's edge v0-v1, the edge outside them (phi < 0 at
// its minimum, the contact within the swept radius): both vertex cones at that edge's ends are ruled
// out by the gradient at the edge's minimum, with no search. The contact is still the global minimum,
// and its iterations are the edge's own (those of the edge's arc solve alone); a search of either
// vertex cone would add its own.
TEST(Ig2_Facet_PolyEllipsoid_ScGeom, AVertexNextToTheBestEdgeIsRuledOutByItsGradient) {
    std::mt19937_64 rng(22);
    const Facet f{{Vector3r(0, 0, 0), Vector3r(4, 0, 0), Vector3r(2, 3.5, 0)}, 0.1};
    const auto dirs = fibonacciSphere(4000);
    int edgeContacts = 0;
    for (int k = 0; k < 200; ++k) {
        const PolyEllipsoid s = test::randomShape(rng, 0.5, 1.0);
        Pose p = pose(Vector3r::Zero(), test::randomRotation(rng));
        p.centre = Vector3r(2, -0.5 * s.minSemiAxis(),
                            0.1 - 0.05 + s.supportFunction(p.ori.conjugate() * Vector3r(0, 0, -1)));
        p.centroid = p.centre;
        ScGeom g;
        FacetFeature feat;
        if (!Ig2_Facet_PolyEllipsoid_ScGeom::go(f, Vector3r::Zero(), s, p, g, &feat)) continue;
        Real gMin = INFINITY;
        for (const Vector3r& n : dirs)
            gMin = std::min(gMin, overlap(f, s, p, n));
        EXPECT_LE(g.penetrationDepth, gMin + 1e-12) << k;
        if (feat.type != FacetFeature::Edge || feat.index != 0 || !(g.penetrationDepth < f.radius)) continue;
        ++edgeContacts;
        // the edge's arc solve as the functor makes it: n = cos(theta) N + sin(theta) t_0, N = +z, t_0 = -y
        const Matrix3r Rt = p.ori.toRotationMatrix().transpose();
        const SupportGap e = minimizeSupportGapOnArc(s, Rt * (f.v[0] - p.centre), -(Rt * Vector3r::UnitZ()),
                                                     -(Rt * Vector3r(0, -1, 0)), 0, M_PI, 9);
        EXPECT_EQ(g.iterations, e.iterations) << k;
        EXPECT_NEAR(g.penetrationDepth, f.radius + e.phi, 1e-15) << k;
    }
    EXPECT_GT(edgeContacts, 80);
}
