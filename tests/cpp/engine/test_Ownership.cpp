// Ownership (engine/Ownership.hpp): a scene split over ranks as yade.mpy splits it. Each rank's engine
// follows the pairs with a body of its own, writes forces to its own bodies (and, on a worker, to rank
// 0's), and the ranks together give the serial engine's forces bit for bit and its read-outs once.
#include "engine/Ownership.hpp"
#include "engine/PolyEllipsoidEngine.hpp"
#include "engine/Readouts.hpp"
#include "support/PebbleLattice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

using namespace pe;

namespace {

constexpr int kPebbles = 60;
constexpr int kSide = 4;

FrictMat material() {
    FrictMat m;
    m.young = 1e4;
    m.poisson = 0.3;
    m.frictionAngle = 0.5;
    return m;
}

// The lattice's pebbles (slots 0..n-1) and its floor (slot n), with the engine's threads at 1.
PolyEllipsoidEngine lattice() {
    EngineParams p;
    p.threads = 1;
    PolyEllipsoidEngine e(p);
    test::addPebbleLattice(e, e.addMaterial(material()), kPebbles, kSide, 11);
    return e;
}

// Owners as mpy has them: the floor on rank 0, the pebbles in two slabs along x on ranks 1 and 2.
std::vector<int> owners(const PolyEllipsoidEngine& e) {
    std::vector<int> o;
    for (int s = 0; s < e.bodies().size(); ++s)
        o.push_back(s == kPebbles ? 0 : (e.bodies().state[s].pos.x() < 2.0 ? 1 : 2));
    return o;
}

// The host's integration of the pebbles: gravity and the forces of the engine that owns each.
void integrate(std::vector<BodyState>& st, const std::vector<const PolyEllipsoidEngine*>& byOwner,
               const std::vector<int>& owner, Real dt) {
    for (int s = 0; s < kPebbles; ++s) {
        const PolyEllipsoidEngine& e = *byOwner[owner[s]];
        st[s].vel += dt * (e.force(s) + Vector3r(0, 0, -9.81));
        st[s].angVel += dt * e.torque(s);
        st[s].pos += dt * st[s].vel;
        const Vector3r w = dt * st[s].angVel;
        if (w.norm() > 0)
            st[s].ori =
                (Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * st[s].ori).normalized();
    }
}

} // namespace

TEST(Ownership, RulesOfLocalityForcesAndCounting) {
    // slots: 0 on rank 0 (a wall), 1 and 2 on rank 1, 3 on rank 2
    const Ownership serial;
    EXPECT_FALSE(serial.distributed());
    EXPECT_TRUE(serial.local(3));
    const Ownership r1(1, {0, 1, 1, 2});
    EXPECT_TRUE(r1.local(1));
    EXPECT_FALSE(r1.local(3));
    EXPECT_TRUE(r1.takesForces(0)); // rank 0's, sent to the master by mpy
    EXPECT_FALSE(r1.takesForces(3));
    EXPECT_FALSE(r1.follows(0, 3)); // neither is rank 1's
    EXPECT_TRUE(r1.follows(1, 3));
    EXPECT_EQ(r1.countingRank(1, 3), 1);
    EXPECT_EQ(r1.countingRank(0, 3), 2);
    EXPECT_EQ(r1.countingRank(0, 0), 0);
    const Ownership r0(0, {0, 1, 1, 2, 0});
    EXPECT_TRUE(r0.takesForces(0));
    EXPECT_FALSE(r0.takesForces(1)); // the master writes only its own
    EXPECT_FALSE(r0.follows(0, 1));  // its wall with a worker's body: the worker's pair
    EXPECT_TRUE(r0.follows(0, 4));   // two of its own
    EnginePair p;
    p.b1 = 2;
    p.b2 = 3;
    EXPECT_TRUE(r1.crossRank(p));
    p.b1 = 0;
    EXPECT_FALSE(r1.crossRank(p)); // only its worker computes a pair with rank 0's body
    EXPECT_THROW(Ownership(-1, {0}), std::invalid_argument);
    EXPECT_THROW(Ownership(1, {0, -2}), std::invalid_argument);
}

TEST(Ownership, EngineRefusesOwnersThatDoNotCoverItsBodies) {
    PolyEllipsoidEngine e = lattice();
    EXPECT_THROW(e.setOwnership(1, std::vector<int>(3, 1)), std::invalid_argument);
    EXPECT_THROW(e.setOwnership(-1, owners(e)), std::invalid_argument);
    EXPECT_FALSE(e.ownership().distributed()); // untouched by a refusal
}

// Three ranks, each with every body (its own and, as mirrors, the others': the most mpy can send),
// stepped from the same states as the serial engine for 300 steps: each body's forces are the serial
// engine's bits on its owner, the pebbles move identically, and the read-outs sum to the serial ones.
TEST(Ownership, RanksTogetherAreTheSerialEngine) {
    PolyEllipsoidEngine serial = lattice();
    const std::vector<int> owner = owners(serial);
    std::vector<PolyEllipsoidEngine> ranks;
    for (int r = 0; r < 3; ++r) {
        ranks.push_back(lattice());
        ranks.back().setOwnership(r, owner);
    }
    std::vector<BodyState> serialState(serial.bodies().state.begin(), serial.bodies().state.end());
    std::vector<BodyState> splitState = serialState;
    const std::vector<const PolyEllipsoidEngine*> byOwner{&ranks[0], &ranks[1], &ranks[2]};
    const std::vector<int> allSerial(owner.size(), 0);
    const std::vector<const PolyEllipsoidEngine*> serialOnly{&serial};
    const Real dt = 2e-3;
    long crossContacts = 0;
    for (int step = 0; step < 300; ++step) {
        serial.step(dt);
        for (PolyEllipsoidEngine& e : ranks)
            e.step(dt);
        for (int r = 0; r < 3; ++r) {
            const Ownership& own = ranks[r].ownership();
            for (const EnginePair& p : ranks[r].pairs())
                ASSERT_TRUE(own.follows(p.b1, p.b2));
            for (int s : ranks[r].loadedSlots())
                ASSERT_TRUE(own.takesForces(s)) << "rank " << r << " writes slot " << s;
            for (int s = 0; s < kPebbles; ++s)
                if (owner[s] == r) {
                    ASSERT_EQ(ranks[r].force(s), serial.force(s)) << "step " << step << " slot " << s;
                    ASSERT_EQ(ranks[r].torque(s), serial.torque(s));
                }
            for (const EnginePair& p : ranks[r].pairs())
                crossContacts += p.real && own.crossRank(p);
        }
        // The floor's force: the workers' parts, which mpy sums on the master.
        const Vector3r floor = ranks[1].force(kPebbles) + ranks[2].force(kPebbles);
        ASSERT_LE((floor - serial.force(kPebbles)).norm(), 1e-12 * (1 + serial.force(kPebbles).norm()));
        ASSERT_EQ(ranks[0].force(kPebbles), Vector3r::Zero()); // the master computes no pebble's pair

        integrate(serialState, serialOnly, allSerial, dt);
        integrate(splitState, byOwner, owner, dt);
        for (int s = 0; s < kPebbles; ++s)
            serial.setState(s, serialState[s]);
        // mpy's exchange: every rank gets every pebble's new state from its owner.
        for (PolyEllipsoidEngine& e : ranks)
            for (int s = 0; s < kPebbles; ++s)
                e.setState(s, splitState[s]);
    }
    for (int s = 0; s < kPebbles; ++s) {
        EXPECT_EQ(splitState[s].pos, serialState[s].pos) << "slot " << s;
        EXPECT_EQ(splitState[s].ori.coeffs(), serialState[s].ori.coeffs()) << "slot " << s;
    }
    EXPECT_GT(crossContacts, 0); // the test met pairs across the two workers

    // Read-outs: each rank's part, summed, is the serial engine's; each contact counted once.
    const Real volume = 100;
    Matrix3r stress = Matrix3r::Zero();
    int fabricCount = 0;
    CoordinationCounts cc;
    long contactsCounted = 0;
    for (PolyEllipsoidEngine& e : ranks) {
        stress += loveWeberStress(e, volume);
        int n = 0;
        fabricTensor(e, &n);
        fabricCount += n;
        const CoordinationCounts c = coordinationCounts(e, true);
        cc.sum += c.sum;
        cc.N += c.N;
        cc.N0 += c.N0;
        cc.N1 += c.N1;
        contactsCounted += unbalancedSums(e, {}).nC;
    }
    const Matrix3r serialStress = loveWeberStress(serial, volume);
    EXPECT_LE((stress - serialStress).norm(), 1e-12 * serialStress.norm());
    EXPECT_GT(serialStress.norm(), 0);
    int serialFabric = 0;
    fabricTensor(serial, &serialFabric);
    EXPECT_EQ(fabricCount, serialFabric);
    EXPECT_GT(serialFabric, 2); // the settled lattice keeps a few pebble-pebble contacts (5)
    const CoordinationCounts sc = coordinationCounts(serial, true);
    EXPECT_EQ(cc.sum, sc.sum);
    EXPECT_EQ(cc.N, sc.N);
    EXPECT_EQ(cc.N0, sc.N0);
    EXPECT_EQ(cc.N1, sc.N1);
    EXPECT_EQ(coordinationFromCounts(cc, true), coordinationNumber(serial, true, true));
    EXPECT_EQ(contactsCounted, unbalancedSums(serial, {}).nC);
}
