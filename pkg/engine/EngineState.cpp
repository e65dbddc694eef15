// Text form of the engine's contact state, for checkpoints (engine/StateText.hpp).
#include "engine/PolyEllipsoidEngine.hpp"
#include "engine/StateText.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pe {

namespace {
const char* const MAGIC = "polyellipsoid-engine-state";
// 1: CundallStrack only; 2: a "law" record, and per pair the state of the optional laws; 3: per pair
// the warm support vertices of an angular particle's pair (EnginePair::warmVertex).
const int VERSION = 3;

using statetext::put;
} // namespace

std::string PolyEllipsoidEngine::stateToText() const {
    std::ostringstream o;
    o << MAGIC << " " << VERSION << "\n";
    o << "steps " << stepsBefore_ + counters_.steps << "\n";
    const bool mindlin = params_.law == ContactLaw::Mindlin, rolling = params_.hasRolling();
    o << "law " << contactLawName(params_.law) << " rolling " << int(rolling) << "\n";
    o << "bodies " << bodies().size() << "\n";
    for (int s = 0; s < bodies().size(); ++s)
        o << bodies().yadeId[s] << " " << int(bodies().kind[s]) << "\n";
    const std::vector<EnginePair>& pairs = pairList_.pairs();
    long n = 0;
    for (const EnginePair& c : pairs)
        n += c.real || c.hasNormal;
    o << "pairs " << n << "\n";
    // A pair not in contact has no physics (its record, if it still holds one, is never read again):
    // written as a fresh one's.
    const EngineContact fresh;
    const ContactLawState freshLaw;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const EnginePair& c = pairs[i];
        if (!(c.real || c.hasNormal)) continue;
        o << c.b1 << " " << c.b2 << " " << c.cellDist[0] << " " << c.cellDist[1] << " " << c.cellDist[2]
          << " " << int(c.real) << " " << int(c.hasNormal) << " " << c.warmVertex[0] << " "
          << c.warmVertex[1];
        put(o, c.normal);
        const FrictPhys& p = c.real ? contactOf(i).phys : fresh.phys;
        const ContactLawState& law = !c.real ? freshLaw : params_.hasLawState() ? lawStateOf(i) : freshLaw;
        for (Real x : {p.kn, p.ks, p.tangensOfFrictionAngle, p.cn, p.cs, p.radius1, p.radius2})
            put(o, x);
        put(o, p.normalForce);
        put(o, p.shearForce);
        put(o, p.normal);
        put(o, p.shearInc);
        if (mindlin) {
            const MindlinPhys& m = law.mindlin;
            for (Real x : {m.kno, m.kso, m.tangensOfFrictionAngle, m.betan, m.betas, m.mbar, m.radius1,
                           m.radius2, m.kn, m.ks})
                put(o, x);
            for (const Vector3r* v : {&m.normalForce, &m.shearForce, &m.shearElastic, &m.normal})
                put(o, *v);
        }
        if (rolling) {
            const RollingResistance& r = law.rolling;
            for (Real x : {r.kr, r.ktw, r.maxBendPl})
                put(o, x);
            put(o, r.momentBend);
            put(o, r.momentTwist);
        }
        o << "\n";
    }
    o << "end\n";
    return o.str();
}

void PolyEllipsoidEngine::stateFromText(const std::string& text) {
    statetext::Reader r(text, "engine state");
    if (r.word() != MAGIC) r.fail("not an engine state (no '" + std::string(MAGIC) + "' header)");
    const long version = r.integer();
    if (version < 1 || version > VERSION)
        r.fail("version " + std::to_string(version) + ", this engine reads 1 to " + std::to_string(VERSION));
    r.expect("steps");
    const long steps = r.integer();
    std::string law = contactLawName(ContactLaw::CundallStrack);
    long withRolling = 0;
    if (version >= 2) {
        r.expect("law");
        law = r.word();
        r.expect("rolling");
        withRolling = r.integer();
    }
    // Not corrupt, but another model: its per-contact state would mean something else here.
    if (law != contactLawName(params_.law) || (withRolling != 0) != params_.hasRolling())
        throw std::invalid_argument(
            std::string("engine state was saved with law ") + law + (withRolling ? " and" : " without") +
            " rolling resistance; this engine has law " + contactLawName(params_.law) +
            (params_.hasRolling() ? " and" : " without") +
            " rolling resistance (krot, ktwist): make it with the parameters of the saved run");
    const bool mindlin = params_.law == ContactLaw::Mindlin, rolling = params_.hasRolling();
    r.expect("bodies");
    const long nb = r.integer();
    if (nb != bodies().size())
        r.fail("it has " + std::to_string(nb) + " bodies, the engine " + std::to_string(bodies().size()));
    for (int s = 0; s < nb; ++s) {
        r.line = s + 1;
        const long id = r.integer(), kind = r.integer();
        if (id != bodies().yadeId[s] || kind != int(bodies().kind[s]))
            r.fail("slot " + std::to_string(s) + " is body " + std::to_string(id) + " of kind " +
                   std::to_string(kind) + ", the engine has body " + std::to_string(bodies().yadeId[s]) +
                   " of kind " + std::to_string(int(bodies().kind[s])));
    }
    r.expect("pairs");
    const long np = r.integer();
    if (np < 0) r.fail("negative pair count");
    std::vector<EnginePair> pairs(np);
    std::vector<EngineContact> contacts;
    std::vector<ContactLawState> lawStates;
    for (long i = 0; i < np; ++i) {
        r.line = int(i + 1);
        EnginePair& c = pairs[i];
        EngineContact contact;
        ContactLawState law;
        c.b1 = int(r.integer());
        c.b2 = int(r.integer());
        if (c.b1 < 0 || c.b2 < 0 || c.b1 >= nb || c.b2 >= nb || c.b1 == c.b2) r.fail("bad body slots");
        for (int k = 0; k < 3; ++k)
            c.cellDist[k] = int(r.integer());
        c.real = r.integer() != 0;
        c.hasNormal = r.integer() != 0;
        if (version >= 3) {
            for (int k = 0; k < 2; ++k) {
                const long v = r.integer();
                if (v < -1 || v > 32767) r.fail("bad warm vertex " + std::to_string(v));
                c.warmVertex[k] = std::int16_t(v);
            }
        }
        c.normal = contact.geom.normal = r.vec();
        FrictPhys& p = contact.phys;
        for (Real* x : {&p.kn, &p.ks, &p.tangensOfFrictionAngle, &p.cn, &p.cs, &p.radius1, &p.radius2})
            *x = r.real();
        p.normalForce = r.vec();
        p.shearForce = r.vec();
        p.normal = r.vec();
        p.shearInc = r.vec();
        if (mindlin) {
            MindlinPhys& m = law.mindlin;
            for (Real* x : {&m.kno, &m.kso, &m.tangensOfFrictionAngle, &m.betan, &m.betas, &m.mbar,
                            &m.radius1, &m.radius2, &m.kn, &m.ks})
                *x = r.real();
            for (Vector3r* v : {&m.normalForce, &m.shearForce, &m.shearElastic, &m.normal})
                *v = r.vec();
        }
        if (rolling) {
            RollingResistance& rr = law.rolling;
            for (Real* x : {&rr.kr, &rr.ktw, &rr.maxBendPl})
                *x = r.real();
            rr.momentBend = r.vec();
            rr.momentTwist = r.vec();
        }
        if (i > 0 && !(pairs[i - 1].key() < c.key())) r.fail("pairs not sorted");
        if (c.real) {
            c.contact = int(contacts.size());
            contacts.push_back(contact);
            if (params_.hasLawState()) lawStates.push_back(law);
        }
    }
    r.expect("end");
    // All read and checked: only now is anything replaced.
    pairList_.restore(std::move(pairs), std::move(contacts), std::move(lawStates));
    pairSum_.clear(); // no forces until the next step (pairForces() reads zero)
    // (the counters stay this engine's own: steps, pairs and seconds alike)
    stepsBefore_ = steps - counters_.steps;
    setUp_ = false; // the next step sets up the broad phase afresh
    pairsChanged();
}

} // namespace pe
