// The pairs' contact records (engine/PairList.hpp): held by the pairs in contact only, each by one
// pair, given back when a contact opens and handed out again, with no trace of an earlier holder.
#include "engine/PolyEllipsoidEngine.hpp"
#include "support/Materials.hpp"
#include "support/PebbleLattice.hpp"

#include <gtest/gtest.h>
#include <set>
#include <vector>

using namespace pe;

namespace {

std::size_t contactRecordBytes(const PolyEllipsoidEngine& e) {
    std::size_t bytes = 0;
    for (const auto& [name, b] : e.memoryUse())
        if (name == "pairs: contacts") bytes += b;
    return bytes;
}

// Every pair in contact holds a record, no record is held twice; returns how many pairs hold one
// (and in top, the highest record index held, -1 if none).
long checkHolders(const PolyEllipsoidEngine& e, int* top = nullptr) {
    std::set<int> held;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& p = e.pairs()[i];
        if (p.real) {
            EXPECT_GE(p.contact, 0) << "pair " << i << " is in contact without a record";
        }
        if (p.contact >= 0) {
            EXPECT_TRUE(held.insert(p.contact).second) << "record " << p.contact << " twice";
        }
    }
    if (top) *top = held.empty() ? -1 : *held.rbegin();
    return long(held.size());
}

void placeScaled(PolyEllipsoidEngine& e, const std::vector<BodyState>& states, Real scale) {
    for (int s = 0; s < int(states.size()); ++s) {
        BodyState st = states[s];
        st.pos *= scale;
        e.setState(s, st);
    }
}

void pebblesTouchApartAndTouchAgain(const EngineParams& params) {
    PolyEllipsoidEngine e(params);
    test::addPebbleLattice(e, e.addMaterial(test::pebbleMaterial()), 216, 6, 3);
    std::vector<BodyState> states(e.bodies().state.begin(), e.bodies().state.end());

    e.step(1e-4);
    const long made = e.counters().newContacts;
    ASSERT_GT(made, 50);
    ASSERT_EQ(e.counters().contacts, made);
    // (a pair found touching warm but not cold holds a record it gives back at its next step)
    const long holders = checkHolders(e);
    EXPECT_GE(holders, made);
    std::vector<Vector3r> force, torque;
    for (int s = 0; s < e.bodies().size(); ++s) {
        force.push_back(e.force(s));
        torque.push_back(e.torque(s));
    }

    // Twice as far apart: every contact opens and gives its record back in that same step.
    placeScaled(e, states, 2);
    e.step(1e-4);
    EXPECT_EQ(e.counters().contacts, 0);
    EXPECT_EQ(checkHolders(e), 0);
    const std::size_t pool = contactRecordBytes(e);

    // Back where they were: the same contacts again, made on records that others held, and no bit
    // of the forces differs from the first time (a new contact is solved cold either way).
    placeScaled(e, states, 1);
    e.step(1e-4);
    EXPECT_EQ(e.counters().newContacts, 2 * made);
    EXPECT_EQ(e.counters().contacts, made);
    int top = 0;
    EXPECT_EQ(checkHolders(e, &top), holders);
    // The first step's records are [0, holders): the same ones were handed out again.
    EXPECT_LT(top, holders);
    EXPECT_EQ(contactRecordBytes(e), pool) << "the pool grew";
    for (int s = 0; s < e.bodies().size(); ++s) {
        ASSERT_EQ(e.force(s), force[s]) << s;
        ASSERT_EQ(e.torque(s), torque[s]) << s;
    }
}

} // namespace

TEST(PairList, RecordsGivenBackAreHandedOutAgainWithTheSameBitsCundallStrack) {
    EngineParams p;
    p.threads = 2;
    pebblesTouchApartAndTouchAgain(p);
}

TEST(PairList, RecordsGivenBackAreHandedOutAgainWithTheSameBitsMindlinAndRolling) {
    EngineParams p;
    p.threads = 2;
    p.law = ContactLaw::Mindlin;
    p.krot = 1e-3;
    p.ktwist = 1e-3;
    pebblesTouchApartAndTouchAgain(p);
}
