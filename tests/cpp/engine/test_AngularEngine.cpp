// Angular poly-ellipsoids in the engine: the Mindlin refusal at bind, the contact beside smooth ones, exact
// boxes, bits independent of the thread count and of a checkpoint's round trip, and a particle resting on a
// wall face for 1e5 steps (the host's integration done here: leapfrog with NewtonIntegrator's local damping
// and YADE's aspherical rotation from the angular momentum).
#include "engine/PolyEllipsoidEngine.hpp"
#include "geom/Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "shape/AngularMassProperties.hpp"
#include "shape/MassProperties.hpp"
#include "support/RandomShapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace pe;

namespace {
const std::array<Real, 6> kAxes = {1.0, 0.7, 0.6, 0.5, 0.5, 0.35};

FrictMat material() {
    FrictMat m;
    m.young = 1e7;
    m.poisson = 0.3;
    m.frictionAngle = 0.5;
    return m;
}

// The YADE state of a body whose shape frame has centre c and orientation q.
BodyState stateAt(const MassProperties& mp, const Vector3r& c, const Eigen::Quaterniond& q) {
    BodyState st;
    st.ori = (q * mp.principalOrientation).normalized();
    st.pos = c + q * mp.centroid;
    return st;
}

// n angular particles (level 1, random semi-axes 0.5..1) on a lattice of side x side columns, pitch
// 1.5, above a wall at z = 0.
PolyEllipsoidEngine lattice(int threads, int n = 343, int side = 7, unsigned seed = 4) {
    EngineParams p;
    p.threads = threads;
    PolyEllipsoidEngine e(p);
    const int mat = e.addMaterial(material());
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < n; ++k) {
        const AngularPolyEllipsoid s(test::randomShape(rng, 0.5, 1.0).semiAxes(), 1);
        const int slot = e.addAngularPolyEllipsoid(k, s, mat, 1.0);
        BodyState st =
            stateAt(massProperties(s),
                    Vector3r(1.5 * (k % side), 1.5 * ((k / side) % side), 0.9 + 1.5 * (k / (side * side))) +
                        0.1 * Vector3r(u(rng), u(rng), u(rng)),
                    test::randomRotation(rng));
        st.vel = Vector3r(u(rng), u(rng), u(rng));
        st.angVel = Vector3r(u(rng), u(rng), u(rng));
        e.setState(slot, st);
    }
    e.setState(e.addWall(n, 2, 1, mat), BodyState());
    return e;
}
} // namespace

TEST(AngularEngine, MindlinIsRefusedNamingTheBody) {
    EngineParams p;
    p.law = ContactLaw::Mindlin;
    PolyEllipsoidEngine e(p);
    const int mat = e.addMaterial(material());
    try {
        e.addAngularPolyEllipsoid(7, AngularPolyEllipsoid(kAxes, 2), mat, 1.0);
        FAIL() << "no throw";
    } catch (const std::invalid_argument& x) {
        EXPECT_NE(std::string(x.what()).find("angular poly-ellipsoid 7: law 'Mindlin'"), std::string::npos)
            << x.what();
    }
}

TEST(AngularEngine, AngularBesideSmoothTakesTheSmoothAngularContactEitherWay) {
    // A smooth and an angular particle pressed together, in either slot order: the engine's contact is
    // the smooth-angular functor's (goSwapped when the angular particle is body 1), under the same law.
    const AngularPolyEllipsoid ang(kAxes, 2);
    const PolyEllipsoid smooth(kAxes);
    const Eigen::Quaterniond qa(Eigen::AngleAxisd(0.4, Vector3r(1, 2, 3).normalized())),
        qs(Eigen::AngleAxisd(-0.9, Vector3r(3, -1, 2).normalized()));
    const Vector3r ca(0, 0, 0), cs(1.35, 0.1, -0.05);
    for (bool angularFirst : {true, false}) {
        PolyEllipsoidEngine e;
        const int mat = e.addMaterial(material());
        int sa, ss;
        if (angularFirst) {
            sa = e.addAngularPolyEllipsoid(3, ang, mat, 1.0);
            ss = e.addPolyEllipsoid(5, smooth, mat, 1.0);
        } else {
            ss = e.addPolyEllipsoid(3, smooth, mat, 1.0);
            sa = e.addAngularPolyEllipsoid(5, ang, mat, 1.0);
        }
        e.setState(sa, stateAt(massProperties(ang), ca, qa));
        e.setState(ss, stateAt(massProperties(smooth), cs, qs));
        e.step(1e-5);
        ASSERT_EQ(e.pairs().size(), 1u);
        ASSERT_EQ(e.counters().contacts, 1);
        EXPECT_EQ(e.counters().nonConverged, 0);
        const EngineContact& c = e.contactOf(0);
        const Pose pa{ca, qa, ca + qa * massProperties(ang).centroid},
            ps{cs, qs, cs + qs * massProperties(smooth).centroid};
        ScGeom g;
        ASSERT_TRUE(angularFirst
                        ? Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::goSwapped(
                              ang, pa, smooth, ps, nullptr, AngularSmoothParams{}, g)
                        : Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(smooth, ps, ang, pa, nullptr, g));
        // (the state's round trip through the principal frame costs a few ulps)
        EXPECT_NEAR(c.geom.penetrationDepth, g.penetrationDepth, 1e-12);
        EXPECT_LT((c.geom.normal - g.normal).norm(), 1e-10);
        EXPECT_LT((c.geom.contactPoint - g.contactPoint).norm(), 1e-10);
        EXPECT_GT(c.phys.normalForce.norm(), 0);
        EXPECT_GT(c.phys.normalForce.dot(g.normal), 0); // YADE: on body 2 along the normal
        EXPECT_FALSE(e.pairs()[0].sphereLike);
        EXPECT_GE(e.pairs()[0].warmVertex[angularFirst ? 0 : 1], 0);
    }
}

TEST(AngularEngine, BoxIsTheTurnedPolyhedronsExactBox) {
    PolyEllipsoidEngine e;
    const int mat = e.addMaterial(material());
    const AngularPolyEllipsoid s(kAxes, 2);
    const int slot = e.addAngularPolyEllipsoid(0, s, mat, 1.0);
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vector3r(1, 2, 3).normalized()));
    e.setState(slot, stateAt(massProperties(s), Vector3r(1, 2, 3), q));
    e.step(1e-4);
    Vector3r lo = Vector3r::Constant(1e9), hi = -lo;
    for (int i = 0; i < s.vertexCount(); ++i) {
        const Vector3r x = Vector3r(1, 2, 3) + q * s.vertex(i);
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    // (the state's round trip through the principal frame costs a few ulps)
    EXPECT_LT((e.poses().boxes()[slot].min - lo).norm(), 1e-14);
    EXPECT_LT((e.poses().boxes()[slot].max - hi).norm(), 1e-14);
}

TEST(AngularEngine, ResultsDoNotDependOnThreads) {
    // Above the parallel thresholds: >= 256 bodies, >= 512 pairs.
    PolyEllipsoidEngine a = lattice(1, 1000, 10), b = lattice(2, 1000, 10);
    for (int step = 0; step < 3; ++step) {
        a.step(1e-4);
        b.step(1e-4);
    }
    ASSERT_GT(a.counters().contacts, 30);
    ASSERT_GT(a.pairs().size(), 512u);
    EXPECT_EQ(a.counters().nonConverged, 0);
    EXPECT_EQ(a.counters().contacts, b.counters().contacts);
    for (int s = 0; s < a.bodies().size(); ++s) {
        EXPECT_EQ(a.force(s), b.force(s)) << s;
        EXPECT_EQ(a.torque(s), b.torque(s)) << s;
    }
    for (std::size_t i = 0; i < a.pairs().size(); ++i)
        EXPECT_FALSE(a.pairs()[i].sphereLike) << i;
}

TEST(AngularEngine, StateTextCarriesTheWarmVerticesToTheSameBits) {
    PolyEllipsoidEngine a = lattice(1, 100);
    a.step(1e-4);
    a.step(1e-4);
    long warm = 0;
    for (const EnginePair& p : a.pairs())
        warm += p.warmVertex[0] >= 0;
    ASSERT_GT(warm, 30);
    PolyEllipsoidEngine b = lattice(1, 100);
    b.stateFromText(a.stateToText());
    EXPECT_EQ(b.stateToText().substr(b.stateToText().find("pairs")),
              a.stateToText().substr(a.stateToText().find("pairs")));
    a.step(1e-4);
    b.step(1e-4);
    ASSERT_GT(a.counters().contacts, 10);
    for (int s = 0; s < a.bodies().size(); ++s) {
        EXPECT_EQ(a.force(s), b.force(s)) << s;
        EXPECT_EQ(a.torque(s), b.torque(s)) << s;
    }
}

TEST(AngularEngine, ParticleRestingOnAFaceOnAWallStaysAtRestFor1e5Steps) {
    // A level-2 particle dropped on a wall, settled by local damping, then 1e5 steps without damping:
    // the contact point is the face patch's centre, so no torque spike rocks it.
    PolyEllipsoidEngine e;
    const int mat = e.addMaterial(material());
    const AngularPolyEllipsoid s(kAxes, 2);
    const MassProperties mp = massProperties(s);
    const Real density = 1000, m = density * mp.volume;
    const Vector3r I = density * mp.principalInertia;
    const int p = e.addAngularPolyEllipsoid(0, s, mat, m);
    const int w = e.addWall(1, 2, 1, mat);
    e.setState(w, BodyState());
    BodyState st = stateAt(mp, Vector3r(0, 0, 1.2),
                           Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Vector3r(1, -2, 0.5).normalized())));
    const Vector3r g(0, 0, -9.81);
    const Real dt = 0.2 * std::sqrt(m / (material().young * std::cbrt(mp.volume * 3 / (4 * M_PI))));
    Vector3r L = Vector3r::Zero(); // angular momentum, global
    Vector3r x0 = Vector3r::Zero();
    Eigen::Quaterniond q0;
    const long settle = 60000, rest = 100000;
    Real drift = 0, turn = 0; // the largest over the rest [length], [rad]
    for (long k = 0; k < settle + rest; ++k) {
        e.setState(p, st);
        e.step(dt);
        const Real damping = k < settle ? 0.4 : 0;
        // NewtonIntegrator: f += m g, local damping per component, leapfrog.
        Vector3r f = e.force(p) + m * g, t = e.torque(p);
        for (int i = 0; i < 3; ++i) {
            f[i] *= 1 - damping * (f[i] * st.vel[i] > 0 ? 1 : -1);
            t[i] *= 1 - damping * (t[i] * st.angVel[i] > 0 ? 1 : -1);
        }
        st.vel += dt * f / m;
        st.pos += dt * st.vel;
        L += dt * t;
        const Matrix3r R = st.ori.toRotationMatrix();
        st.angVel = R * (R.transpose() * L).cwiseQuotient(I);
        const Real a = st.angVel.norm() * dt;
        if (a > 0)
            st.ori = (Eigen::Quaterniond(Eigen::AngleAxisd(a, st.angVel.normalized())) * st.ori).normalized();
        if (k >= settle) {
            drift = std::max(drift, (st.pos - x0).head<2>().norm());
            turn = std::max(turn, q0.angularDistance(st.ori));
        }
        if (k + 1 == settle) {
            ASSERT_EQ(e.counters().contacts, 1);
            ASSERT_LT(st.vel.norm(), 1e-6);
            x0 = st.pos;
            q0 = st.ori;
            st.vel.setZero();
            st.angVel.setZero();
            L.setZero();
        }
    }
    EXPECT_EQ(e.counters().nonConverged, 0);
    EXPECT_EQ(e.counters().contacts, 1);
    // Bounded, not drifting: what is left at settling rocks it by ~3e-8 of its size (1) and ~1e-7 rad
    // and no further, against an elastic depth of ~2e-3 under its weight; a point jumping between the
    // face's corners would walk it away.
    EXPECT_LT(drift, 1e-7);
    EXPECT_LT(turn, 3e-7);
    EXPECT_LT(std::abs(st.pos[2] - x0[2]), 1e-6);
}
