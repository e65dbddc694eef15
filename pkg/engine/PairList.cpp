#include "engine/PairList.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace pe {

void PairList::findWallPairs(Real margin, const BodyRegistry& registry, const std::vector<Aabb>& boxes,
                             const Ownership& own) {
    const EngineBodies& bodies = registry.bodies();
    wallIds_.clear();
    for (int w : registry.walls()) {
        const int ax = bodies.wallAxis[w], sense = bodies.wallSense[w];
        const Real x = bodies.state[w].pos[ax];
        for (int p : registry.particles()) {
            if (!own.follows(w, p)) continue;
            const Aabb& b = boxes[p];
            const bool reachesFromAbove = b.min[ax] - margin <= x && sense >= 0;
            const bool reachesFromBelow = b.max[ax] + margin >= x && sense <= 0;
            if (reachesFromAbove || reachesFromBelow) wallIds_.push_back({w, p, Eigen::Vector3i::Zero()});
        }
    }
    std::sort(wallIds_.begin(), wallIds_.end(),
              [](const PairIdentity& a, const PairIdentity& b) { return a.key() < b.key(); });
}

bool PairList::update(const std::vector<CandidatePair>& candidates, bool rebuilt, Real margin,
                      const BodyRegistry& registry, const std::vector<Aabb>& boxes, bool withLawState,
                      const Ownership& own) {
    findWallPairs(margin, registry, boxes, own);
    // Between broad-phase rebuilds the candidates are the same list; if the particles near walls are
    // too, the pair records are already right and merging them again would only copy them.
    wallKeys_.clear();
    for (const PairIdentity& c : wallIds_)
        wallKeys_.push_back(c.key());
    if (!rebuilt && valid_ && wallKeys_ == lastWallKeys_) return false;
    std::swap(wallKeys_, lastWallKeys_);
    valid_ = true;
    merge(candidates, registry.bodies(), withLawState, own);
    return true;
}

void PairList::merge(const std::vector<CandidatePair>& candidates, const EngineBodies& bodies,
                     bool withLawState, const Ownership& own) {
    const auto& kind = bodies.kind;
    // The new list is the broad-phase candidates (sorted by (id1, id2), i.e. by key) merged with the
    // wall pairs, a wall pair after a candidate of the same key. It is walked twice, forwards and
    // backwards, rather than written out (20 bytes a pair, as much as the candidate list again).
    const auto identity = [&](const CandidatePair& cp) {
        // Boundary first, as YADE's functors; body 2 is then seen from body 1's image.
        return isBoundary(kind[cp.id2]) ? PairIdentity{cp.id2, cp.id1, -cp.cellDist}
                                        : PairIdentity{cp.id1, cp.id2, cp.cellDist};
    };
    const auto paired = [&](const CandidatePair& cp) {
        return !(isBoundary(kind[cp.id1]) && isBoundary(kind[cp.id2])) && own.follows(cp.id1, cp.id2);
    };
    const std::size_t nc = candidates.size(), nw = wallIds_.size();
    std::size_t m = nw;
    for (const CandidatePair& cp : candidates)
        m += paired(cp);
    // Forwards: the next new pair's key (max once all are passed) and a step past it.
    std::size_t fc = 0, fw = 0;
    const auto nextKey = [&]() {
        while (fc < nc && !paired(candidates[fc]))
            ++fc;
        const long long kc = fc < nc ? identity(candidates[fc]).key() : std::numeric_limits<long long>::max();
        const long long kw = fw < nw ? wallIds_[fw].key() : std::numeric_limits<long long>::max();
        return std::min(kc, kw);
    };
    const auto skipOne = [&]() {
        const bool wall = fw < nw && (fc == nc || wallIds_[fw].key() < identity(candidates[fc]).key());
        ++(wall ? fw : fc);
    };
    // Backwards: the new pairs from the last one.
    std::size_t bc = nc, bw = nw;
    const auto previous = [&]() {
        while (bc > 0 && !paired(candidates[bc - 1]))
            --bc;
        const bool wall = bw > 0 && (bc == 0 || wallIds_[bw - 1].key() >= identity(candidates[bc - 1]).key());
        return wall ? wallIds_[--bw] : identity(candidates[--bc]);
    };
    if (withLawState && lawState_.size() != contacts_.size())
        lawState_.assign(contacts_.size(), ContactLawState());
    std::size_t kept = 0;
    for (std::size_t io = 0; io < pairs_.size(); ++io) {
        const long long k = pairs_[io].key();
        long long next = nextKey();
        while (next < k) {
            skipOne();
            next = nextKey();
        }
        if (next == std::numeric_limits<long long>::max()) break;
        if (next != k) continue;
        if (kept != io) pairs_[kept] = pairs_[io];
        ++kept;
    }
    if (m > pairs_.capacity()) pairs_.reserve(grown(m));
    pairs_.resize(std::max<std::size_t>(m, kept));
    std::size_t src = kept; // the kept pairs not placed yet are [0, src)
    for (long i = long(m) - 1; i >= 0; --i) {
        const PairIdentity id = previous();
        EnginePair& c = pairs_[i];
        const bool old = src > 0 && pairs_[src - 1].key() == id.key();
        if (old) {
            // What a pair carries: whether it touched, its normal (warm start), its contact record
            // (geometry, stiffnesses with the shear history); the rest is this step's.
            --src;
            if (src != std::size_t(i)) c = pairs_[src];
            c.created = false;
            if (c.contact >= 0 && !c.real) c.contact = -1;
            if (c.contact >= 0) contacts_[c.contact].feature = FacetFeature();
        } else {
            c = EnginePair();
        }
        c.b1 = id.b1;
        c.b2 = id.b2;
        c.cellDist = id.cellDist;
        const BodyKind k1 = kind[c.b1], k2 = kind[c.b2];
        // (an angular particle is never sphere-like, whatever its semi-axes)
        const auto sphereLike = [&](int b, BodyKind k) {
            return k == BodyKind::PolyEllipsoid ? bodies.shapes[bodies.shape[b]].isSphere
                                                : k != BodyKind::AngularPolyEllipsoid;
        };
        const bool s1 = sphereLike(c.b1, k1), s2 = sphereLike(c.b2, k2);
        c.sphereLike = s1 && s2;
    }
    pairs_.resize(m);
    sortContacts(withLawState);
}

void PairList::sortContacts(bool withLawState) {
    // Records in pair order, so that the step's loop over the pairs reads them as one stream: the
    // free entries that contacts made since the last merge took are scattered, and reading them
    // there made a dense packing's step slower than with the records inside the pairs. dest_[k]:
    // where record k goes; the unheld ones after the held, in their order.
    const int n = int(contacts_.size());
    dest_.assign(n, -1);
    int next = 0;
    for (EnginePair& p : pairs_)
        if (p.contact >= 0) {
            dest_[p.contact] = next;
            p.contact = next++;
        }
    const int held = next;
    for (int k = 0; k < n; ++k)
        if (dest_[k] < 0) dest_[k] = next++;
    const bool laws = withLawState && lawState_.size() == contacts_.size();
    // In place: each swap puts one record where it goes.
    for (int k = 0; k < n; ++k)
        while (dest_[k] != k) {
            const int j = dest_[k];
            std::swap(contacts_[k], contacts_[j]);
            if (laws) std::swap(lawState_[k], lawState_[j]);
            std::swap(dest_[k], dest_[j]);
        }
    free_.clear();
    for (int k = n - 1; k >= held; --k)
        free_.push_back(k); // the lowest last: taken first
}

int PairList::takeContact(bool withLawState) {
    int k;
    if (free_.empty()) {
        // Grown by an eighth, not doubled: the pool is the engine's largest array, and a doubled one
        // would be up to half empty for the rest of the run.
        if (contacts_.size() == contacts_.capacity()) {
            const std::size_t room = grown(contacts_.size());
            contacts_.reserve(room);
            if (withLawState) lawState_.reserve(room);
        }
        k = int(contacts_.size());
        contacts_.emplace_back();
        if (withLawState) lawState_.emplace_back();
    } else {
        k = free_.back();
        free_.pop_back();
        contacts_[k] = EngineContact();
        if (withLawState) lawState_[k] = ContactLawState();
    }
    return k;
}

void PairList::assignContacts(std::vector<int>& live, std::vector<int>& pending, bool withLawState) {
    if (withLawState && lawState_.size() != contacts_.size())
        lawState_.assign(contacts_.size(), ContactLawState());
    pending.clear();
    for (int i = 0; i < int(pairs_.size()); ++i) {
        int& l = live[i];
        if (l == kRelease) {
            free_.push_back(pairs_[i].contact);
            pairs_[i].contact = -1;
            l = -1;
        } else if (l == kNeedsContact) {
            pending.push_back(i);
        }
    }
    for (int i : pending) {
        EnginePair& p = pairs_[i];
        p.contact = live[i] = takeContact(withLawState);
        contacts_[p.contact].geom.normal = p.normal;
    }
}

void PairList::restore(std::vector<EnginePair>&& pairs, std::vector<EngineContact>&& contacts,
                       std::vector<ContactLawState>&& lawStates) {
    pairs_ = std::move(pairs);
    contacts_ = std::move(contacts);
    lawState_ = std::move(lawStates);
    sortContacts(!lawState_.empty());
    valid_ = false;
}

} // namespace pe
