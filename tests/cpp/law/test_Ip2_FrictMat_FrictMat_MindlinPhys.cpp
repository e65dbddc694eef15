#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"
#include "law/SphereContact.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>

using namespace pe;

TEST(Ip2_FrictMat_FrictMat_MindlinPhys, TextbookHertzMindlinCoefficients) {
    // Hertz: F = 4/3 E* sqrt(R) d^1.5, 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, R = R1 R2/(R1 + R2);
    // Mindlin: ks = 8 G* sqrt(R d), 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2, G = E / (2 (1 + nu)).
    const FrictMat a{7e10, 0.22, 0.4}, b{2e11, 0.3, 0.3};
    const Real r1 = 0.004, r2 = 0.01;
    const MindlinPhys p = Ip2_FrictMat_FrictMat_MindlinPhys::go(a, b, r1, r2);
    const Real Es = 1 / ((1 - 0.22 * 0.22) / 7e10 + (1 - 0.09) / 2e11), R = r1 * r2 / (r1 + r2);
    const Real G1 = 7e10 / 2.44, G2 = 2e11 / 2.6, Gs = 1 / (1.78 / G1 + 1.7 / G2);
    EXPECT_NEAR(p.kno, 4. / 3. * Es * std::sqrt(R), 1e-13 * p.kno);
    EXPECT_NEAR(p.kso, 8 * Gs * std::sqrt(R), 1e-13 * p.kso);
    EXPECT_DOUBLE_EQ(p.tangensOfFrictionAngle, std::tan(0.3));
    const MindlinPhys q = Ip2_FrictMat_FrictMat_MindlinPhys::go(b, a, r2, r1);
    EXPECT_NEAR(q.kno, p.kno, 1e-15 * p.kno);
    EXPECT_NEAR(q.kso, p.kso, 1e-15 * p.kso);
    // A zero radius borrows the other one, on either side.
    EXPECT_EQ(Ip2_FrictMat_FrictMat_MindlinPhys::go(a, b, 0, r2).kno,
              Ip2_FrictMat_FrictMat_MindlinPhys::go(a, b, r2, r2).kno);
    EXPECT_EQ(Ip2_FrictMat_FrictMat_MindlinPhys::go(a, b, r1, 0).kno,
              Ip2_FrictMat_FrictMat_MindlinPhys::go(a, b, r1, r1).kno);
}

TEST(Ip2_FrictMat_FrictMat_MindlinPhys, HertzRadiusOfPrincipalRadii) {
    const Real sphere[2] = {0.3, 0.3}, ell[2] = {0.2, 0.8}, flat[2] = {INFINITY, INFINITY};
    EXPECT_DOUBLE_EQ(hertzRadius(sphere), 0.3);
    EXPECT_DOUBLE_EQ(hertzRadius(ell), 0.4);
    EXPECT_TRUE(std::isinf(hertzRadius(flat)));
}

TEST(Law2_ScGeom_MindlinPhys_Mindlin, HertzNormalForceAndTangentStiffnesses) {
    const FrictMat m{1e9, 0.3, 0.5};
    MindlinPhys p = Ip2_FrictMat_FrictMat_MindlinPhys::go(m, m, 0.01, 0.01);
    const Real d = 2e-5;
    const ScGeom g = test::sphereSphereGeom(Vector3r::Zero(), 0.01, Vector3r(0, 0, 0.02 - d), 0.01);
    Law2_ScGeom_MindlinPhys_Mindlin law;
    ContactForces out;
    ASSERT_TRUE(law.go(g, p, {}, {}, Vector3r::Zero(), 1e-7, true, ContactKinematics::SphereRadii, out));
    EXPECT_NEAR(out.force2.z(), p.kno * std::pow(d, 1.5), 1e-9 * out.force2.norm());
    EXPECT_NEAR(p.kn, 1.5 * p.kno * std::sqrt(d), 1e-9 * p.kn);
    EXPECT_NEAR(p.ks, p.kso * std::sqrt(d), 1e-9 * p.ks);
    // Small tangential motion: the shear force is -ks u (tangent stiffness at constant depth).
    const BodyVelocity b2{Vector3r(1e-3, 0, 0), Vector3r::Zero()};
    Vector3r x2(0, 0, 0.02 - d);
    for (int i = 0; i < 100; ++i) {
        const ScGeom gi = test::sphereSphereGeom(Vector3r::Zero(), 0.01, x2, 0.01);
        ASSERT_TRUE(
            law.go(gi, p, {}, b2, Vector3r::Zero(), 1e-7, false, ContactKinematics::BranchVectors, out));
        x2 += 1e-7 * b2.vel;
    }
    const Real u = 100 * 1e-7 * 1e-3;
    EXPECT_NEAR(p.shearForce.x(), -p.ks * u, 1e-4 * p.ks * u);
    // Contact lost.
    const ScGeom gone = test::sphereSphereGeom(Vector3r::Zero(), 0.01, Vector3r(0, 0, 0.0201), 0.01);
    EXPECT_FALSE(law.go(gone, p, {}, {}, Vector3r::Zero(), 1e-7, false, ContactKinematics::SphereRadii, out));
    law.neverErase = true;
    EXPECT_TRUE(law.go(gone, p, {}, {}, Vector3r::Zero(), 1e-7, false, ContactKinematics::SphereRadii, out));
    EXPECT_EQ(out.force2, Vector3r::Zero());
    EXPECT_EQ(p.kn, 0);
}

TEST(Law2_ScGeom_MindlinPhys_Mindlin, DampingSetsReducedMassAndRefusesBadInput) {
    MindlinPhys p;
    setMindlinDamping(p, 2, 3, 0.3, 0.2);
    EXPECT_DOUBLE_EQ(p.mbar, 1.2);
    EXPECT_EQ(p.betan, 0.3);
    EXPECT_EQ(p.betas, 0.2);
    setMindlinDamping(p, 0, 3, 0.3, 0.2);
    EXPECT_EQ(p.mbar, 3);
    EXPECT_THROW(setMindlinDamping(p, 0, INFINITY, 0.3, 0.2), std::invalid_argument);
    EXPECT_THROW(setMindlinDamping(p, 1, 1, -0.3, 0.2), std::invalid_argument);
}

TEST(Ip2_FrictMat_FrictMat_MindlinPhys, FlatFaceLeavesTheOtherRadius) {
    // A wall or box face has curvature radius +inf: R is the particle's radius, not inf / inf.
    FrictMat m;
    m.young = 1e7;
    m.poisson = 0.3;
    m.frictionAngle = 0.5;
    const Real inf = std::numeric_limits<Real>::infinity(), r = 0.02;
    const MindlinPhys flat = Ip2_FrictMat_FrictMat_MindlinPhys::go(m, m, inf, r);
    const MindlinPhys mirrored = Ip2_FrictMat_FrictMat_MindlinPhys::go(m, m, r, inf);
    const Real Estar = m.young / (2 * (1 - m.poisson * m.poisson));
    EXPECT_NEAR(flat.kno, 4. / 3. * Estar * std::sqrt(r), 1e-12 * flat.kno);
    EXPECT_EQ(flat.kno, mirrored.kno);
    EXPECT_EQ(flat.kso, mirrored.kso);
    EXPECT_TRUE(std::isfinite(flat.kso) && flat.kso > 0);
}
