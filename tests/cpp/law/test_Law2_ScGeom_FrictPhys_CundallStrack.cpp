#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "law/SphereContact.hpp"
#include "support/RandomShapes.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace pe;
using pe::test::sphereSphereGeom;

namespace {

const Vector3r zero = Vector3r::Zero();

FrictPhys makePhys(Real r1, Real r2, Real phi = 0.5, bool swapMaterials = false) {
    const FrictMat a{1e7, 0.3, phi}, b{2e7, 0.2, phi};
    return swapMaterials ? Ip2_FrictMat_FrictMat_FrictPhys::go(b, a, r1, r2)
                         : Ip2_FrictMat_FrictMat_FrictPhys::go(a, b, r1, r2);
}

double rel(const Vector3r& a, const Vector3r& b) {
    return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// A sphere pair driven kinematically: each step the law sees the state, then the bodies move with the
// given velocities (positions by exact rigid motion where asked).
struct Pair {
    Vector3r x1, x2;
    Real r1, r2;
    BodyVelocity b1, b2;
    FrictPhys phys;
    bool inContact = false;
    Law2_ScGeom_FrictPhys_CundallStrack law{};
    ContactKinematics kin = ContactKinematics::SphereRadii;
    ContactForces out{};
    ScGeom geom{};
    bool step(Real dt) {
        geom = sphereSphereGeom(x1, r1, x2, r2);
        const bool isNew = !inContact;
        inContact = law.go(geom, phys, b1, b2, zero, dt, isNew, kin, out);
        return inContact;
    }
    void translate(Real dt) {
        x1 += dt * b1.vel;
        x2 += dt * b2.vel;
    }
};

} // namespace

TEST(Law2_ScGeom_FrictPhys_CundallStrack, NormalForceIsKnTimesDepthAlongNormal) {
    Pair p{Vector3r(0, 0, 0), Vector3r(0.3, 0.4, 0) * (0.199 / 0.5), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
    ASSERT_TRUE(p.step(1e-6));
    const Vector3r n = Vector3r(0.6, 0.8, 0);
    EXPECT_NEAR(p.geom.penetrationDepth, 1e-3, 1e-15);
    EXPECT_LT(rel(p.out.force2, p.phys.kn * 1e-3 * n), 1e-12);
    EXPECT_LT(rel(p.phys.normalForce, p.phys.kn * 1e-3 * n), 1e-12);
    EXPECT_EQ(p.phys.shearForce, zero);
    EXPECT_LT(p.out.torque1.norm(), 1e-12 * p.out.force2.norm());
    EXPECT_LT(p.out.torque2.norm(), 1e-12 * p.out.force2.norm());
    EXPECT_EQ(p.phys.normal, p.geom.normal);
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, CoulombLimitCapsShearAndOpposesSliding) {
    Pair p{Vector3r(0, 0, 0), Vector3r(0, 0, 0.199), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1, 0.3)};
    p.b2.vel = Vector3r(1.0, -0.5, 0); // slides over body 1
    for (int i = 0; i < 200; ++i) {
        ASSERT_TRUE(p.step(1e-5));
        p.translate(1e-5);
        p.x2.z() = std::sqrt(std::pow(0.199, 2) - p.x2.head<2>().squaredNorm()); // keep the depth
    }
    const Real fn = p.phys.normalForce.norm(), fs = p.phys.shearForce.norm();
    EXPECT_NEAR(fs, std::tan(0.3) * fn, 1e-12 * fn);
    const Vector3r t = (p.b2.vel - p.b2.vel.dot(p.geom.normal) * p.geom.normal).normalized();
    EXPECT_LT(rel(p.phys.shearForce / fs, -t), 1e-6); // on body 2, against its sliding
    EXPECT_LT(std::abs(p.phys.shearForce.dot(p.geom.normal)), 1e-6 * fs);
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, ElasticShearIsKsTimesDisplacementAndReversible) {
    for (ContactKinematics kin : {ContactKinematics::SphereRadii, ContactKinematics::BranchVectors}) {
        Pair p{Vector3r(0, 0, 0), Vector3r(0, 0, 0.199), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
        p.kin = kin;
        p.b2.vel = Vector3r(0.3, 0.1, 0);
        const Real dt = 1e-6;
        const int N = 100; // displacement 3.2e-5, far below sliding (ks u / (kn depth tan phi) ~ 0.01)
        ASSERT_TRUE(p.step(dt));
        const Real ks = p.phys.ks;
        for (int i = 1; i < N; ++i) {
            p.translate(dt);
            ASSERT_TRUE(p.step(dt));
        }
        // Shear displacement of body 2 relative to body 1 at the contact (sphere kinematics: scaled by
        // alpha = 2r / (2r - depth) to the touching points).
        const Real alpha = kin == ContactKinematics::SphereRadii ? 0.2 / 0.199 : 1.0;
        const Vector3r u = alpha * N * dt * p.b2.vel;
        EXPECT_LT(rel(p.phys.shearForce, -ks * u), 2e-4) << (int)kin; // normal turns by u/d ~ 1.6e-4
        // Closed path: the same displacement back gives no force (elastic, no ratcheting).
        p.b2.vel = -p.b2.vel;
        for (int i = 0; i < N; ++i) {
            p.translate(dt);
            ASSERT_TRUE(p.step(dt));
        }
        p.translate(dt); // undo the last step's move, then one last zero-velocity look
        EXPECT_LT(p.phys.shearForce.norm(), 1e-6 * ks * u.norm()) << (int)kin;
    }
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, RigidRotationOfThePairTurnsTheShearForceWithIt) {
    for (ContactKinematics kin : {ContactKinematics::SphereRadii, ContactKinematics::BranchVectors}) {
        std::mt19937_64 rng(7);
        Pair p{Vector3r(0.1, -0.2, 0.3),
               Vector3r(0.1, -0.2, 0.3) + Vector3r(0.02, 0.19, -0.05).normalized() * 0.2485,
               0.1,
               0.15,
               {},
               {},
               makePhys(0.1, 0.15)};
        p.kin = kin;
        // Build up a shear force: body 2 slides a little, then stops.
        p.b2.vel = Vector3r(0.05, 0, 0.07);
        for (int i = 0; i < 50; ++i) {
            ASSERT_TRUE(p.step(1e-5));
            p.translate(1e-5);
        }
        p.b2.vel = zero;
        ASSERT_TRUE(p.step(1e-5));
        const Vector3r f0 = p.phys.shearForce, n0 = p.geom.normal;
        ASSERT_GT(f0.norm(), 0);
        // Now the pair turns rigidly about its midpoint: omega with normal and tangential parts.
        const Vector3r omega = Vector3r(3.0, -2.0, 5.0);
        const Vector3r c = 0.5 * (p.x1 + p.x2);
        const Real dt = 1e-5;
        const int N = 10000; // 0.62 rad in total
        for (int i = 0; i < N; ++i) {
            const Eigen::AngleAxisd R(omega.norm() * dt, omega.normalized());
            p.x1 = c + R * (p.x1 - c);
            p.x2 = c + R * (p.x2 - c);
            p.b1 = {omega.cross(p.x1 - c), omega}; // rigid velocity field at the positions the law sees
            p.b2 = {omega.cross(p.x2 - c), omega};
            ASSERT_TRUE(p.step(dt));
            EXPECT_LT(p.phys.shearInc.norm(), 1e-15) << "a rigid motion makes no shear";
        }
        const Eigen::AngleAxisd Rtot(omega.norm() * dt * N, omega.normalized());
        EXPECT_LT(rel(p.geom.normal, Rtot * n0), 1e-12);
        // First-order rotations: the magnitude drifts by about N (omega dt)^2 / 2 = 1.9e-5.
        EXPECT_NEAR(p.phys.shearForce.norm(), f0.norm(), 5e-5 * f0.norm());
        EXPECT_LT(rel(p.phys.shearForce, Rtot * f0), 1e-4);
        EXPECT_LT(std::abs(p.phys.shearForce.dot(p.geom.normal)), 1e-4 * f0.norm());
    }
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, TorqueIsBranchCrossForce) {
    Pair p{Vector3r(0, 0, 0), Vector3r(0.05, 0.19, 0.02), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
    p.b2.vel = Vector3r(0.4, 0, -0.3);
    p.b2.angVel = Vector3r(5, 1, -2);
    for (bool spherical : {true, false}) {
        p.law.sphericalBodies = spherical;
        p.inContact = false;
        for (int i = 0; i < 30; ++i)
            ASSERT_TRUE(p.step(1e-5));
        const Vector3r f1 = -p.out.force2;
        ASSERT_GT(p.phys.shearForce.norm(), 0);
        EXPECT_LT(rel(p.out.torque1, p.geom.branch1.cross(f1)), 1e-12) << spherical;
        EXPECT_LT(rel(p.out.torque2, p.geom.branch2.cross(p.out.force2)), 1e-12) << spherical;
        // Angular momentum balance about any point: the pair's total moment vanishes.
        const Vector3r total = p.out.torque1 + p.out.torque2 + p.x1.cross(f1) + p.x2.cross(p.out.force2);
        EXPECT_LT(total.norm(), 1e-12 * p.out.force2.norm());
    }
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, LostContactIsErasedUnlessNeverErase) {
    Pair p{Vector3r(0, 0, 0), Vector3r(0, 0, 0.1999), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
    p.b2.vel = Vector3r(0.2, 0, 0);
    ASSERT_TRUE(p.step(1e-5));
    p.x2.z() = 0.2001;
    ContactForces before = p.out;
    EXPECT_FALSE(p.step(1e-5));
    EXPECT_EQ(p.out.force2, before.force2); // untouched
    p.law.neverErase = true;
    p.inContact = true;
    EXPECT_TRUE(p.step(1e-5));
    EXPECT_EQ(p.out.force2, zero);
    EXPECT_EQ(p.phys.normalForce, zero);
    EXPECT_EQ(p.phys.shearForce, zero);
    // A new contact starts from zero shear, whatever the state held.
    p.phys.shearForce = Vector3r(1, 2, 3);
    p.x2.z() = 0.1999;
    p.inContact = false;
    ASSERT_TRUE(p.step(1e-5));
    EXPECT_LT(rel(p.phys.shearForce, -p.phys.ks * p.phys.shearInc), 1e-15);
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, SphereKinematicsAvoidRatchetingBranchVectorsDoNot) {
    // McNamara's cycle (YADE's comment in ScGeom::getIncidentVel): body 1 fixed; body 2 approaches,
    // rotates, backs off, rotates back. Positions and orientations return; the shear force should too.
    for (ContactKinematics kin : {ContactKinematics::SphereRadii, ContactKinematics::BranchVectors}) {
        Pair p{Vector3r(0, 0, 0), Vector3r(0, 0, 0.1995), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
        p.kin = kin;
        const Real dt = 1e-6;
        auto phase = [&](const Vector3r& v, const Vector3r& w, int n) {
            p.b2 = {v, w};
            for (int i = 0; i < n; ++i) {
                ASSERT_TRUE(p.step(dt));
                p.translate(dt);
            }
        };
        phase(Vector3r(0, 0, -1), zero, 100);  // in by 1e-4
        phase(zero, Vector3r(0, 10, 0), 100);  // turn 1e-3 rad
        phase(Vector3r(0, 0, 1), zero, 100);   // out
        phase(zero, Vector3r(0, -10, 0), 100); // turn back
        p.b2 = {};
        ASSERT_TRUE(p.step(dt));
        const Real scale = p.phys.ks * 0.1 * 1e-3; // shear force of the rotation phase
        if (kin == ContactKinematics::SphereRadii)
            EXPECT_LT(p.phys.shearForce.norm(), 1e-9 * scale);
        else
            EXPECT_GT(p.phys.shearForce.norm(), 1e-4 * scale); // ratchets by ~ depth change / r
    }
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, PeriodicShiftVelocityEntersLikeAVelocityOfBody2) {
    const ScGeom g = sphereSphereGeom(Vector3r(0, 0, 0), 0.1, Vector3r(0.01, 0.02, 0.195), 0.12);
    const BodyVelocity b1{Vector3r(0.1, 0.2, 0.3), Vector3r(1, 2, 3)};
    const BodyVelocity b2{Vector3r(-0.3, 0.1, 0.2), Vector3r(-2, 1, 4)};
    const Vector3r s(0.5, -0.7, 0.2);
    for (ContactKinematics kin : {ContactKinematics::SphereRadii, ContactKinematics::BranchVectors}) {
        const BodyVelocity b2s{b2.vel + s, b2.angVel};
        EXPECT_LT(rel(incidentVelocity(g, 0.1, 0.12, b1, b2, s, kin),
                      incidentVelocity(g, 0.1, 0.12, b1, b2s, zero, kin)),
                  1e-15);
    }
    // YADE's sphere form: alpha (v2 - v1 + shiftVel) - (r2 w2 + r1 w1) x n.
    const Real alpha = 0.22 / (0.22 - g.penetrationDepth);
    const Vector3r expected =
        alpha * (b2.vel - b1.vel + s) - (0.12 * b2.angVel + 0.1 * b1.angVel).cross(g.normal);
    EXPECT_LT(rel(incidentVelocity(g, 0.1, 0.12, b1, b2, s, ContactKinematics::SphereRadii), expected),
              1e-15);
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, InvariantUnderRotationOfTheSceneAndSwapOfTheBodies) {
    std::mt19937_64 rng(3);
    const Eigen::Quaterniond Q = pe::test::randomRotation(rng);
    Pair a{Vector3r(0, 0, 0), Vector3r(0.03, 0.2, 0.05), 0.1, 0.12, {}, {}, makePhys(0.1, 0.12, 0.25)};
    a.b1 = {Vector3r(0.1, 0, 0), Vector3r(0, 20, 5)};
    a.b2 = {Vector3r(-0.2, -0.6, 0.3), Vector3r(-10, 3, 30)};
    Pair b = a; // rotated copy
    b.x1 = Q * a.x1, b.x2 = Q * a.x2;
    b.b1 = {Q * a.b1.vel, Q * a.b1.angVel}, b.b2 = {Q * a.b2.vel, Q * a.b2.angVel};
    Pair c{a.x2, a.x1, a.r2, a.r1, a.b2, a.b1, makePhys(0.12, 0.1, 0.25, true)}; // swapped copy
    int slipping = 0;
    for (int i = 0; i < 400; ++i) {
        const bool ia = a.step(1e-5), ib = b.step(1e-5), ic = c.step(1e-5);
        ASSERT_EQ(ia, ib);
        ASSERT_EQ(ia, ic);
        if (!ia) break;
        const Real F = a.out.force2.norm() + a.out.torque1.norm() / 0.1;
        EXPECT_LT((b.out.force2 - Q * a.out.force2).norm(), 1e-12 * F);
        EXPECT_LT((b.out.torque1 - Q * a.out.torque1).norm(), 1e-12 * F * 0.1);
        EXPECT_LT((b.out.torque2 - Q * a.out.torque2).norm(), 1e-12 * F * 0.1);
        EXPECT_LT((c.out.force2 + a.out.force2).norm(), 1e-12 * F);
        EXPECT_LT((c.out.torque1 - a.out.torque2).norm(), 1e-12 * F * 0.1);
        EXPECT_LT((c.out.torque2 - a.out.torque1).norm(), 1e-12 * F * 0.1);
        if (a.phys.shearForce.norm() >= 0.999999 * a.phys.normalForce.norm() * a.phys.tangensOfFrictionAngle)
            ++slipping;
        for (Pair* p : {&a, &b, &c})
            p->translate(1e-5);
    }
    EXPECT_GT(slipping, 10); // the sequence exercised the Coulomb cap too
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, ViscousDampingNeverAttractsAndDissipates) {
    // Head-on impact of two equal spheres, integrated with YADE's leapfrog; restitution from the
    // separation speed. Linear spring-dashpot: e = exp(-beta pi / sqrt(1 - beta^2)) while the force is
    // allowed to pull; with the no-attraction cut the contact ends earlier and e is a little larger.
    auto restitution = [](Real beta) {
        const Real m = 0.5, r = 0.05, dt = 1e-6;
        Pair p{Vector3r(0, 0, 0), Vector3r(0.1, 0, 0), r, r, {}, {}, makePhys(r, r)};
        setDampingRatios(p.phys, m, m, beta, beta);
        p.b1.vel = Vector3r(0.5, 0, 0);
        p.b2.vel = Vector3r(-0.5, 0, 0);
        bool was = false;
        for (int i = 0; i < 200000; ++i) {
            const Real depth = sphereSphereGeom(p.x1, r, p.x2, r).penetrationDepth;
            if (depth >= 0 || was) {
                const bool on = p.step(dt);
                if (on) {
                    EXPECT_GE(p.out.force2.dot(p.geom.normal), 0) << "attractive at step " << i;
                    p.b1.vel -= dt * p.out.force2 / m;
                    p.b2.vel += dt * p.out.force2 / m;
                }
                if (was && !on) break;
                was = on;
            }
            p.translate(dt);
        }
        return (p.b2.vel - p.b1.vel).x() / 1.0;
    };
    const Real e0 = restitution(0), e1 = restitution(0.1), e3 = restitution(0.3);
    EXPECT_NEAR(e0, 1.0, 1e-3);
    const Real f1 = std::exp(-0.1 * M_PI / std::sqrt(1 - 0.01)),
               f3 = std::exp(-0.3 * M_PI / std::sqrt(1 - 0.09));
    EXPECT_GT(e1, f1);
    EXPECT_LT(e1, f1 + 0.05);
    EXPECT_GT(e3, f3);
    EXPECT_LT(e3, f3 + 0.1);
    EXPECT_LT(e3, e1);
}

TEST(Law2_ScGeom_FrictPhys_CundallStrack, RollingResistanceElasticThenCapped) {
    const Real dt = 1e-6;
    for (const Vector3r& w : {Vector3r(3, 0, 0), Vector3r(0, 0, 4)}) { // pure bending, pure twist
        Pair p{Vector3r(0, 0, 0), Vector3r(0, 0, 0.199), 0.1, 0.1, {}, {}, makePhys(0.1, 0.1)};
        RollingResistance roll = rollingResistance(2.0, 1.0, 0.001, 0.1, 0.1);
        EXPECT_DOUBLE_EQ(roll.maxBendPl, 0.001 * 0.1);
        p.b2.angVel = w;
        ContactForces plain;
        for (int i = 0; i < 10; ++i) {
            const ScGeom g = sphereSphereGeom(p.x1, p.r1, p.x2, p.r2);
            FrictPhys copy = p.phys;
            ASSERT_TRUE(p.law.go(g, copy, p.b1, p.b2, zero, dt, i == 0, p.kin, plain));
            ASSERT_TRUE(p.law.go(g, p.phys, p.b1, p.b2, zero, dt, i == 0, p.kin, p.out, &roll));
        }
        // Elastic: M = -k theta on body 2, theta = (w2 - w1) t split along and across the normal (+z).
        const Vector3r bend(w.x(), w.y(), 0), twist(0, 0, w.z());
        EXPECT_LT((roll.momentBend + 2.0 * bend * 10 * dt).norm(), 1e-12 * (w.norm() * 20 * dt));
        EXPECT_LT((roll.momentTwist + 1.0 * twist * 10 * dt).norm(), 1e-12 * (w.norm() * 20 * dt));
        const Vector3r M = roll.momentBend + roll.momentTwist;
        EXPECT_LT((p.out.torque2 - plain.torque2 - M).norm(), 1e-12 * M.norm());
        EXPECT_LT((p.out.torque1 - plain.torque1 + M).norm(), 1e-12 * M.norm());
        EXPECT_EQ(p.out.force2, plain.force2);
        // Keep turning: the bending moment stops at maxBendPl |Fn| (0.13 N m), the twist goes on.
        for (int i = 0; i < 100000; ++i) {
            const ScGeom g = sphereSphereGeom(p.x1, p.r1, p.x2, p.r2);
            ASSERT_TRUE(p.law.go(g, p.phys, p.b1, p.b2, zero, dt, false, p.kin, p.out, &roll));
        }
        const Real cap = roll.maxBendPl * p.phys.normalForce.norm();
        if (w.x() != 0) {
            EXPECT_NEAR(roll.momentBend.norm(), cap, 1e-12 * cap);
        }
        EXPECT_LT((roll.momentTwist + 1.0 * twist * 100010 * dt).norm(),
                  1e-9 * (1 + roll.momentTwist.norm()));
        EXPECT_GT(1.0 * 4 * 100010 * dt, cap); // the twist did pass the bending cap
    }
}
