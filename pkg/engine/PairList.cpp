#include "engine/PairList.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace pe {

void PairList::findWallPairs(Real margin, const BodyRegistry& registry, const std::vector<Aabb>& boxes) {
    const EngineBodies& bodies = registry.bodies();
    wallIds_.clear();
    for (int w : registry.walls()) {
        const int ax = bodies.wallAxis[w], sense = bodies.wallSense[w];
        const Real x = bodies.state[w].pos[ax];
        for (int p : registry.particles()) {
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
                      const BodyRegistry& registry, const std::vector<Aabb>& boxes, bool withLawState) {
    findWallPairs(margin, registry, boxes);
    // Between broad-phase rebuilds the candidates are the same list; if the particles near walls are
    // too, the pair records are already right and merging them again would only copy them.
    wallKeys_.clear();
    for (const PairIdentity& c : wallIds_)
        wallKeys_.push_back(c.key());
    if (!rebuilt && valid_ && wallKeys_ == lastWallKeys_) return false;
    std::swap(wallKeys_, lastWallKeys_);
    valid_ = true;
    merge(candidates, registry.bodies(), withLawState);
    return true;
}

void PairList::merge(const std::vector<CandidatePair>& candidates, const EngineBodies& bodies,
                     bool withLawState) {
    const auto& kind = bodies.kind;
    // Merge broad-phase candidates (sorted by (id1, id2), i.e. by key) with the wall pairs: only the
    // identities here, on one thread (20 bytes a pair); the records (400 bytes) are filled below.
    nextIds_.clear();
    std::size_t iw = 0;
    auto pushWallsBefore = [&](long long key) {
        while (iw < wallIds_.size() && wallIds_[iw].key() < key)
            nextIds_.push_back(wallIds_[iw++]);
    };
    for (const CandidatePair& cp : candidates) {
        const bool bd1 = isBoundary(kind[cp.id1]), bd2 = isBoundary(kind[cp.id2]);
        if (bd1 && bd2) continue;
        // Boundary first, as YADE's functors; body 2 is then seen from body 1's image.
        const PairIdentity c =
            bd2 ? PairIdentity{cp.id2, cp.id1, -cp.cellDist} : PairIdentity{cp.id1, cp.id2, cp.cellDist};
        pushWallsBefore(c.key());
        nextIds_.push_back(c);
    }
    pushWallsBefore(std::numeric_limits<long long>::max());
    // Each record takes over its pair's history from the last step (both lists sorted by key), in
    // place: one list of records, not two (they are most of the engine's memory in a dense packing,
    // ~400 bytes a pair). First the old records whose pair goes on are packed to the front, in key
    // order; then, from the back, each goes to its new place (never before where it is, since the
    // new list holds them in the same order, among others) and the new pairs get fresh records. A
    // record is the old one copied, or a new one, as it would be from a second list.
    const int m = int(nextIds_.size());
    const bool laws = withLawState && lawState_.size() == pairs_.size();
    std::size_t kept = 0;
    {
        std::size_t j = 0;
        for (std::size_t io = 0; io < pairs_.size(); ++io) {
            const long long k = pairs_[io].key();
            while (j < nextIds_.size() && nextIds_[j].key() < k)
                ++j;
            if (j == nextIds_.size()) break;
            if (nextIds_[j].key() != k) continue;
            if (kept != io) {
                pairs_[kept] = pairs_[io];
                if (laws) lawState_[kept] = lawState_[io];
            }
            ++kept;
        }
    }
    pairs_.resize(std::max<std::size_t>(m, kept));
    if (withLawState) lawState_.resize(pairs_.size());
    std::size_t src = kept; // the kept records not placed yet are [0, src)
    for (int i = m - 1; i >= 0; --i) {
        const PairIdentity& id = nextIds_[i];
        EngineContact& c = pairs_[i];
        const bool old = src > 0 && pairs_[src - 1].key() == id.key();
        if (old) {
            // What a pair carries: whether it touched, its normal (warm start), geometry and
            // stiffnesses with the shear history; the rest is this step's.
            --src;
            if (src != std::size_t(i)) {
                c = pairs_[src];
                if (withLawState) lawState_[i] = laws ? lawState_[src] : ContactLawState();
            } else if (withLawState && !laws) {
                lawState_[i] = ContactLawState();
            }
            c.created = false;
            c.feature = FacetFeature();
        } else {
            c = EngineContact();
            if (withLawState) lawState_[i] = ContactLawState();
        }
        c.b1 = id.b1;
        c.b2 = id.b2;
        c.cellDist = id.cellDist;
        const BodyKind k1 = kind[c.b1], k2 = kind[c.b2];
        const bool s1 = k1 != BodyKind::PolyEllipsoid || bodies.shapes[bodies.shape[c.b1]].isSphere;
        const bool s2 = k2 != BodyKind::PolyEllipsoid || bodies.shapes[bodies.shape[c.b2]].isSphere;
        c.sphereLike = s1 && s2;
    }
    pairs_.resize(m);
    if (withLawState) lawState_.resize(m);
}

void PairList::restore(std::vector<EngineContact>&& pairs, std::vector<ContactLawState>&& lawStates) {
    pairs_ = std::move(pairs);
    lawState_ = std::move(lawStates);
    valid_ = false;
}

} // namespace pe
