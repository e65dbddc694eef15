// A change of the body set during a run: an engine set up afresh for the scene's new bodies takes
// over the old engine's contacts in memory, each matched by the YADE ids of its two bodies, so that
// adding, erasing or re-reading bodies (and materials) costs no contact its history.
//
// Slots follow the host's body order (O.bodies' ids, PFacets after the rest), so the map from old to
// new slots keeps the order of the bodies that stay, and with it the pairs' order and every pair's
// functor order (a boundary is body 1 by its kind, two poly-ellipsoids take the lower slot first).
// That is checked, not assumed: a remap that swaps two poly-ellipsoids of a pair throws, and a list
// that the remap left unsorted is sorted again.
#include "engine/PolyEllipsoidEngine.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pe {

void PolyEllipsoidEngine::adoptContacts(const PolyEllipsoidEngine& from, bool refreshFriction,
                                        const std::vector<int>& goneIds) {
    if (&from == this) throw std::invalid_argument("adoptContacts: an engine cannot adopt its own contacts");
    if (counters_.steps != 0 || stepsBefore_ != 0 || !pairList_.pairs().empty())
        throw std::logic_error("adoptContacts: this engine has stepped or holds contacts already; adopt "
                               "into an engine freshly set up for the new bodies");
    if (from.params_.law != params_.law || from.params_.hasRolling() != params_.hasRolling())
        throw std::invalid_argument(
            std::string("adoptContacts: the contacts were made with law ") +
            contactLawName(from.params_.law) + (from.params_.hasRolling() ? " and" : " without") +
            " rolling resistance; this engine has law " + contactLawName(params_.law) +
            (params_.hasRolling() ? " and" : " without") + " rolling resistance");
    const EngineBodies& nb = registry_.bodies();
    const EngineBodies& ob = from.bodies();

    // YADE id -> this engine's slot (a flat table: ids are dense in O.bodies).
    int maxId = -1;
    for (int id : nb.yadeId) {
        if (id < 0)
            throw std::invalid_argument("adoptContacts: body id " + std::to_string(id) +
                                        " cannot be matched (ids must be >= 0)");
        maxId = std::max(maxId, id);
    }
    std::vector<int> slotOfId(maxId + 1, -1);
    for (int s = 0; s < nb.size(); ++s) {
        int& t = slotOfId[nb.yadeId[s]];
        if (t >= 0)
            throw std::invalid_argument("adoptContacts: body id " + std::to_string(nb.yadeId[s]) +
                                        " is in this engine twice");
        t = s;
    }
    std::vector<char> gone(maxId + 1, 0);
    for (int id : goneIds)
        if (0 <= id && id <= maxId) gone[id] = 1;
    // Old slot -> new slot: the same YADE body, still of the same kind; else -1.
    std::vector<int> slotMap(ob.size(), -1);
    for (int s = 0; s < ob.size(); ++s) {
        const int id = ob.yadeId[s];
        if (id < 0 || id > maxId || gone[id]) continue;
        const int t = slotOfId[id];
        if (t >= 0 && nb.kind[t] == ob.kind[s] && nb.isPFacet(t) == ob.isPFacet(s)) slotMap[s] = t;
    }

    const std::vector<EnginePair>& oldPairs = from.pairList_.pairs();
    const bool withLaw = params_.hasLawState();
    const bool withForces = from.pairLive_.size() == oldPairs.size();
    std::vector<EnginePair> pairs;
    std::vector<EngineContact> contacts;
    std::vector<ContactLawState> law;
    std::vector<ContactForces> forces;
    std::vector<int> live;
    pairs.reserve(oldPairs.size());
    for (std::size_t i = 0; i < oldPairs.size(); ++i) {
        const EnginePair& o = oldPairs[i];
        const int b1 = slotMap[o.b1], b2 = slotMap[o.b2];
        if (b1 < 0 || b2 < 0) continue;
        if (!isBoundary(nb.kind[b1]) && b1 > b2)
            throw std::logic_error("adoptContacts: the pair of bodies " + std::to_string(ob.yadeId[o.b1]) +
                                   " and " + std::to_string(ob.yadeId[o.b2]) +
                                   " would change its order (slots " + std::to_string(o.b1) + ", " +
                                   std::to_string(o.b2) + " -> " + std::to_string(b1) + ", " +
                                   std::to_string(b2) + "): the bodies are not in the same order");
        EnginePair c = o;
        c.b1 = b1;
        c.b2 = b2;
        c.skipUntil = -1; // the new core's travel starts from zero
        // A record is all a contact has; one not in contact would be given back at the next step.
        c.contact = -1;
        if (o.real) {
            c.contact = int(contacts.size());
            contacts.push_back(from.contactOf(i));
            if (withLaw) law.push_back(from.lawStateOf(i));
            if (refreshFriction) {
                const Real t = frictionTangent(nb.materials[nb.material[b1]], nb.materials[nb.material[b2]]);
                contacts.back().phys.tangensOfFrictionAngle = t;
                if (params_.law == ContactLaw::Mindlin) law.back().mindlin.tangensOfFrictionAngle = t;
            }
            if (withForces) forces.push_back(from.pairForces(i));
        }
        pairs.push_back(c);
        if (withForces) live.push_back(o.real ? c.contact : -1);
    }
    // Sorted by key already when the bodies kept their order; if not, sorted again (stably: the
    // merge takes pairs of one key in list order). The records stay where they are.
    const auto byKey = [&](std::size_t a, std::size_t b) { return pairs[a].key() < pairs[b].key(); };
    bool sorted = true;
    for (std::size_t i = 1; i < pairs.size() && sorted; ++i)
        sorted = !(pairs[i].key() < pairs[i - 1].key());
    if (!sorted) {
        std::vector<std::size_t> order(pairs.size());
        std::iota(order.begin(), order.end(), std::size_t(0));
        std::stable_sort(order.begin(), order.end(), byKey);
        const auto permute = [&order](auto& v) {
            if (v.empty()) return;
            std::remove_reference_t<decltype(v)> out;
            out.reserve(v.size());
            for (std::size_t k : order)
                out.push_back(v[k]);
            v.swap(out);
        };
        permute(pairs);
        permute(live);
    }

    // Checked and built: only now is anything replaced.
    pairList_.restore(std::move(pairs), std::move(contacts), std::move(law));
    pairSum_ = std::move(forces);
    pairLive_ = std::move(live);
    counters_ = from.counters_;
    stepsBefore_ = from.stepsBefore_;
    membrane_.adoptSenses(from.membrane_, slotMap);
    setUp_ = false; // the next step sets up the roles and a broad phase for these bodies
    pairsChanged();
}

} // namespace pe
