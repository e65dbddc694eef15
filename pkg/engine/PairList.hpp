#pragma once
// PairList: the pairs the engine follows this step, each carrying its history from the last one.
// The list is the broad phase's candidates (two boundaries are never paired) merged with the
// particles within the Verlet margin of a wall, sorted by pair key; each pair takes over its
// warm-start normal (and, if in contact, its contact record) from last step's pair of the same key,
// by a merge of two sorted lists rather than a hash look-up.
// The contact records (geometry, stiffnesses, shear history, the optional laws' state beside them)
// are a pool that only pairs in contact hold an entry of: a pair gets one when it becomes a contact
// and gives it back the step after it stopped being one. Which entry a pair holds changes no result.
#include "base/Types.hpp"
#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "engine/BodyRegistry.hpp"
#include "engine/BroadPhase.hpp"
#include "engine/EngineContact.hpp"
#include "engine/MemoryUse.hpp"
#include "engine/Ownership.hpp"

#include <Eigen/Core>
#include <vector>

namespace pe {

// Room for n and an eighth more: the growth of the pair and contact arrays.
inline std::size_t grown(std::size_t n) {
    return n + n / 8 + 64;
}

class PairList {
  public:
    // What a step's first pass over the pairs says of pair i in live[i] (assignContacts): its contact
    // index if in contact, else -1, or one of these.
    static constexpr int kNeedsContact = -2; // found touching without a contact record: gets one
    static constexpr int kRelease = -3;      // not in contact: gives its record back

    // This step's list from the broad phase's candidates (rebuilt: whether it rebuilt them this
    // step) and the walls' neighbours (tight boxes within margin [length] of the plane, on an
    // interacting side), less the pairs with no body of this rank's (own: serial by default). True if
    // the pairs were listed anew; false if last step's are this step's already (same candidates,
    // same wall pairs), which leaves them untouched.
    bool update(const std::vector<CandidatePair>& candidates, bool rebuilt, Real margin,
                const BodyRegistry& bodies, const std::vector<Aabb>& boxes, bool withLawState,
                const Ownership& own = Ownership());

    std::vector<EnginePair>& pairs() { return pairs_; }
    const std::vector<EnginePair>& pairs() const { return pairs_; }
    // The contact records, pair i's at pairs()[i].contact (unused entries in between).
    std::vector<EngineContact>& contacts() { return contacts_; }
    const std::vector<EngineContact>& contacts() const { return contacts_; }
    // Beside contacts(), same index, when the law keeps a state (EngineParams::hasLawState); else empty.
    std::vector<ContactLawState>& lawStates() { return lawState_; }
    const std::vector<ContactLawState>& lawStates() const { return lawState_; }

    // Acts on live (per pair, as above): each kRelease gives its record back (live -1), then each
    // kNeedsContact gets a fresh one (its normal the pair's; live its index), listed in pending in
    // pair order. Allocates nothing once the pool has grown to the most contacts of a step.
    void assignContacts(std::vector<int>& live, std::vector<int>& pending, bool withLawState);

    // Takes a restored list (sorted by key; contact indices into contacts, law states beside them or
    // empty); the next update merges from it.
    void restore(std::vector<EnginePair>&& pairs, std::vector<EngineContact>&& contacts,
                 std::vector<ContactLawState>&& lawStates);
    // The next update lists the pairs anew even if the candidates did not change.
    void invalidate() { valid_ = false; }

    // Bytes of the pairs, the contact records and law states, the merge's identities.
    void addMemoryUse(MemoryUse& out) const {
        out.emplace_back("pairs: records", bytesOf(pairs_));
        out.emplace_back("pairs: contacts", bytesOf(contacts_) + bytesOf(free_) + bytesOf(dest_));
        out.emplace_back("pairs: law states", bytesOf(lawState_));
        out.emplace_back("pairs: identities (merge)",
                         bytesOf(wallIds_) + bytesOf(wallKeys_) + bytesOf(lastWallKeys_));
    }

  private:
    // A pair's identity in functor order (EnginePair's first fields): what the merge places.
    struct PairIdentity {
        int b1, b2;
        Eigen::Vector3i cellDist;
        long long key() const { return pairKey(b1, b2); }
    };
    void findWallPairs(Real margin, const BodyRegistry& bodies, const std::vector<Aabb>& boxes,
                       const Ownership& own);
    void merge(const std::vector<CandidatePair>& candidates, const EngineBodies& bodies, bool withLawState,
               const Ownership& own);
    // The records moved into the order of the pairs that hold them, the free ones after them (and
    // listed in free_, taken from the lowest).
    void sortContacts(bool withLawState);
    int takeContact(bool withLawState);

    std::vector<EnginePair> pairs_;
    std::vector<EngineContact> contacts_;
    std::vector<ContactLawState> lawState_;
    std::vector<int> free_; // entries of contacts_ held by no pair
    std::vector<int> dest_; // sortContacts: per entry, where it goes
    std::vector<PairIdentity> wallIds_;
    std::vector<long long> wallKeys_, lastWallKeys_;
    bool valid_ = false; // pairs_ matches the broad phase's current list and the wall pairs
};

} // namespace pe
