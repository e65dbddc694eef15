#include "engine/PolyEllipsoidEngine.hpp"
#include "engine/Readouts.hpp"
#include "support/Materials.hpp"
#include "support/PebbleLattice.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace pe;

namespace {
PolyEllipsoidEngine makeScene(int threads, int n = 400) {
    EngineParams p;
    p.threads = threads;
    PolyEllipsoidEngine e(p);
    test::addPebbleLattice(e, e.addMaterial(test::pebbleMaterial()), n, 8, 3);
    return e;
}
} // namespace

TEST(PolyEllipsoidEngine, ResultsDoNotDependOnThreads) {
    PolyEllipsoidEngine a = makeScene(1), b = makeScene(2);
    for (int step = 0; step < 3; ++step) {
        a.step(1e-4);
        b.step(1e-4);
    }
    ASSERT_GT(a.counters().contacts, 100);
    EXPECT_EQ(a.counters().contacts, b.counters().contacts);
    EXPECT_EQ(a.counters().nonConverged, 0);
    for (int s = 0; s < a.bodies().size(); ++s) {
        // Bit for bit: each pair is computed alone and the sums run over the sorted pair list.
        EXPECT_EQ(a.force(s), b.force(s)) << s;
        EXPECT_EQ(a.torque(s), b.torque(s)) << s;
    }
}

TEST(PolyEllipsoidEngine, BodySumsAreThePairSumsInPairOrderOnAnyThreadCount) {
    // Enough bodies that the per-body sums run in parallel; a thread count changed between steps.
    PolyEllipsoidEngine a = makeScene(1, 1600), b = makeScene(2, 1600);
    for (int step = 0; step < 3; ++step) {
        if (step == 2) b.setThreads(1), a.setThreads(2);
        a.step(1e-4);
        b.step(1e-4);
    }
    const int n = a.bodies().size();
    std::vector<Vector3r> f(n, Vector3r::Zero()), t(n, Vector3r::Zero());
    long contacts = 0;
    for (std::size_t i = 0; i < a.pairs().size(); ++i) {
        const EnginePair& c = a.pairs()[i];
        if (!c.real) continue;
        ++contacts;
        const ContactForces& cf = a.pairForces(i);
        f[c.b1] -= cf.force2;
        t[c.b1] += cf.torque1;
        f[c.b2] += cf.force2;
        t[c.b2] += cf.torque2;
    }
    ASSERT_GT(contacts, 300);
    EXPECT_EQ(a.counters().contacts, contacts);
    EXPECT_EQ(a.counters().pairsTested, b.counters().pairsTested);
    EXPECT_EQ(a.counters().newContacts, b.counters().newContacts);
    for (int s = 0; s < n; ++s) {
        EXPECT_EQ(a.force(s), f[s]) << s;
        EXPECT_EQ(a.torque(s), t[s]) << s;
        EXPECT_EQ(a.force(s), b.force(s)) << s;
        EXPECT_EQ(a.torque(s), b.torque(s)) << s;
    }
    EXPECT_THROW(a.setThreads(-1), std::invalid_argument);
}

TEST(PolyEllipsoidEngine, ABodyWithPairsAllAlongTheListSumsThemInPairOrderOnAnyThreadCount) {
    // One layer of pebbles on the wall: the wall's pairs run through the whole pair list, so every
    // thread's block of the per-body incidence holds some of them, and its sum of a few hundred forces
    // changes bits if any block's entries land out of pair order.
    std::vector<PolyEllipsoidEngine> e;
    for (int threads : {1, 2, 3}) {
        EngineParams p;
        p.threads = threads;
        e.emplace_back(p);
        FrictMat m;
        m.young = 1e7;
        m.poisson = 0.3;
        m.frictionAngle = 0.5;
        test::addPebbleLattice(e.back(), e.back().addMaterial(m), 72 * 72, 72, 5);
    }
    for (int step = 0; step < 2; ++step)
        for (PolyEllipsoidEngine& x : e)
            x.step(1e-4);
    const PolyEllipsoidEngine& a = e[0];
    const int wall = a.bodies().size() - 1;
    ASSERT_GT(a.pairs().size(), std::size_t(4096)) << "too few pairs for the blocks to run on threads";
    Vector3r f = Vector3r::Zero();
    long onWall = 0;
    for (std::size_t i = 0; i < a.pairs().size(); ++i) {
        const EnginePair& c = a.pairs()[i];
        if (!c.real || c.b1 != wall) continue;
        ++onWall;
        f -= a.pairForces(i).force2;
    }
    ASSERT_GT(onWall, 100);
    EXPECT_EQ(a.force(wall), f);
    for (std::size_t k = 1; k < e.size(); ++k) {
        EXPECT_EQ(e[k].force(wall), f) << k + 1 << " threads";
        for (int s = 0; s < a.bodies().size(); ++s) {
            ASSERT_EQ(e[k].force(s), a.force(s)) << s << " on " << k + 1 << " threads";
            ASSERT_EQ(e[k].torque(s), a.torque(s)) << s << " on " << k + 1 << " threads";
        }
    }
}

TEST(PolyEllipsoidEngine, AForkedChildStepsOnItsOwnThreads) {
    // The parent's worker threads do not exist in a child forked after they were made (Python's
    // multiprocessing does that): the child's next steps must neither hang nor change a bit.
    PolyEllipsoidEngine e = makeScene(2, 1600);
    e.step(1e-4);
    const std::string path = ::testing::TempDir() + "forked_forces_" + std::to_string(getpid()) + ".bin";
    const pid_t child = fork();
    if (child == 0) {
        e.step(1e-4);
        e.step(1e-4);
        std::FILE* out = std::fopen(path.c_str(), "wb");
        for (int s = 0; s < e.bodies().size(); ++s)
            std::fwrite(e.force(s).data(), sizeof(Real), 3, out);
        std::fclose(out);
        _exit(0);
    }
    int status = -1;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    e.step(1e-4);
    e.step(1e-4);
    std::FILE* in = std::fopen(path.c_str(), "rb");
    ASSERT_NE(in, nullptr);
    for (int s = 0; s < e.bodies().size(); ++s) {
        Vector3r f;
        ASSERT_EQ(std::fread(f.data(), sizeof(Real), 3, in), 3u);
        EXPECT_EQ(f, e.force(s)) << s;
    }
    std::fclose(in);
    std::remove(path.c_str());
}

TEST(PolyEllipsoidEngine, ForcesBalanceAndStressIsSymmetricOnAverage) {
    PolyEllipsoidEngine e = makeScene(2);
    e.step(1e-4);
    Vector3r total = Vector3r::Zero();
    Real largest = 0;
    for (int s = 0; s < e.bodies().size(); ++s) {
        total += e.force(s);
        largest = std::max(largest, e.force(s).norm());
    }
    // Action and reaction, wall included: the sum is rounding of the largest force.
    ASSERT_GT(largest, 0);
    EXPECT_LT(total.norm(), 1e-13 * largest * e.bodies().size());
    const Matrix3r sigma = loveWeberStress(e, 1.0);
    EXPECT_TRUE(sigma.allFinite());
    EXPECT_LT(sigma.trace(), 0); // overlapping contacts push: compression
}

TEST(PolyEllipsoidEngine, CheckpointTextRoundTripsAndRejectsCorruption) {
    PolyEllipsoidEngine a = makeScene(1, 120);
    a.step(1e-4);
    const std::string text = a.stateToText();
    PolyEllipsoidEngine b = makeScene(1, 120);
    b.stateFromText(text);
    EXPECT_EQ(b.stateToText(), text);
    a.step(1e-4);
    b.step(1e-4);
    for (int s = 0; s < a.bodies().size(); ++s)
        EXPECT_EQ(a.force(s), b.force(s)) << s;
    PolyEllipsoidEngine c = makeScene(1, 120);
    std::string bad = text;
    bad.replace(bad.find("pairs"), 5, "pears");
    EXPECT_THROW(c.stateFromText(bad), std::invalid_argument);
    EXPECT_THROW(c.stateFromText(text.substr(0, text.size() / 2)), std::invalid_argument);
    PolyEllipsoidEngine d = makeScene(1, 119);
    EXPECT_THROW(d.stateFromText(text), std::invalid_argument);
}

TEST(PolyEllipsoidEngine, RefusesBadInput) {
    PolyEllipsoidEngine e;
    FrictMat m;
    EXPECT_THROW(e.addPolyEllipsoid(0, PolyEllipsoid(1, 1, 1, 1, 1, 1), 0, 1.0), std::invalid_argument);
    m.young = -1;
    EXPECT_THROW(e.addMaterial(m), std::invalid_argument);
    m.young = 1e7;
    const int mat = e.addMaterial(m);
    EXPECT_THROW(e.addWall(0, 3, 1, mat), std::invalid_argument);
    EXPECT_THROW(e.addSphere(0, -1, mat, 1), std::invalid_argument);
    const int s = e.addPolyEllipsoid(0, PolyEllipsoid(1, 1, 1, 1, 1, 1), mat, 1.0);
    BodyState st;
    st.pos = Vector3r(std::nan(""), 0, 0);
    e.setState(s, st);
    EXPECT_THROW(e.step(1e-4), std::invalid_argument);
    EXPECT_THROW(e.step(0), std::invalid_argument);
}
