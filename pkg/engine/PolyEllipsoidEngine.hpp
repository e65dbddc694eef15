#pragma once
// PolyEllipsoidEngine: one DEM step of every contact that involves a poly-ellipsoid.
//
// The host (YADE, through the Python package) copies body states in (setState), calls step(dt), and
// reads forces and torques out (force(slot), torque(slot)); it integrates the motion itself.
// Each step: shape-frame poses -> exact tight AABBs -> broad phase (Verlet margin, periodic cell) ->
// narrow phase per pair, warm-started from the pair's last normal -> Ip2 for new contacts -> Law2
// (EngineParams.law; optional rolling resistance).
// The loops over bodies and pairs run on the engine's worker threads (engine/WorkerPool.hpp), in
// chunks that any thread may take; each pair writes only its own record, and each body sums its
// pairs' forces in pair order afterwards, so results depend on the inputs alone, not on the thread
// count.
// Boundaries (YADE spheres, boxes, facets, walls) only meet poly-ellipsoids here: pairs of two
// boundaries are YADE's business and skipped.
// Each phase of step() is a room of its own: BodyRegistry (bodies and their checks), BodyPoses
// (poses and boxes), BroadPhase, PairList (the followed pairs and their history), ContactModel
// (narrow phase, Ip2, Law2), MeshContacts (the mesh-duplicate rule), ForceSums (per-body sums),
// MembraneLoads (PFacet forces on nodes, pressure), EngineThreads (the worker pool); this class
// holds them and runs them in order.
#include "base/Types.hpp"
#include "engine/BodyPoses.hpp"
#include "engine/BodyRegistry.hpp"
#include "engine/BroadPhase.hpp"
#include "engine/ContactModel.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "engine/EngineParams.hpp"
#include "engine/EngineSheet.hpp"
#include "engine/EngineThreads.hpp"
#include "engine/ForceSums.hpp"
#include "engine/MembraneLoads.hpp"
#include "engine/MemoryUse.hpp"
#include "engine/MeshContacts.hpp"
#include "engine/Ownership.hpp"
#include "engine/PairList.hpp"
#include "engine/PeriodicCell.hpp"
#include "law/ContactForces.hpp"
#include "law/FrictMat.hpp"
#include "shape/PolyEllipsoid.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace pe {

// This engine object's own from its construction, and those of the engine it adopted its contacts
// from (adoptContacts): a run's counters go on through a change of its bodies. A restored state's
// earlier steps are not counted.
struct EngineCounters {
    long steps = 0;
    long pairsTested =
        0;             // pairs evaluated (a pair that becomes a contact twice: warm, then cold), cumulative
    long contacts = 0; // contacts at the last step
    long newContacts = 0;  // cumulative
    long pairsAsleep = 0;  // of pairsTested, those not solved as they were asleep, cumulative
    long nonConverged = 0; // narrow-phase calls that reported no convergence, cumulative
    long broadRebuilds = 0;
    // Wall time of step()'s phases, cumulative [s]: states checked, poses and boxes; broad phase and
    // pair list; the pairs' geometry and laws (the parallel loop); the sums per body.
    double posesSeconds = 0, broadSeconds = 0, pairsSeconds = 0, sumsSeconds = 0;
};

class PolyEllipsoidEngine {
  public:
    explicit PolyEllipsoidEngine(const EngineParams& p = EngineParams());

    // Room for n bodies in all before they are added (set-up of a large scene: each per-slot array
    // allocated once); std::invalid_argument if n < 0.
    void reserve(int n) { registry_.reserve(n); }
    // Set-up, before the first step. Each returns the body's slot. ids are YADE ids, kept for output.
    // checked (std::invalid_argument naming the value)
    int addMaterial(const FrictMat& m) { return registry_.addMaterial(m); }
    int addPolyEllipsoid(int id, const PolyEllipsoid& shape, int material, Real mass) {
        return registry_.addPolyEllipsoid(id, shape, material, mass);
    }
    // An angular poly-ellipsoid (mass [mass]). Refused (std::invalid_argument naming the body) under
    // the Mindlin law, whose Hertz stiffness needs the curvature a flat face has not.
    int addAngularPolyEllipsoid(int id, const AngularPolyEllipsoid& shape, int material, Real mass) {
        if (params_.law == ContactLaw::Mindlin)
            throw std::invalid_argument(
                "angular poly-ellipsoid " + std::to_string(id) +
                ": law 'Mindlin' is not defined for angular particles (Hertz needs the surfaces' "
                "curvature, a flat face has none): use law 'CundallStrack'");
        return registry_.addAngularPolyEllipsoid(id, shape, material, mass);
    }
    int addSphere(int id, Real radius, int material, Real mass) {
        return registry_.addSphere(id, radius, material, mass);
    }
    int addBox(int id, const Vector3r& extents, int material) {
        return registry_.addBox(id, extents, material);
    }
    // Vertices in the facet body's frame (YADE Facet.vertices), radius > 0 for a PFacet [length].
    int addFacet(int id, const std::array<Vector3r, 3>& vertices, Real radius, int material) {
        return registry_.addFacet(id, vertices, radius, material);
    }
    int addWall(int id, int axis, int sense, int material) {
        return registry_.addWall(id, axis, sense, material);
    }
    // A membrane: GridNodes (state only; mass [mass]), then PFacets spanned by three node slots, their
    // triangle swept by radius [length]. A PFacet's forces go to its nodes (engine/Membrane.hpp).
    int addNode(int id, Real mass) { return registry_.addNode(id, mass); }
    int addPFacet(int id, const std::array<int, 3>& nodeSlots, Real radius, int material) {
        return registry_.addPFacet(id, nodeSlots, radius, material);
    }
    // A pressure [force/length^2] on the given PFacet slots, along each one's inward normal: inward
    // meaning towards the axis through axisPoint along axisDir when the next step starts, and from then
    // on the side of the facet's own current normal. Replaces any earlier pressure; an empty list
    // removes it.
    void setMembranePressure(const std::vector<int>& pfacetSlots, Real pressure, const Vector3r& axisPoint,
                             const Vector3r& axisDir) {
        membrane_.setPressure(pfacetSlots, pressure, axisPoint, axisDir, registry_.bodies());
    }

    // The engine's own membrane (engine/EngineSheet.hpp): an ElasticSheet whose nodes and triangles
    // take the slots after every body added so far (add no body after it), the triangles swept by
    // radius [length] and meeting the particles with material's properties, their ids firstId + t,
    // the nodes' firstId + numTriangles + i (firstId above every YADE id); clamps: (node, wall slot)
    // pairs, each such node fixed and moved along the wall's axis as the wall moves. The sheet is
    // shared: the caller sets its pressure, damping, fixed nodes and velocities, reads it, and may
    // attach it to the next engine of a rebind. Each step integrates it once, after the contact
    // forces. Throws std::invalid_argument naming a wrong value.
    void attachSheet(std::shared_ptr<ElasticSheet> sheet, Real radius, int material, int firstId,
                     const std::vector<std::array<int, 2>>& clamps) {
        sheet_.attach(std::move(sheet), radius, material, firstId, clamps, registry_);
    }
    const EngineSheet& sheet() const { return sheet_; }
    // Slots of YADE bodies are below this (the sheet's from here on): all slots without a sheet.
    int yadeSlots() const { return sheet_.attached() ? sheet_.firstSlot() : registry_.bodies().size(); }

    // States: pos = YADE State.pos (a poly-ellipsoid's centroid), ori = State.ori (its principal
    // frame), vel, angVel.
    void setState(int slot, const BodyState& s) { registry_.setState(slot, s); }
    // A periodic cell (nullptr: none). Periodic images move at velGrad * prevHSize * cellDist
    // relative to their body, with prevHSize the cell of the previous step (YADE's Cell.prevHSize:
    // the velocity gradient acted on it to make this step's cell).
    void setCell(const Matrix3r* hSize, const Matrix3r& velGrad = Matrix3r::Zero(),
                 const Matrix3r* prevHSize = nullptr);

    // A scene split over processes (yade.mpy; engine/Ownership.hpp): owners holds, per slot, the rank
    // that owns the body (Body.subdomain), rank is this process's. From the next step on, only pairs
    // with a body of this rank's are followed, and loadedSlots() lists only the bodies this rank
    // writes forces to. Set after every body is added (a new core per body set); std::invalid_argument
    // if owners does not cover the bodies, an engine sheet is attached, or a rank is negative.
    void setOwnership(int rank, std::vector<int> owners);
    const Ownership& ownership() const { return ownership_; }

    void step(Real dt);
    // Threads from the next step on; 0 = OpenMP's default (std::invalid_argument if < 0, as
    // EngineParams::threads in the constructor).
    void setThreads(int threads);

    // Per slot, after step: the sums over this step's contacts [force], [force*length] (zero before
    // this engine's first step).
    const Vector3r& force(int slot) const { return summed(sums_.forces(), slot); }
    const Vector3r& torque(int slot) const { return summed(sums_.torques(), slot); }
    // Slots that got any force this step (what the host must write back), ascending.
    const std::vector<int>& loadedSlots() const { return sums_.loaded(); }

    const EngineBodies& bodies() const { return registry_.bodies(); }
    // The last step's poses, tight boxes and triangles (BodyPoses), per slot.
    const BodyPoses& poses() const { return poses_; }
    const std::vector<EnginePair>& pairs() const { return pairList_.pairs(); }
    // Pair i's contact record: geometry, stiffnesses, shear history (pairs()[i].contact >= 0, as it
    // is whenever pairs()[i].real; std::out_of_range otherwise).
    const EngineContact& contactOf(std::size_t i) const { return pairList_.contacts().at(recordOf(i)); }
    // The optional laws' states by contact record (as contactOf), when params().hasLawState(); else
    // empty.
    const std::vector<ContactLawState>& lawStates() const { return pairList_.lawStates(); }
    // Pair i's optional laws' state, when params().hasLawState() (std::out_of_range otherwise).
    const ContactLawState& lawStateOf(std::size_t i) const { return pairList_.lawStates().at(recordOf(i)); }
    // Pair i's forces and torques of the last step (zero unless real, and after a restored state
    // until its first step).
    const ContactForces& pairForces(std::size_t i) const {
        static const ContactForces zero;
        if (!(i < pairs().size() && pairs()[i].real && pairLive_.size() == pairs().size())) return zero;
        const int k = pairs()[i].contact;
        return k >= 0 && std::size_t(k) < pairSum_.size() ? pairSum_[k] : zero;
    }
    const EngineCounters& counters() const { return counters_; }
    const BroadPhase& broadPhase() const { return broad_; }
    const EngineParams& params() const { return params_; }
    const PeriodicCell* cell() const { return hasCell_ ? &cell_ : nullptr; }
    // Shape-frame pose of a poly-ellipsoid slot (geometric centre, shape -> global, centroid).
    Pose poseOf(int slot) const { return pe::poseOf(registry_.bodies(), slot); }
    // Smallest least semi-axis (or sphere radius) of the particles [length]: sets the Verlet margin.
    Real smallestSize() const { return registry_.smallestSize(); }

    // What the engine's containers hold [bytes], by structure (capacity, not size: what the
    // process keeps), for the benchmarks' memory per particle.
    MemoryUse memoryUse() const;

    // The contact state a resumed run needs (shear history, normals, stiffnesses) as text with every
    // number exact (hexadecimal floating point). fromText throws std::invalid_argument on a corrupt or
    // mismatched state, naming what is wrong, and leaves the engine untouched.
    std::string stateToText() const;
    void stateFromText(const std::string& text);

    // The bodies of the scene changed (added, erased, materials changed): this engine, set up afresh
    // for the new body set and not stepped yet, takes over from `from` every pair whose two bodies it
    // still has, matched by YADE id (same kind), with all of the pair's state: shear history,
    // normal, stiffnesses, the optional laws' state, warm start, last forces. Pairs with a body in
    // goneIds (YADE ids erased since `from` was set up, even if an id now holds a new body) or no
    // longer here are dropped. The first step then merges them as between two ordinary steps (the
    // broad phase is made afresh there, as after a checkpoint), so a refresh that changes nothing
    // changes no bit. With refreshFriction, each adopted pair's tan(phi) is made again from this
    // engine's materials as Ip2 makes it (FrictPhys, and MindlinPhys under the Mindlin law), nothing
    // else of it: YADE keeps a live interaction's stiffnesses when a material changes. The counters,
    // the step count and a membrane's inward senses carry on. Throws std::invalid_argument for
    // another law or duplicate ids, std::logic_error if this engine stepped already or a remap would
    // put two poly-ellipsoids of a pair in the other order; on a throw nothing is changed.
    void adoptContacts(const PolyEllipsoidEngine& from, bool refreshFriction,
                       const std::vector<int>& goneIds = {});

  private:
    // On the first step and whenever bodies were added: their roles, and a broad phase made afresh.
    void setUp();
    // The pairs' records were made anew: what was derived from the old list is made again.
    void pairsChanged();
    [[noreturn]] void throwNotFinite() const;
    int recordOf(std::size_t i) const {
        const int k = pairs().at(i).contact;
        if (k < 0) throw std::out_of_range("pair " + std::to_string(i) + " has no contact record");
        return k;
    }
    static const Vector3r& summed(const std::vector<Vector3r>& v, int slot) {
        static const Vector3r zero = Vector3r::Zero();
        return slot < int(v.size()) ? v[slot] : zero;
    }

    EngineParams params_;
    BodyRegistry registry_;
    BodyPoses poses_;
    BroadPhase broad_;
    bool hasCell_ = false;
    PeriodicCell cell_;
    Matrix3r velGrad_ = Matrix3r::Zero();
    Matrix3r prevHSize_ = Matrix3r::Identity();
    PairList pairList_;
    ContactModel model_;
    std::vector<ContactForces> pairSum_; // per contact record, this step: its forces (zero unless real)
    std::vector<int> pairLive_;          // per pair, this step: its record if in contact, else -1
    MeshContacts mesh_;
    ForceSums sums_;
    MembraneLoads membrane_;
    EngineSheet sheet_;
    EngineCounters counters_;
    Ownership ownership_;
    std::vector<char> writes_; // per slot, under an ownership: its forces are written back
    bool setUp_ = false;       // the roles and the broad phase were set up for these bodies (setUp)
    long stepsBefore_ = 0;     // steps of the run before this engine's (a restored state's), for stateToText
    EngineThreads threads_;
};

} // namespace pe
