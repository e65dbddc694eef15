#pragma once
// PairList: the pairs the engine follows this step, each carrying its history from the last one.
// The list is the broad phase's candidates (two boundaries are never paired) merged with the
// particles within the Verlet margin of a wall, sorted by pair key; each pair takes over its
// warm-start normal, stiffnesses and shear history (and the optional laws' state, kept beside the
// pairs in the same order) from last step's record of the same key, by a merge of two sorted lists
// rather than a hash look-up.
#include "base/Types.hpp"
#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "engine/BodyRegistry.hpp"
#include "engine/BroadPhase.hpp"
#include "engine/EngineContact.hpp"
#include "engine/MemoryUse.hpp"

#include <Eigen/Core>
#include <vector>

namespace pe {

class PairList {
  public:
    // This step's list from the broad phase's candidates (rebuilt: whether it rebuilt them this
    // step) and the walls' neighbours (tight boxes within margin [length] of the plane, on an
    // interacting side). True if the records were made anew; false if last step's are this step's
    // already (same candidates, same wall pairs), which leaves them untouched.
    bool update(const std::vector<CandidatePair>& candidates, bool rebuilt, Real margin,
                const BodyRegistry& bodies, const std::vector<Aabb>& boxes, bool withLawState);

    std::vector<EngineContact>& pairs() { return pairs_; }
    const std::vector<EngineContact>& pairs() const { return pairs_; }
    // Beside pairs(), same order, when the law keeps a state (EngineParams::hasLawState); else empty.
    std::vector<ContactLawState>& lawStates() { return lawState_; }
    const std::vector<ContactLawState>& lawStates() const { return lawState_; }

    // Takes a restored list (sorted by key); the next update merges from it.
    void restore(std::vector<EngineContact>&& pairs, std::vector<ContactLawState>&& lawStates);
    // The next update makes the records anew even if the candidates did not change.
    void invalidate() { valid_ = false; }

    // Bytes of the pair records (this step's and the merge's second buffer), law states, identities.
    void addMemoryUse(MemoryUse& out) const {
        out.emplace_back("pairs: records", bytesOf(pairs_));
        out.emplace_back("pairs: law states", bytesOf(lawState_));
        out.emplace_back("pairs: identities (merge)",
                         bytesOf(wallIds_) + bytesOf(nextIds_) + bytesOf(wallKeys_) + bytesOf(lastWallKeys_));
    }

  private:
    // A pair's identity in functor order (EngineContact's first fields): what the merge places.
    struct PairIdentity {
        int b1, b2;
        Eigen::Vector3i cellDist;
        long long key() const { return pairKey(b1, b2); }
    };
    void findWallPairs(Real margin, const BodyRegistry& bodies, const std::vector<Aabb>& boxes);
    void merge(const std::vector<CandidatePair>& candidates, const EngineBodies& bodies, bool withLawState);

    std::vector<EngineContact> pairs_;
    std::vector<ContactLawState> lawState_;
    std::vector<PairIdentity> wallIds_, nextIds_;
    std::vector<long long> wallKeys_, lastWallKeys_;
    bool valid_ = false; // pairs_ matches the broad phase's current list and the wall pairs
};

} // namespace pe
