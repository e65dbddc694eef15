#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/ReferenceRadii.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <stdexcept>

using namespace pe;

namespace {
FrictMat mat(Real E, Real nu, Real phi) {
    return FrictMat{E, nu, phi};
}
} // namespace

TEST(Ip2_FrictMat_FrictMat_FrictPhys, HandValues) {
    // E1 R1 = 2e7 * 0.05 = 1e6, E2 R2 = 5e7 * 0.03 = 1.5e6: kn = 2 * 1e6 * 1.5e6 / 2.5e6 = 1.2e6;
    // ks: 3e5 and 3e5 -> 3e5; friction min(0.35, 0.5).
    const FrictPhys p =
        Ip2_FrictMat_FrictMat_FrictPhys::go(mat(2e7, 0.3, 0.35), mat(5e7, 0.2, 0.5), 0.05, 0.03);
    EXPECT_NEAR(p.kn, 1.2e6, 1e-9);
    EXPECT_NEAR(p.ks, 3e5, 1e-9);
    EXPECT_DOUBLE_EQ(p.tangensOfFrictionAngle, std::tan(0.35));
    EXPECT_EQ(p.radius1, 0.05);
    EXPECT_EQ(p.radius2, 0.03);
    EXPECT_EQ(p.normalForce, Vector3r::Zero());
    EXPECT_EQ(p.shearForce, Vector3r::Zero());
    EXPECT_EQ(p.cn, 0);
    EXPECT_EQ(p.cs, 0);
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, EqualSpheresGiveHalfOfER) {
    // Two equal springs E R in series: kn = E R, ks = nu E R (YADE's doc: k = E1 D1 E2 D2 / (E1 D1 + E2 D2)).
    const FrictPhys p =
        Ip2_FrictMat_FrictMat_FrictPhys::go(mat(1e8, 0.25, 0.4), mat(1e8, 0.25, 0.6), 0.2, 0.2);
    EXPECT_DOUBLE_EQ(p.kn, 1e8 * 0.2);
    EXPECT_DOUBLE_EQ(p.ks, 0.25 * 1e8 * 0.2);
    EXPECT_DOUBLE_EQ(p.tangensOfFrictionAngle, std::tan(0.4));
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, SymmetricInTheTwoBodies) {
    const FrictMat a = mat(3e7, 0.3, 0.2), b = mat(7e9, 0.15, 0.45);
    const FrictPhys p = Ip2_FrictMat_FrictMat_FrictPhys::go(a, b, 0.013, 0.4);
    const FrictPhys q = Ip2_FrictMat_FrictMat_FrictPhys::go(b, a, 0.4, 0.013);
    EXPECT_DOUBLE_EQ(p.kn, q.kn);
    EXPECT_DOUBLE_EQ(p.ks, q.ks);
    EXPECT_EQ(p.tangensOfFrictionAngle, q.tangensOfFrictionAngle);
    // Harmonic mean lies between the two spring stiffnesses' halves and the smaller one.
    const Real k1 = 3e7 * 0.013; // the softer spring; the other is 7e9 * 0.4
    EXPECT_GT(p.kn, k1);
    EXPECT_LT(p.kn, 2 * k1);
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, ZeroRadiusBorrowsTheOther) {
    // YADE: Ra = refR1 > 0 ? refR1 : refR2 (and the other way round).
    const FrictPhys p = Ip2_FrictMat_FrictMat_FrictPhys::go(mat(2e7, 0.3, 0.3), mat(4e7, 0.3, 0.3), 0, 0.1);
    const FrictPhys q = Ip2_FrictMat_FrictMat_FrictPhys::go(mat(2e7, 0.3, 0.3), mat(4e7, 0.3, 0.3), 0.1, 0.1);
    EXPECT_EQ(p.kn, q.kn);
    EXPECT_EQ(p.ks, q.ks);
    EXPECT_EQ(p.radius1, 0); // the contact keeps what it was given
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, ZeroPoissonGivesZeroShearStiffnessNotNaN) {
    const FrictPhys p = Ip2_FrictMat_FrictMat_FrictPhys::go(mat(2e7, 0, 0.3), mat(4e7, 0, 0.3), 0.1, 0.1);
    EXPECT_EQ(p.ks, 0);
    const FrictPhys q = Ip2_FrictMat_FrictMat_FrictPhys::go(mat(2e7, 0, 0.3), mat(4e7, 0.3, 0.3), 0.1, 0.1);
    EXPECT_EQ(q.ks, 0);
    EXPECT_GT(q.kn, 0);
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, YadeReferenceRadiiForWallFacetBox) {
    // kn of a sphere of radius r against a wall of the same material is E r (YADE: refR1 = refR2 = r),
    // against a facet 4/3 E r (refR1 = 2 r), and with hertzian walls nearly 2 E r.
    const FrictMat m = mat(1e7, 0.3, 0.4);
    const Real r = 0.15;
    ReferenceRadii w = refRadiiWallSphere(r), f = refRadiiFacetSphere(r), b = refRadiiBoxSphere(r);
    EXPECT_DOUBLE_EQ(Ip2_FrictMat_FrictMat_FrictPhys::go(m, m, w.radius1, w.radius2).kn, 1.5e6);
    EXPECT_DOUBLE_EQ(Ip2_FrictMat_FrictMat_FrictPhys::go(m, m, f.radius1, f.radius2).kn, 2e6);
    EXPECT_DOUBLE_EQ(Ip2_FrictMat_FrictMat_FrictPhys::go(m, m, b.radius1, b.radius2).kn, 1.5e6);
    w = refRadiiWallSphere(r, true);
    // The installed YADE prints kn = 2999999.97 for this hertzian wall.
    EXPECT_NEAR(Ip2_FrictMat_FrictMat_FrictPhys::go(m, m, w.radius1, w.radius2).kn, 2999999.97, 1e-6);
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, CheckFrictMatNamesTheBadValue) {
    EXPECT_NO_THROW(checkFrictMat(mat(1e7, 0.3, 0.5), "m"));
    EXPECT_NO_THROW(checkFrictMat(mat(1e7, 0, 0), "m"));
    try {
        checkFrictMat(mat(-1, 0.3, 0.5), "mat1");
        FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("mat1.young = -1"), std::string::npos) << e.what();
    }
    EXPECT_THROW(checkFrictMat(mat(1e7, -0.1, 0.5), "m"), std::invalid_argument);
    EXPECT_THROW(checkFrictMat(mat(1e7, NAN, 0.5), "m"), std::invalid_argument);
    EXPECT_THROW(checkFrictMat(mat(1e7, 0.3, 2.0), "m"), std::invalid_argument);
    EXPECT_THROW(checkFrictMat(mat(INFINITY, 0.3, 0.5), "m"), std::invalid_argument);
}

TEST(Ip2_FrictMat_FrictMat_FrictPhys, DampingRatios) {
    FrictPhys p = Ip2_FrictMat_FrictMat_FrictPhys::go(mat(1e7, 0.3, 0.4), mat(1e7, 0.3, 0.4), 0.1, 0.1);
    setDampingRatios(p, 2.0, 3.0, 0.1, 0.05);
    const Real m = 2.0 * 3.0 / 5.0;
    EXPECT_DOUBLE_EQ(p.cn, 2 * 0.1 * std::sqrt(p.kn * m));
    EXPECT_DOUBLE_EQ(p.cs, 2 * 0.05 * std::sqrt(p.ks * m));
    setDampingRatios(p, 0, 3.0, 1, 1); // fixed body 1: the other mass
    EXPECT_DOUBLE_EQ(p.cn, 2 * std::sqrt(p.kn * 3.0));
    setDampingRatios(p, 2.0, INFINITY, 1, 0);
    EXPECT_DOUBLE_EQ(p.cn, 2 * std::sqrt(p.kn * 2.0));
    EXPECT_EQ(p.cs, 0);
    EXPECT_THROW(setDampingRatios(p, 0, 0, 0.1, 0.1), std::invalid_argument);
    EXPECT_THROW(setDampingRatios(p, 1, 1, -0.1, 0.1), std::invalid_argument);
    EXPECT_THROW(setDampingRatios(p, 1, 1, 0.1, NAN), std::invalid_argument);
}
