#pragma once
// Ownership: which bodies this process owns, when a scene is split over processes (YADE's yade.mpy).
//
// Under mpy each process (rank) holds the bodies of its subdomain and mirrors of other ranks' bodies
// near it, whose states mpy copies in every step; rank 0 (mpy's master) holds the boundaries
// (walls, facets) and sums the forces the workers send it for them. The engine then follows only
// the pairs with a body of its own (a pair of two mirrors is their owners' business), writes forces
// only to its own bodies and, on a worker, to rank 0's (mpy sends those to the master), and a pair
// across two workers is computed on both, identically, so no contact state travels. Read-outs count
// a pair on one rank only (counts()) and a particle's side of a contact on its owner's rank
// (local()), so sums over the ranks count everything once.
//
// Without owners (serial, the default) every body is local and every pair counts: the serial path.
#include "engine/EngineContact.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pe {

class Ownership {
  public:
    Ownership() = default;
    // owners: per slot, the rank that owns the body (YADE's Body.subdomain), >= 0; rank: this
    // process's, >= 0. std::invalid_argument naming a negative value.
    Ownership(int rank, std::vector<int> owners) : rank_(rank), owner_(std::move(owners)) {
        if (rank < 0)
            throw std::invalid_argument("ownership: rank = " + std::to_string(rank) + " must be >= 0");
        for (std::size_t s = 0; s < owner_.size(); ++s)
            if (owner_[s] < 0)
                throw std::invalid_argument("ownership: slot " + std::to_string(s) + " has owner " +
                                            std::to_string(owner_[s]) + ", must be >= 0");
        distributed_ = true;
    }

    bool distributed() const { return distributed_; }
    int rank() const { return rank_; }
    // Slots covered: a distributed engine must have an owner for each of its slots.
    std::size_t size() const { return owner_.size(); }
    int owner(int slot) const { return distributed_ ? owner_[slot] : rank_; }

    // This rank owns the body: its pairs are computed here, its forces written, its side of a contact
    // counted.
    bool local(int slot) const { return !distributed_ || owner_[slot] == rank_; }
    // The body's forces are written to YADE here: its own, and on a worker rank 0's, which mpy sends
    // to the master (isendRecvForces) for it to add up.
    bool takesForces(int slot) const { return local(slot) || (rank_ != 0 && owner_[slot] == 0); }
    // The pair is followed here: on a worker, it has a body of the worker's; on rank 0 both bodies are
    // rank 0's (a pair of its wall and a worker's body is that worker's, and the master keeps no
    // up-to-date state of the workers' bodies anyway).
    bool follows(int b1, int b2) const {
        if (!distributed_ || rank_ != 0) return local(b1) || local(b2);
        return owner_[b1] == 0 && owner_[b2] == 0;
    }
    // The rank that counts a pair in read-outs: the lower owner of two workers' bodies, the worker of a
    // pair with a rank-0 body (only that worker computes it), rank 0 for two rank-0 bodies.
    int countingRank(int b1, int b2) const {
        const int o1 = owner(b1), o2 = owner(b2);
        if (o1 == 0 || o2 == 0) return std::max(o1, o2);
        return std::min(o1, o2);
    }
    bool counts(const EnginePair& p) const { return !distributed_ || countingRank(p.b1, p.b2) == rank_; }
    // A followed pair that another worker computes as well (two workers' bodies): the redundant work
    // of the decomposition.
    bool crossRank(const EnginePair& p) const {
        if (!distributed_) return false;
        const int o1 = owner_[p.b1], o2 = owner_[p.b2];
        return o1 != o2 && o1 != 0 && o2 != 0;
    }

  private:
    int rank_ = 0;
    std::vector<int> owner_;
    bool distributed_ = false;
};

} // namespace pe
