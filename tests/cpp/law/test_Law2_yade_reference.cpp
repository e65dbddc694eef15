// Law2 and Ip2 against trajectories computed by YADE 2023.02a itself (data/gen_yade_reference.py):
// sphere-sphere, wall-sphere and facet-sphere oblique impacts with spin, normal rotation, twist, slip,
// stick and contact loss, with YADE's default functors, and the sphere-sphere impact under
// Hertz-Mindlin without and with damping and with rolling/twisting moments.
//  Replay: each step the law gets YADE's own body states; forces, torques, shear force and the
//          create / lose decisions must match YADE's to rounding.
//  Trajectory: the pair is integrated here from YADE's initial state with NewtonIntegrator's leapfrog
//          for spheres; the whole trajectory must match YADE's.
#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"
#include "law/ReferenceRadii.hpp"
#include "law/SphereContact.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <iostream>
#include <limits>

namespace {
struct YadeStep {
    int iter, real, isNew, lost;
    double pre[6][3]; // pos1, vel1, angVel1, pos2, vel2, angVel2 as InteractionLoop saw them
    double pen;
    double normal[3], contactPoint[3], shearInc[3];
    double refR1, refR2, kn, ks, tanPhi;
    double normalForce[3], shearForce[3];
    double forces[4][3]; // force1, torque1, force2, torque2
};
#include "law/data/yade_reference.inc"
} // namespace

using namespace pe;

namespace {

enum class Kind { SphereSphere, WallSphere, FacetSphere };
enum class LawKind { CundallStrack, Mindlin, MindlinDamped, MindlinMoment };

struct Case {
    const char* name;
    Kind kind;
    LawKind law;
    const YadeStep* steps;
    size_t n;
    double dt, radius1, radius2;
    FrictMat mat1, mat2;
    double mass1, mass2;
    Vector3r inertia1, inertia2;
    bool fixed1;
};

#define PE_CASE(ns, kind, law)                                                                               \
    Case {                                                                                                   \
#ns, kind, law, ns::steps, sizeof(ns::steps) / sizeof(YadeStep), ns::dt, ns::radius1, ns::radius2,   \
            FrictMat{ns::young1, ns::poisson1, ns::frictionAngle1 },                                         \
                     FrictMat{ns::young2, ns::poisson2, ns::frictionAngle2 }, ns::mass1, ns::mass2,          \
                              Vector3r(ns::inertia1[0], ns::inertia1[1], ns::inertia1[2]),                   \
                              Vector3r(ns::inertia2[0], ns::inertia2[1], ns::inertia2[2]), ns::fixed1        \
    }

const Case cases[] = {PE_CASE(sphereSphere, Kind::SphereSphere, LawKind::CundallStrack),
                      PE_CASE(wallSphere, Kind::WallSphere, LawKind::CundallStrack),
                      PE_CASE(facetSphere, Kind::FacetSphere, LawKind::CundallStrack),
                      PE_CASE(mindlinSphereSphere, Kind::SphereSphere, LawKind::Mindlin),
                      PE_CASE(mindlinDampedSphereSphere, Kind::SphereSphere, LawKind::MindlinDamped),
                      PE_CASE(mindlinMomentSphereSphere, Kind::SphereSphere, LawKind::MindlinMoment)};

Vector3r v(const double* a) {
    return Vector3r(a[0], a[1], a[2]);
}

ReferenceRadii radii(const Case& c) {
    switch (c.kind) {
    case Kind::SphereSphere:
        return refRadiiSphereSphere(c.radius1, c.radius2);
    case Kind::WallSphere:
        return refRadiiWallSphere(c.radius2);
    default:
        return refRadiiFacetSphere(c.radius2);
    }
}

// The contact geometry YADE's Ig2 functor of the case computes, and whether it would make a new contact.
ScGeom geometry(const Case& c, const Vector3r& x1, const Vector3r& x2, bool& creates) {
    ScGeom g;
    switch (c.kind) {
    case Kind::SphereSphere:
        g = test::sphereSphereGeom(x1, c.radius1, x2, c.radius2);
        break;
    case Kind::WallSphere:
        g = test::wallSphereGeom(x1, 2, x2, c.radius2);
        break;
    default:
        g = test::facetFaceSphereGeom(x1, x1, Vector3r::UnitZ(), x2, c.radius2);
        break;
    }
    creates = c.kind == Kind::FacetSphere ? g.penetrationDepth > 0 : g.penetrationDepth >= 0;
    return g;
}

ContactKinematics kinematics(const Case& c) {
    // Ig2_Sphere_Sphere_ScGeom.avoidGranularRatcheting and Ig2_Wall_Sphere_ScGeom.noRatch are true;
    // Ig2_Facet_Sphere_ScGeom always passes false.
    return c.kind == Kind::FacetSphere ? ContactKinematics::BranchVectors : ContactKinematics::SphereRadii;
}

// One contact, YADE's way: create when the Ig2 would, run the law, erase when it says so.
struct Contact {
    const Case& c;
    Law2_ScGeom_FrictPhys_CundallStrack law{};
    Law2_ScGeom_MindlinPhys_Mindlin mindlin{};
    FrictPhys phys{};
    MindlinPhys mphys{};
    RollingResistance rolling{};
    int rollingCapped = 0; // steps with the bending moment at its plastic limit
    bool real = false;
    bool isNew = false, lost = false;
    ScGeom geom{};
    ContactForces out{};
    // What the reference records of the phys, whichever law.
    Real kn() const { return c.law == LawKind::CundallStrack ? phys.kn : mphys.kn; }
    Real ks() const { return c.law == LawKind::CundallStrack ? phys.ks : mphys.ks; }
    Real tanPhi() const {
        return c.law == LawKind::CundallStrack ? phys.tangensOfFrictionAngle : mphys.tangensOfFrictionAngle;
    }
    const Vector3r& normalForce() const {
        return c.law == LawKind::CundallStrack ? phys.normalForce : mphys.normalForce;
    }
    const Vector3r& shearForce() const {
        return c.law == LawKind::CundallStrack ? phys.shearForce : mphys.shearForce;
    }
    Real radius1() const { return c.law == LawKind::CundallStrack ? phys.radius1 : mphys.radius1; }
    Real radius2() const { return c.law == LawKind::CundallStrack ? phys.radius2 : mphys.radius2; }

    void step(const Vector3r& x1, const BodyVelocity& b1, const Vector3r& x2, const BodyVelocity& b2) {
        bool creates;
        geom = geometry(c, x1, x2, creates);
        isNew = !real && creates;
        lost = false;
        out = ContactForces{};
        if (!real && !isNew) return;
        const ReferenceRadii r = radii(c);
        if (c.law == LawKind::CundallStrack) {
            if (isNew) phys = Ip2_FrictMat_FrictMat_FrictPhys::go(c.mat1, c.mat2, r.radius1, r.radius2);
            real = law.go(geom, phys, b1, b2, Vector3r::Zero(), c.dt, isNew, kinematics(c), out);
        } else {
            if (isNew) {
                mphys = Ip2_FrictMat_FrictMat_MindlinPhys::go(c.mat1, c.mat2, r.radius1, r.radius2);
                // The generator's Ip2_FrictMat_FrictMat_MindlinPhys(betan=0.3, betas=0.2).
                if (c.law == LawKind::MindlinDamped) setMindlinDamping(mphys, c.mass1, c.mass2, 0.3, 0.2);
                // Ip2_FrictMat_FrictMat_MindlinPhys(krot=10, ktwist=5, eta=0.1), includeMoment.
                if (c.law == LawKind::MindlinMoment)
                    rolling = rollingResistance(10, 5, 0.1, r.radius1, r.radius2);
            }
            const bool moments = c.law == LawKind::MindlinMoment;
            real = mindlin.go(geom, mphys, b1, b2, Vector3r::Zero(), c.dt, isNew, kinematics(c), out,
                              moments ? &rolling : nullptr);
            if (moments && real &&
                rolling.momentBend.norm() >= (1 - 1e-12) * rolling.maxBendPl * mphys.normalForce.norm())
                ++rollingCapped;
        }
        lost = !real;
        if (lost) out = ContactForces{};
    }
};

double maxNorm(const Case& c, int what) {
    double m = 0;
    for (size_t k = 0; k < c.n; ++k)
        m = std::max(m, v(c.steps[k].pre[what]).norm());
    return m;
}

} // namespace

TEST(Law2_YadeReference, ReplayMatchesYadeStepByStep) {
    for (const Case& c : cases) {
        double fScale = 0;
        for (size_t k = 0; k < c.n; ++k)
            fScale = std::max(fScale, v(c.steps[k].normalForce).norm());
        ASSERT_GT(fScale, 0) << c.name;
        const double tScale = fScale * std::max(c.radius1, c.radius2);
        Contact ct{c};
        double errF = 0, errT = 0, errShear = 0, errInc = 0;
        int realSteps = 0, slipSteps = 0, stickSteps = 0;
        for (size_t k = 0; k < c.n; ++k) {
            const YadeStep& s = c.steps[k];
            ct.step(v(s.pre[0]), {v(s.pre[1]), v(s.pre[2])}, v(s.pre[3]), {v(s.pre[4]), v(s.pre[5])});
            ASSERT_EQ(ct.real, bool(s.real)) << c.name << " step " << s.iter;
            ASSERT_EQ(ct.isNew, bool(s.isNew)) << c.name << " step " << s.iter;
            ASSERT_EQ(ct.lost, bool(s.lost)) << c.name << " step " << s.iter;
            if (!s.real) continue;
            ++realSteps;
            EXPECT_EQ(ct.radius1(), s.refR1) << c.name;
            EXPECT_EQ(ct.radius2(), s.refR2) << c.name;
            // Hertz stiffnesses go with sqrt(depth); depth = r1 + r2 - |x2 - x1| carries the rounding of
            // |x2 - x1| (YADE's Eigen may sum the squares in another order): a few ulps of the distance,
            // relative error 1/2 of that over depth in sqrt(depth).
            const double dDepth = 4 * std::numeric_limits<double>::epsilon() * (c.radius1 + c.radius2);
            const double relK = 1e-14 + 0.5 * dDepth / std::max(s.pen, 1e-300);
            EXPECT_NEAR(ct.kn(), s.kn, relK * s.kn) << c.name << " step " << s.iter;
            EXPECT_NEAR(ct.ks(), s.ks, relK * s.ks) << c.name << " step " << s.iter;
            EXPECT_DOUBLE_EQ(ct.tanPhi(), s.tanPhi) << c.name;
            EXPECT_NEAR(ct.geom.penetrationDepth, s.pen, 1e-15) << c.name << " step " << s.iter;
            EXPECT_LT((ct.geom.normal - v(s.normal)).norm(), 1e-15) << c.name << " step " << s.iter;
            EXPECT_LT((ct.geom.contactPoint - v(s.contactPoint)).norm(), 1e-15)
                << c.name << " step " << s.iter;
            if (c.law == LawKind::CundallStrack) // YADE's Mindlin law does not use the Ig2's shearInc
                errInc = std::max(errInc, (ct.phys.shearInc - v(s.shearInc)).norm() / (fScale / s.ks));
            errShear = std::max(errShear, (ct.shearForce() - v(s.shearForce)).norm() / fScale);
            errF = std::max({errF, (ct.normalForce() - v(s.normalForce)).norm() / fScale,
                             (-ct.out.force2 - v(s.forces[0])).norm() / fScale,
                             (ct.out.force2 - v(s.forces[2])).norm() / fScale});
            errT = std::max({errT, (ct.out.torque1 - v(s.forces[1])).norm() / tScale,
                             (ct.out.torque2 - v(s.forces[3])).norm() / tScale});
            const double cap = s.tanPhi * v(s.normalForce).norm(), fs = v(s.shearForce).norm();
            (fs >= cap * (1 - 1e-12) ? slipSteps : stickSteps)++;
        }
        std::cout << c.name << ": " << realSteps << " contact steps (" << slipSteps
                  << " sliding), max error / scale:"
                  << " force " << errF << " torque " << errT << " shear " << errShear << " shearInc "
                  << errInc << "\n";
        EXPECT_GT(realSteps, 100) << c.name;
        if (c.law == LawKind::MindlinMoment) {
            EXPECT_GT(ct.rollingCapped, 5) << "the rolling limit was not exercised";
            EXPECT_LT(ct.rollingCapped, realSteps - 5) << "the elastic rolling was not exercised";
        }
        EXPECT_GT(slipSteps, 5) << c.name << ": the Coulomb cap was not exercised";
        EXPECT_GT(stickSteps, 5) << c.name << ": the elastic shear was not exercised";
        EXPECT_LT(errF, 1e-13) << c.name;
        EXPECT_LT(errT, 1e-13) << c.name;
        EXPECT_LT(errShear, 1e-13) << c.name;
        EXPECT_LT(errInc, 1e-13) << c.name;
    }
}

TEST(Law2_YadeReference, TrajectoryIntegratedHereMatchesYade) {
    for (const Case& c : cases) {
        const YadeStep& s0 = c.steps[0];
        Vector3r x1 = v(s0.pre[0]), x2 = v(s0.pre[3]);
        BodyVelocity b1{v(s0.pre[1]), v(s0.pre[2])}, b2{v(s0.pre[4]), v(s0.pre[5])};
        const double xs = std::max(c.radius1, c.radius2);
        const double vs = std::max(maxNorm(c, 1), maxNorm(c, 4)), ws = std::max(maxNorm(c, 2), maxNorm(c, 5));
        Contact ct{c};
        double errX = 0, errV = 0, errW = 0;
        int lostAt = -1;
        for (size_t k = 0; k < c.n; ++k) {
            const YadeStep& s = c.steps[k];
            errX = std::max({errX, (x1 - v(s.pre[0])).norm() / xs, (x2 - v(s.pre[3])).norm() / xs});
            errV = std::max({errV, (b1.vel - v(s.pre[1])).norm() / vs, (b2.vel - v(s.pre[4])).norm() / vs});
            errW = std::max(
                {errW, (b1.angVel - v(s.pre[2])).norm() / ws, (b2.angVel - v(s.pre[5])).norm() / ws});
            ct.step(x1, b1, x2, b2);
            EXPECT_EQ(ct.real, bool(s.real)) << c.name << " step " << s.iter;
            if (ct.lost) lostAt = s.iter;
            // NewtonIntegrator, damping 0, no gravity, spheres: v += dt F / m, w += dt T / I, x += dt v.
            if (!c.fixed1) {
                b1.vel += c.dt * (-ct.out.force2 / c.mass1);
                b1.angVel += c.dt * ct.out.torque1.cwiseQuotient(c.inertia1);
                x1 += b1.vel * c.dt;
            }
            b2.vel += c.dt * (ct.out.force2 / c.mass2);
            b2.angVel += c.dt * ct.out.torque2.cwiseQuotient(c.inertia2);
            x2 += b2.vel * c.dt;
        }
        std::cout << c.name << ": contact lost at step " << lostAt << "; max error / scale over " << c.n
                  << " steps: position " << errX << " velocity " << errV << " angular velocity " << errW
                  << "\n";
        EXPECT_GT(lostAt, 0) << c.name;
        EXPECT_LT(errX, 1e-9) << c.name;
        EXPECT_LT(errV, 1e-9) << c.name;
        EXPECT_LT(errW, 1e-9) << c.name;
    }
}
