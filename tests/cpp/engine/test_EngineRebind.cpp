// PolyEllipsoidEngine::adoptContacts: a run whose body set changes keeps every contact between bodies
// that stay, bit for bit.
#include "engine/PolyEllipsoidEngine.hpp"
#include "support/RandomShapes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

using namespace pe;

namespace {

// A floor (id 0) and pebbles (ids 1..n) on a jittered lattice, close enough that many touch; the host
// integrates them (a symplectic Euler step, gravity and the engine's forces), as YADE would.
struct Scene {
    std::vector<PolyEllipsoid> shapes; // per pebble id - 1
    std::vector<BodyState> state;      // per id (0: the floor)
    EngineParams params;
    Real friction = 0.5;

    explicit Scene(int n, ContactLaw law = ContactLaw::CundallStrack, unsigned seed = 7) {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(-1, 1);
        params.threads = 1;
        params.law = law;
        state.emplace_back();
        const int side = 6;
        for (int k = 0; k < n; ++k) {
            shapes.push_back(test::randomShape(rng, 0.5, 1.0));
            BodyState st;
            st.pos =
                Vector3r(1.35 * (k % side), 1.35 * ((k / side) % side), 0.9 + 1.35 * (k / (side * side))) +
                0.1 * Vector3r(u(rng), u(rng), u(rng));
            st.ori = test::randomRotation(rng);
            st.vel = 0.5 * Vector3r(u(rng), u(rng), u(rng));
            st.angVel = Vector3r(u(rng), u(rng), u(rng));
            state.push_back(st);
        }
    }
    // An engine for the floor and the pebbles of these ids, in the order given (slots in that order).
    PolyEllipsoidEngine bind(const std::vector<int>& ids) const {
        PolyEllipsoidEngine e(params);
        FrictMat m;
        m.young = 1e4;
        m.poisson = 0.3;
        m.frictionAngle = friction;
        const int mat = e.addMaterial(m);
        for (int id : ids) {
            const int s =
                id == 0 ? e.addWall(0, 2, 1, mat) : e.addPolyEllipsoid(id, shapes[id - 1], mat, 1.0);
            e.setState(s, state[id]);
        }
        return e;
    }
    // One step: the engine, then the host's integration of every pebble in it.
    void step(PolyEllipsoidEngine& e, Real dt) {
        e.step(dt);
        for (int s = 0; s < e.bodies().size(); ++s) {
            const int id = e.bodies().yadeId[s];
            if (id == 0) continue;
            BodyState& st = state[id];
            st.vel += dt * (e.force(s) + Vector3r(0, 0, -9.81));
            st.angVel += dt * e.torque(s);
            st.pos += dt * st.vel;
            const Vector3r w = dt * st.angVel;
            if (w.norm() > 0)
                st.ori =
                    (Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * st.ori).normalized();
        }
        for (int s = 0; s < e.bodies().size(); ++s)
            e.setState(s, state[e.bodies().yadeId[s]]);
    }
};

std::vector<int> range(int lo, int hi) {
    std::vector<int> v;
    for (int i = lo; i < hi; ++i)
        v.push_back(i);
    return v;
}

// The real contacts as YADE id pairs -> (normal force, shear force).
std::map<std::pair<int, int>, std::pair<Vector3r, Vector3r>> realContacts(const PolyEllipsoidEngine& e) {
    std::map<std::pair<int, int>, std::pair<Vector3r, Vector3r>> out;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& c = e.pairs()[i];
        if (!c.real) continue;
        const FrictPhys& p = e.contactOf(i).phys;
        out[{e.bodies().yadeId[c.b1], e.bodies().yadeId[c.b2]}] = {p.normalForce, p.shearForce};
    }
    return out;
}

const Real dt = 2e-4;

} // namespace

TEST(EngineRebind, ARefreshThatChangesNothingChangesNoBit) {
    // The same run twice: straight, and rebound to the same bodies every 10 steps. Each rebind makes
    // a broad phase afresh, so the two runs follow different candidate lists after it; the contacts
    // and every force must not notice.
    Scene a(150), b(150);
    const std::vector<int> ids = range(0, 151);
    PolyEllipsoidEngine ea = a.bind(ids), eb = b.bind(ids);
    long rebuildsA = 0;
    for (int k = 0; k < 60; ++k) {
        if (k > 0 && k % 10 == 0) {
            PolyEllipsoidEngine fresh = b.bind(ids);
            fresh.adoptContacts(eb, false);
            ASSERT_EQ(fresh.counters().steps, k);
            eb = std::move(fresh);
        }
        a.step(ea, dt);
        b.step(eb, dt);
        for (int s = 0; s < ea.bodies().size(); ++s) {
            ASSERT_EQ(ea.force(s), eb.force(s)) << "slot " << s << ", step " << k;
            ASSERT_EQ(ea.torque(s), eb.torque(s)) << "slot " << s << ", step " << k;
        }
    }
    rebuildsA = ea.counters().broadRebuilds;
    EXPECT_GT(ea.counters().contacts, 100);
    EXPECT_EQ(ea.counters().nonConverged, 0);
    // The refreshed run rebuilt at every rebind, the straight one on its own schedule.
    EXPECT_GT(eb.counters().broadRebuilds, rebuildsA);
    EXPECT_EQ(ea.counters().steps, eb.counters().steps);
    EXPECT_EQ(ea.counters().newContacts, eb.counters().newContacts);
    EXPECT_EQ(realContacts(ea), realContacts(eb));
    // Shear history was carried, not restarted: many contacts carry a shear force.
    int sheared = 0;
    for (const auto& c : realContacts(ea))
        sheared += c.second.second.norm() > 0;
    EXPECT_GT(sheared, 50);
}

TEST(EngineRebind, ABodyAddedFarAwayChangesNoBitOfTheOthers) {
    // Run A holds pebble 151 parked far away from the start; run B appends it at step 20 (a new
    // slot after every other, as YADE's append gives the highest id). Every other body's forces are
    // the same bits in both runs, before and after.
    Scene a(151), b(151);
    a.state[151].pos = b.state[151].pos = Vector3r(1e3, 0, 1e2);
    a.state[151].vel = b.state[151].vel = Vector3r::Zero();
    PolyEllipsoidEngine ea = a.bind(range(0, 152)), eb = b.bind(range(0, 151));
    for (int k = 0; k < 50; ++k) {
        if (k == 20) {
            PolyEllipsoidEngine grown = b.bind(range(0, 152));
            grown.adoptContacts(eb, false);
            eb = std::move(grown);
        }
        a.step(ea, dt);
        b.step(eb, dt);
        for (int s = 0; s < eb.bodies().size(); ++s)
            ASSERT_EQ(ea.force(s), eb.force(s)) << "slot " << s << ", step " << k;
    }
    EXPECT_EQ(realContacts(ea), realContacts(eb));
    EXPECT_GT(realContacts(ea).size(), 100u);
}

TEST(EngineRebind, ErasingABodyDropsExactlyItsContacts) {
    Scene s(150);
    PolyEllipsoidEngine e = s.bind(range(0, 151));
    for (int k = 0; k < 20; ++k)
        s.step(e, dt);
    const auto before = realContacts(e);
    // The pebble with most contacts, and the floor.
    std::map<int, int> count;
    for (const auto& c : before)
        ++count[c.first.first], ++count[c.first.second];
    int victim = 1;
    for (const auto& c : count)
        if (c.first != 0 && c.second > count[victim]) victim = c.first;
    ASSERT_GE(count[victim], 3);
    for (int gone : {victim, 0}) {
        std::vector<int> ids;
        for (int id : range(0, 151))
            if (id != gone) ids.push_back(id);
        PolyEllipsoidEngine f = s.bind(ids);
        f.adoptContacts(e, false);
        auto expected = before;
        for (auto it = expected.begin(); it != expected.end();)
            it = it->first.first == gone || it->first.second == gone ? expected.erase(it) : std::next(it);
        EXPECT_EQ(realContacts(f), expected) << "erased " << gone;
        EXPECT_LT(expected.size(), before.size());
    }
    // An id erased and its slot taken by another body (YADE's insertAtId): gone, so nothing carries.
    PolyEllipsoidEngine f = s.bind(range(0, 151));
    f.adoptContacts(e, false, {victim});
    for (const auto& c : realContacts(f))
        EXPECT_TRUE(c.first.first != victim && c.first.second != victim);
    EXPECT_EQ(realContacts(f).size(), before.size() - count[victim]);
}

TEST(EngineRebind, RefreshedFrictionReachesBothLaws) {
    for (ContactLaw law : {ContactLaw::CundallStrack, ContactLaw::Mindlin}) {
        Scene s(150, law);
        PolyEllipsoidEngine e = s.bind(range(0, 151));
        for (int k = 0; k < 20; ++k)
            s.step(e, dt);
        s.friction = 0.2;
        PolyEllipsoidEngine f = s.bind(range(0, 151));
        f.adoptContacts(e, true);
        ASSERT_EQ(f.pairs().size(), e.pairs().size());
        int real = 0;
        for (std::size_t i = 0; i < f.pairs().size(); ++i) {
            if (!f.pairs()[i].real) continue;
            const FrictPhys &p = f.contactOf(i).phys, &q = e.contactOf(i).phys;
            ++real;
            EXPECT_EQ(p.tangensOfFrictionAngle, std::tan(0.2));
            EXPECT_EQ(q.tangensOfFrictionAngle, std::tan(0.5));
            // Nothing else of the contact changes.
            EXPECT_EQ(p.kn, q.kn);
            EXPECT_EQ(p.ks, q.ks);
            EXPECT_EQ(p.shearForce, q.shearForce);
            if (law == ContactLaw::Mindlin) {
                const MindlinPhys &m = f.lawStateOf(i).mindlin, &n = e.lawStateOf(i).mindlin;
                EXPECT_EQ(m.tangensOfFrictionAngle, std::tan(0.2));
                EXPECT_EQ(m.kno, n.kno);
                EXPECT_EQ(m.shearElastic, n.shearElastic);
            }
        }
        EXPECT_GT(real, 100);
        // Without refreshFriction the contacts keep their own.
        PolyEllipsoidEngine g = s.bind(range(0, 151));
        g.adoptContacts(e, false);
        for (std::size_t i = 0; i < g.pairs().size(); ++i) {
            if (g.pairs()[i].real) {
                EXPECT_EQ(g.contactOf(i).phys.tangensOfFrictionAngle, std::tan(0.5));
            }
        }
    }
}

TEST(EngineRebind, RefusesWhatItCannotCarry) {
    Scene s(40);
    PolyEllipsoidEngine e = s.bind(range(0, 41));
    for (int k = 0; k < 5; ++k)
        s.step(e, dt);
    // Into an engine that stepped already.
    PolyEllipsoidEngine stepped = s.bind(range(0, 41));
    stepped.step(dt);
    EXPECT_THROW(stepped.adoptContacts(e, false), std::logic_error);
    EXPECT_THROW(e.adoptContacts(e, false), std::invalid_argument);
    // Another law.
    Scene m(40, ContactLaw::Mindlin);
    PolyEllipsoidEngine em = m.bind(range(0, 41));
    EXPECT_THROW(em.adoptContacts(e, false), std::invalid_argument);
    // Bodies in another order: a pebble pair would be swapped.
    std::vector<int> reversed = range(0, 41);
    std::reverse(reversed.begin() + 1, reversed.end());
    PolyEllipsoidEngine r = s.bind(reversed);
    EXPECT_THROW(r.adoptContacts(e, false), std::logic_error);
    EXPECT_TRUE(r.pairs().empty()); // nothing changed by the refusal
    // The same id twice.
    std::vector<int> twice = range(0, 41);
    twice.push_back(5);
    PolyEllipsoidEngine t = s.bind(twice);
    EXPECT_THROW(t.adoptContacts(e, false), std::invalid_argument);
}

TEST(EngineRebind, CountersAndCheckpointStepsRunOn) {
    Scene s(40);
    PolyEllipsoidEngine e = s.bind(range(0, 41));
    for (int k = 0; k < 7; ++k)
        s.step(e, dt);
    PolyEllipsoidEngine f = s.bind(range(0, 41));
    f.adoptContacts(e, false);
    s.step(f, dt);
    EXPECT_EQ(f.counters().steps, 8);
    EXPECT_EQ(f.counters().pairsTested, e.counters().pairsTested + long(f.pairs().size()));
    EXPECT_NE(f.stateToText().find("steps 8\n"), std::string::npos);
}
