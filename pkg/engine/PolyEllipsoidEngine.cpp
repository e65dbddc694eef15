#include "engine/PolyEllipsoidEngine.hpp"

#include "engine/WallClock.hpp"

#include <cmath>
#include <stdexcept>

namespace pe {

namespace {
const EngineParams& checked(const EngineParams& p) {
    checkEngineParams(p);
    return p;
}
} // namespace

PolyEllipsoidEngine::PolyEllipsoidEngine(const EngineParams& p) : params_(checked(p)), model_(p) {}

void PolyEllipsoidEngine::setCell(const Matrix3r* hSize, const Matrix3r& velGrad, const Matrix3r* prevHSize) {
    const bool had = hasCell_;
    hasCell_ = hSize != nullptr;
    if (hasCell_) {
        cell_ = PeriodicCell(*hSize);
        velGrad_ = velGrad;
        prevHSize_ = prevHSize ? *prevHSize : *hSize;
    }
    if (had != hasCell_) broad_.setPeriodic(hasCell_ ? &cell_ : nullptr);
}

void PolyEllipsoidEngine::setThreads(int threads) {
    checkThreads(threads);
    params_.threads = threads;
}

void PolyEllipsoidEngine::setOwnership(int rank, std::vector<int> owners) {
    if (sheet_.attached())
        throw std::invalid_argument(
            "ownership: the engine's own membrane (sheet) cannot be split over processes");
    if (int(owners.size()) != registry_.bodies().size())
        throw std::invalid_argument("ownership: " + std::to_string(owners.size()) + " owners for " +
                                    std::to_string(registry_.bodies().size()) + " bodies");
    Ownership own(rank, std::move(owners)); // checks the values before anything changes
    ownership_ = std::move(own);
    writes_.assign(ownership_.size(), 0);
    for (int s = 0; s < int(ownership_.size()); ++s)
        writes_[s] = ownership_.takesForces(s);
    pairList_.invalidate();
    pairsChanged();
}

void PolyEllipsoidEngine::setUp() {
    registry_.sortRoles();
    const Real size = registry_.smallestSize();
    BroadPhase::Params bp;
    bp.verletDist = std::isfinite(size) ? params_.verletFraction * size : 0;
    broad_ = BroadPhase(bp);
    broad_.setPeriodic(hasCell_ ? &cell_ : nullptr);
    pairList_.invalidate();
    pairsChanged();
    setUp_ = true;
}

void PolyEllipsoidEngine::pairsChanged() {
    sums_.invalidate();
    membrane_.invalidate();
}

MemoryUse PolyEllipsoidEngine::memoryUse() const {
    MemoryUse out;
    registry_.addMemoryUse(out);
    poses_.addMemoryUse(out);
    broad_.addMemoryUse(out);
    pairList_.addMemoryUse(out);
    out.emplace_back("pairs: forces", bytesOf(pairSum_) + bytesOf(pairLive_));
    sums_.addMemoryUse(out);
    return out;
}

void PolyEllipsoidEngine::throwNotFinite() const {
    const EngineBodies& b = registry_.bodies();
    for (int s = 0; s < b.size(); ++s)
        if (!isFinite(b.state[s]))
            throw std::invalid_argument("body " + std::to_string(b.yadeId[s]) +
                                        ": state is not finite (NaN or inf)");
    throw std::logic_error("engine: a state was seen not finite, but none is");
}

void PolyEllipsoidEngine::step(Real dt) {
    const auto t0 = WallClock::now();
    if (!(std::isfinite(dt) && dt > 0))
        throw std::invalid_argument("dt = " + std::to_string(dt) + " must be > 0");
    if (!setUp_ || !registry_.rolesCurrent()) setUp();
    if (ownership_.distributed() && int(ownership_.size()) != registry_.bodies().size())
        throw std::logic_error("engine: bodies were added after setOwnership (" +
                               std::to_string(ownership_.size()) + " owners, " +
                               std::to_string(registry_.bodies().size()) + " bodies)");
    WorkerPool* pool = threads_.forStep(params_.threads);
    broad_.setPool(pool);
    const EngineBodies& bodies = registry_.bodies();
    if (sheet_.attached()) sheet_.statesIn(registry_);

    // Where every body is: poses, tight boxes, facets' triangles.
    if (!poses_.update(bodies, pool)) throwNotFinite();
    const auto t1 = WallClock::now();

    // Broad phase, then the pairs to follow, each with its history.
    const std::vector<CandidatePair>& candidates = broad_.update(poses_.boxes(), registry_.inBroad());
    if (broad_.rebuiltLastStep()) ++counters_.broadRebuilds;
    if (pairList_.update(candidates, broad_.rebuiltLastStep(), broad_.params().verletDist, registry_,
                         poses_.boxes(), params_.hasLawState(), ownership_))
        pairsChanged();
    const int m = int(pairList_.pairs().size());
    const auto t2 = WallClock::now();

    // Narrow phase and law of every pair, then the mesh rule on the facet contacts.
    if (params_.hasLawState() && pairList_.lawStates().size() != pairList_.contacts().size())
        throw std::logic_error("engine: " + std::to_string(pairList_.lawStates().size()) +
                               " law states for " + std::to_string(pairList_.contacts().size()) +
                               " contact records");
    const ContactScene scene{bodies, poses_, cell(), velGrad_, prevHSize_};
    ContactCounts counts = model_.evaluate(pairList_, scene, dt, pairSum_, pairLive_, pool);
    std::vector<EnginePair>& pairs = pairList_.pairs();
    std::vector<EngineContact>& contacts = pairList_.contacts();
    if (registry_.hasFacets())
        mesh_.select(pairs, contacts, bodies, poses_.facets(), pairSum_, pairLive_, counts);
    counters_.pairsTested += m;
    counters_.nonConverged += counts.nonConverged;
    counters_.contacts = counts.contacts;
    counters_.newContacts += counts.created;
    counters_.pairsAsleep += counts.asleep;
    const auto t3 = WallClock::now();

    // Per body: its pairs' forces, a membrane's loads on its nodes; the slots to write back.
    sums_.sum(pairs, pairSum_, pairLive_, bodies, pool);
    membrane_.addLoads(pairs, contacts, pairSum_, bodies, registry_.hasFacets(), poses_.facets(), sums_);
    if (sheet_.attached()) sheet_.step(sums_, dt);
    sums_.listLoaded(ownership_.distributed() ? &writes_ : nullptr);
    ++counters_.steps;
    const auto t4 = WallClock::now();
    counters_.posesSeconds += seconds(t0, t1);
    counters_.broadSeconds += seconds(t1, t2);
    counters_.pairsSeconds += seconds(t2, t3);
    counters_.sumsSeconds += seconds(t3, t4);
}

} // namespace pe
