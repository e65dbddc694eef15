#include "engine/PairList.hpp"

#include "engine/EngineThreads.hpp"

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
                      const BodyRegistry& registry, const std::vector<Aabb>& boxes, bool withLawState,
                      WorkerPool* pool) {
    findWallPairs(margin, registry, boxes);
    // Between broad-phase rebuilds the candidates are the same list; if the particles near walls are
    // too, the pair records are already right and merging them again would only copy them.
    wallKeys_.clear();
    for (const PairIdentity& c : wallIds_)
        wallKeys_.push_back(c.key());
    if (!rebuilt && valid_ && wallKeys_ == lastWallKeys_) return false;
    std::swap(wallKeys_, lastWallKeys_);
    valid_ = true;
    merge(candidates, registry.bodies(), withLawState, pool);
    return true;
}

void PairList::merge(const std::vector<CandidatePair>& candidates, const EngineBodies& bodies,
                     bool withLawState, WorkerPool* pool) {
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
    // chunks on the engine's threads: each chunk finds where it starts in the old list. A record is
    // written once, whole: the old one copied, or a new one. (Resizing keeps the records already
    // there; only a longer list constructs some.)
    const int m = int(nextIds_.size());
    next_.resize(m);
    if (withLawState) nextLawState_.resize(m);
    forChunks(pool, m, 512, [&](int lo, int hi, int) {
        if (lo == hi) return;
        const auto byKey = [](const EngineContact& a, long long k) { return a.key() < k; };
        std::size_t io =
            std::lower_bound(pairs_.begin(), pairs_.end(), nextIds_[lo].key(), byKey) - pairs_.begin();
        for (int i = lo; i < hi; ++i) {
            const PairIdentity& id = nextIds_[i];
            EngineContact& c = next_[i];
            const long long k = id.key();
            while (io < pairs_.size() && pairs_[io].key() < k)
                ++io;
            const bool old = io < pairs_.size() && pairs_[io].key() == k;
            if (old) {
                // What a pair carries: whether it touched, its normal (warm start), geometry and
                // stiffnesses with the shear history; the rest is this step's.
                c = pairs_[io];
                c.created = false;
                c.feature = FacetFeature();
            } else {
                c = EngineContact();
            }
            if (withLawState) nextLawState_[i] = old ? lawState_[io] : ContactLawState();
            c.b1 = id.b1;
            c.b2 = id.b2;
            c.cellDist = id.cellDist;
            const BodyKind k1 = kind[c.b1], k2 = kind[c.b2];
            const bool s1 = k1 != BodyKind::PolyEllipsoid || bodies.shapes[bodies.shape[c.b1]].isSphere;
            const bool s2 = k2 != BodyKind::PolyEllipsoid || bodies.shapes[bodies.shape[c.b2]].isSphere;
            c.sphereLike = s1 && s2;
        }
    });
    std::swap(pairs_, next_);
    if (withLawState) std::swap(lawState_, nextLawState_);
}

void PairList::restore(std::vector<EngineContact>&& pairs, std::vector<ContactLawState>&& lawStates) {
    pairs_ = std::move(pairs);
    lawState_ = std::move(lawStates);
    valid_ = false;
}

} // namespace pe
