// The optional contact laws selected in the engine: Hertz-Mindlin (stiffness from the curvature radii
// at the contact) and rolling resistance, their checkpoints, and that the default law is untouched.
#include "engine/PolyEllipsoidEngine.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"
#include "support/Materials.hpp"
#include "support/PebbleLattice.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

using namespace pe;

namespace {

// E* of two equal materials, as Ip2_FrictMat_FrictMat_MindlinPhys forms it.
Real effectiveYoung(const FrictMat& m) {
    return m.young / (2 * (1 - m.poisson * m.poisson));
}

EngineParams mindlin() {
    EngineParams p;
    p.law = ContactLaw::Mindlin;
    p.threads = 1;
    return p;
}

// The shape frame of a poly-ellipsoid slot along the global axes.
void placeAligned(PolyEllipsoidEngine& e, int slot, const Vector3r& centre) {
    const ShapeEntry& s = e.bodies().shapes[e.bodies().shape[slot]];
    BodyState st;
    st.ori = s.mass.principalOrientation; // State.ori is the principal frame
    st.pos = centre + s.mass.centroid;
    e.setState(slot, st);
}
} // namespace

TEST(EngineLaws, MindlinSpherePairIsHertzAndTheLaw2Itself) {
    const FrictMat m = test::pebbleMaterial();
    const Real r = 0.01;
    for (Real depth : {1e-5, 4e-5}) {
        PolyEllipsoidEngine e(mindlin());
        const int mat = e.addMaterial(m);
        const PolyEllipsoid ball(r, r, r, r, r, r);
        const int a = e.addPolyEllipsoid(0, ball, mat, 1e-3), b = e.addPolyEllipsoid(1, ball, mat, 1e-3);
        placeAligned(e, a, Vector3r::Zero());
        placeAligned(e, b, Vector3r(2 * r - depth, 0, 0));
        e.step(1e-6);
        ASSERT_EQ(e.counters().contacts, 1);
        // Hertz: R = r / 2, Fn = 4/3 E* sqrt(R) depth^1.5, kn = dFn/ddepth.
        const Real kno = 4. / 3. * effectiveYoung(m) * std::sqrt(r / 2);
        const Real fn = kno * std::pow(depth, 1.5);
        EXPECT_NEAR(e.force(b).x(), fn, 1e-12 * fn);
        EXPECT_NEAR(e.force(a).x(), -fn, 1e-12 * fn);
        const EngineContact& c = e.contactOf(0);
        EXPECT_NEAR(c.phys.kn, 1.5 * kno * std::sqrt(depth), 1e-12 * c.phys.kn);
        EXPECT_NEAR(e.lawStateOf(0).mindlin.kno, kno, 1e-12 * kno);

        // The same contact through the functors, as YADE chains them: the very same bits.
        ScGeom g;
        ASSERT_TRUE(Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(ball, e.poseOf(a), ball, e.poseOf(b), nullptr,
                                                               Ig2Params(), g));
        MindlinPhys phys = Ip2_FrictMat_FrictMat_MindlinPhys::go(m, m, r, r);
        ContactForces out;
        Law2_ScGeom_MindlinPhys_Mindlin law;
        ASSERT_TRUE(law.go(g, phys, BodyVelocity(), BodyVelocity(), Vector3r::Zero(), 1e-6, true,
                           ContactKinematics::SphereRadii, out));
        EXPECT_EQ(e.force(b), out.force2);
        EXPECT_EQ(e.torque(b), out.torque2);
    }
}

TEST(EngineLaws, MindlinTakesTheCurvatureRadiiAtTheContact) {
    // Ellipsoids (a, a, b, b, c, c) touch at their c poles, where the principal radii are a^2/c and
    // b^2/c: Hertz radius a b / c each; a wall is flat. Off the sphere, nothing is YADE's sphere number.
    const FrictMat m = test::pebbleMaterial();
    const Real A = 0.02, B = 0.015, C = 0.01, depth = 2e-5;
    const PolyEllipsoid egg(A, A, B, B, C, C);
    const Real R = A * B / C;
    const Real kno1 = 4. / 3. * effectiveYoung(m) * std::sqrt(R);     // against the wall
    const Real kno2 = 4. / 3. * effectiveYoung(m) * std::sqrt(R / 2); // two of them
    {
        PolyEllipsoidEngine e(mindlin());
        const int mat = e.addMaterial(m);
        const int s = e.addPolyEllipsoid(0, egg, mat, 1e-3);
        const int w = e.addWall(1, 2, 1, mat);
        e.setState(w, BodyState());
        placeAligned(e, s, Vector3r(0, 0, C - depth));
        e.step(1e-6);
        ASSERT_EQ(e.counters().contacts, 1);
        const Real fn = kno1 * std::pow(depth, 1.5);
        EXPECT_NEAR(e.force(s).z(), fn, 1e-9 * fn);
        EXPECT_NEAR(e.lawStateOf(0).mindlin.kno, kno1, 1e-9 * kno1);
    }
    {
        PolyEllipsoidEngine e(mindlin());
        const int mat = e.addMaterial(m);
        const int s1 = e.addPolyEllipsoid(0, egg, mat, 1e-3), s2 = e.addPolyEllipsoid(1, egg, mat, 1e-3);
        placeAligned(e, s1, Vector3r::Zero());
        placeAligned(e, s2, Vector3r(0, 0, 2 * C - depth));
        e.step(1e-6);
        ASSERT_EQ(e.counters().contacts, 1);
        const Real fn = kno2 * std::pow(depth, 1.5);
        EXPECT_NEAR(e.force(s2).z(), fn, 1e-9 * fn);
        // The radii are asked for only to make a contact: the next step keeps the stiffness.
        e.step(1e-6);
        EXPECT_NEAR(e.force(s2).z(), fn, 1e-9 * fn);
    }
}

namespace {
PolyEllipsoidEngine pebbles(const EngineParams& p, int n = 120) {
    PolyEllipsoidEngine e(p);
    test::addPebbleLattice(e, e.addMaterial(test::pebbleMaterial()), n, 6, 5);
    return e;
}
} // namespace

TEST(EngineLaws, MindlinWithRollingCheckpointResumesExactlyAndOtherLawsAreRefused) {
    EngineParams p = mindlin();
    p.betan = 0.2;
    p.betas = 0.1;
    p.krot = 0.5;
    p.ktwist = 0.2;
    p.rollingFriction = 0.1;
    PolyEllipsoidEngine a = pebbles(p), b = pebbles(p);
    for (int k = 0; k < 3; ++k)
        a.step(1e-4);
    ASSERT_GT(a.counters().contacts, 20);
    // Some moments were built up (the state carries them).
    Real moments = 0;
    for (std::size_t i = 0; i < a.pairs().size(); ++i)
        if (a.pairs()[i].real) moments += a.lawStateOf(i).rolling.momentBend.norm();
    ASSERT_GT(moments, 0);
    const std::string text = a.stateToText();
    b.stateFromText(text);
    EXPECT_EQ(b.stateToText(), text);
    for (int k = 0; k < 3; ++k) {
        a.step(1e-4);
        b.step(1e-4);
        for (int s = 0; s < a.bodies().size(); ++s) {
            ASSERT_EQ(a.force(s), b.force(s)) << s;
            ASSERT_EQ(a.torque(s), b.torque(s)) << s;
        }
    }
    // A checkpoint of another model is refused, naming both, and changes nothing.
    EngineParams plain;
    plain.threads = 1;
    EngineParams noRolling = mindlin();
    for (const EngineParams& q : {plain, noRolling}) {
        PolyEllipsoidEngine c = pebbles(q);
        const std::string before = c.stateToText();
        try {
            c.stateFromText(text);
            ADD_FAILURE() << "accepted";
        } catch (const std::invalid_argument& err) {
            EXPECT_NE(std::string(err.what()).find("saved with law Mindlin and rolling"), std::string::npos)
                << err.what();
        }
        EXPECT_EQ(c.stateToText(), before);
    }
    PolyEllipsoidEngine d = pebbles(p);
    d.step(1e-4);
    EXPECT_THROW(d.stateFromText(pebbles(plain).stateToText()), std::invalid_argument);
}

namespace {
// An engine state as an older version wrote it: without the pairs' warm vertices (version 3's),
// and for version 1 without the law record.
std::string olderState(const std::string& now, int version) {
    std::istringstream in(now);
    std::ostringstream out;
    std::string line;
    bool inPairs = false;
    while (std::getline(in, line)) {
        if (line.rfind("polyellipsoid-engine-state ", 0) == 0)
            line = "polyellipsoid-engine-state " + std::to_string(version);
        if (version == 1 && line.rfind("law ", 0) == 0) continue;
        if (line == "end") inPairs = false;
        if (inPairs) { // drop the 8th and 9th fields: the warm vertices after real and hasNormal
            std::istringstream f(line);
            std::vector<std::string> w;
            for (std::string x; f >> x;)
                w.push_back(x);
            w.erase(w.begin() + 7, w.begin() + 9);
            line.clear();
            for (const std::string& x : w)
                line += (line.empty() ? "" : " ") + x;
        }
        if (line.rfind("pairs ", 0) == 0) inPairs = true;
        out << line << "\n";
    }
    return out.str();
}
} // namespace

TEST(EngineLaws, VersionOneAndTwoCheckpointsStillLoadIntoTheDefaultLaw) {
    for (int version : {1, 2}) {
        EngineParams p;
        p.threads = 1;
        PolyEllipsoidEngine a = pebbles(p), b = pebbles(p);
        a.step(1e-4);
        const std::string text = olderState(a.stateToText(), version);
        ASSERT_EQ(text.find("law CundallStrack") == std::string::npos, version == 1);
        b.stateFromText(text);
        a.step(1e-4);
        b.step(1e-4);
        ASSERT_GT(a.counters().contacts, 0);
        for (int s = 0; s < a.bodies().size(); ++s)
            ASSERT_EQ(a.force(s), b.force(s)) << s << ", version " << version;
    }
}

TEST(EngineLaws, DefaultLawCarriesNoLawStateAndParametersAreChecked) {
    PolyEllipsoidEngine e = pebbles(EngineParams());
    e.step(1e-4);
    EXPECT_GT(e.counters().contacts, 0);
    EXPECT_TRUE(e.lawStates().empty());
    EngineParams bad;
    bad.betan = 0.1; // Mindlin's damping with the linear law
    EXPECT_THROW(PolyEllipsoidEngine{bad}, std::invalid_argument);
    bad = mindlin();
    bad.normalDampingRatio = 0.1;
    EXPECT_THROW(PolyEllipsoidEngine{bad}, std::invalid_argument);
    bad = EngineParams();
    bad.rollingFriction = 0.1; // a limit without a stiffness
    EXPECT_THROW(PolyEllipsoidEngine{bad}, std::invalid_argument);
    bad.krot = -1;
    EXPECT_THROW(PolyEllipsoidEngine{bad}, std::invalid_argument);
}

TEST(EngineLaws, RollingResistanceWorksWithTheLinearLawToo) {
    EngineParams p;
    p.threads = 1;
    PolyEllipsoidEngine plain = pebbles(p);
    p.krot = 0.5;
    PolyEllipsoidEngine rolling = pebbles(p);
    for (int k = 0; k < 3; ++k) {
        plain.step(1e-4);
        rolling.step(1e-4);
    }
    // The forces are the law's alone; the moments add to the torques only.
    Real dTorque = 0;
    for (int s = 0; s < plain.bodies().size(); ++s) {
        EXPECT_EQ(plain.force(s), rolling.force(s)) << s;
        dTorque += (plain.torque(s) - rolling.torque(s)).norm();
    }
    EXPECT_GT(dTorque, 0);
}
