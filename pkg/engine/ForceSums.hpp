#pragma once
// ForceSums: each body's force and torque of a step, the sum of its pairs' forces in pair order.
// Each body sums its own pairs (an incidence list, a counting sort of the pairs by body, made again
// only when the pair list changed), so the bodies are shared out between threads with nothing
// written twice, and every sum makes the same additions in the same order as a serial sweep over
// the pairs: the bits do not depend on the thread count. Loads that are not a pair's (a membrane's)
// are added afterwards.
#include "base/Types.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "engine/MemoryUse.hpp"
#include "engine/WorkerPool.hpp"
#include "law/ContactForces.hpp"

#include <vector>

namespace pe {

class ForceSums {
  public:
    // Per slot: the sums of this step's pairs that are in contact (live[i] >= 0: pair i's forces
    // are forces[live[i]]). A PFacet's pairs are left out: their forces go to its nodes
    // (MembraneLoads).
    void sum(const std::vector<EnginePair>& pairs, const std::vector<ContactForces>& forces,
             const std::vector<int>& live, const EngineBodies& bodies, WorkerPool* pool);
    // The pair list changed: the next sum makes the incidence again.
    void invalidate() { valid_ = false; }
    // A load that is no pair's, added after sum.
    void addForce(int slot, const Vector3r& f) {
        force_[slot] += f;
        hit_[slot] = 1;
    }
    void addTorque(int slot, const Vector3r& t) {
        torque_[slot] += t;
        hit_[slot] = 1;
    }
    // Lists the slots that got any force this step (after every load is added); with writes (per
    // slot), only those it marks.
    void listLoaded(const std::vector<char>* writes = nullptr);

    const std::vector<Vector3r>& forces() const { return force_; }
    const std::vector<Vector3r>& torques() const { return torque_; }
    const std::vector<int>& loaded() const { return loaded_; }

    // Bytes of the per-body sums and of the incidence (pairs by body).
    void addMemoryUse(MemoryUse& out) const {
        out.emplace_back("force sums: per body",
                         bytesOf(force_) + bytesOf(torque_) + bytesOf(hit_) + bytesOf(loaded_));
        out.emplace_back("force sums: incidence",
                         bytesOf(incStart_) + bytesOf(incEntry_) + bytesOf(blockAt_));
    }

  private:
    void buildIncidence(const std::vector<EnginePair>& pairs, const EngineBodies& bodies, WorkerPool* pool);

    std::vector<Vector3r> force_, torque_;
    std::vector<char> hit_; // per slot: got a force this step
    std::vector<int> loaded_;
    // Per slot, its pairs (entries 2 * pair + side, in pair order) from incStart_[s] to incStart_[s + 1].
    std::vector<int> incStart_, incEntry_;
    std::vector<int> blockAt_; // buildIncidence: per block of pairs and body, count then position
    bool valid_ = false;
};

} // namespace pe
