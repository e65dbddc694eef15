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
#include "engine/BroadPhase.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "engine/PeriodicCell.hpp"
#include "engine/WorkerPool.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"

#include <memory>
#include <string>
#include <vector>

namespace pe {

// The contact law of every contact: Law2_ScGeom_FrictPhys_CundallStrack (linear, the default) or
// Law2_ScGeom_MindlinPhys_Mindlin (Hertz-Mindlin; stiffness from the local curvature radii at the
// contact, fixed when the contact is made).
enum class ContactLaw { CundallStrack = 0, Mindlin = 1 };
const char* contactLawName(ContactLaw law);

struct EngineParams {
    // Verlet margin as a fraction of the smallest particle's least semi-axis [-] (YADE's
    // InsertionSortCollider.verletDist < 0 means the same, as a fraction of the mean radius).
    Real verletFraction = 0.1;
    Ig2Params ig2;
    // CundallStrack only: viscous damping as fractions of critical (0 = off, the default, and then free).
    Real normalDampingRatio = 0;
    Real shearDampingRatio = 0;
    // Keep contacts whose depth went negative, with zero force (YADE's Law2.neverErase).
    bool neverErase = false;
    ContactLaw law = ContactLaw::CundallStrack;
    // Mindlin only: viscous damping as fractions of critical of the tangent stiffnesses (YADE's
    // Ip2_FrictMat_FrictMat_MindlinPhys.betan, betas), 0 = off. CundallStrack uses the ratios above.
    Real betan = 0, betas = 0;
    // Rolling and twisting resistance, either law (law/RollingResistance.hpp, YADE's Ip2_..._MindlinPhys
    // krot, ktwist, eta): stiffnesses [force*length/rad], and the plastic bending limit per unit normal
    // force and mean reference radius [-] (0 = no limit; > 0 needs krot > 0). All 0 = off and free.
    Real krot = 0, ktwist = 0, rollingFriction = 0;
    bool hasRolling() const { return krot > 0 || ktwist > 0; }
    // Whether contacts carry a ContactLawState.
    bool hasLawState() const { return law != ContactLaw::CundallStrack || hasRolling(); }
    // Threads for the loops over bodies and pairs; 0 = OpenMP's default (YADE's -j, OMP_NUM_THREADS).
    int threads = 0;
};

// This engine object's own, from its construction: a restored state's earlier steps are not counted.
struct EngineCounters {
    long steps = 0;
    long pairsTested = 0;     // pairs evaluated (a pair that becomes a contact twice: warm, then cold), cumulative
    long contacts = 0;        // contacts at the last step
    long newContacts = 0;     // cumulative
    long nonConverged = 0;    // narrow-phase calls that reported no convergence, cumulative
    long broadRebuilds = 0;
    // Wall time of step()'s phases, cumulative [s]: states checked, poses and boxes; broad phase and
    // pair list; the pairs' geometry and laws (the parallel loop); the sums per body.
    double posesSeconds = 0, broadSeconds = 0, pairsSeconds = 0, sumsSeconds = 0;
};

class PolyEllipsoidEngine {
  public:
    explicit PolyEllipsoidEngine(const EngineParams& p = EngineParams());

    // Set-up, before the first step. Each returns the body's slot. ids are YADE ids, kept for output.
    int addMaterial(const FrictMat& m);  // checked (std::invalid_argument naming the value)
    int addPolyEllipsoid(int id, const PolyEllipsoid& shape, int material, Real mass);
    int addSphere(int id, Real radius, int material, Real mass);
    int addBox(int id, const Vector3r& extents, int material);
    // Vertices in the facet body's frame (YADE Facet.vertices), radius > 0 for a PFacet [length].
    int addFacet(int id, const std::array<Vector3r, 3>& vertices, Real radius, int material);
    int addWall(int id, int axis, int sense, int material);
    // A membrane: GridNodes (state only; mass [mass]), then PFacets spanned by three node slots, their
    // triangle swept by radius [length]. A PFacet's forces go to its nodes (engine/Membrane.hpp).
    int addNode(int id, Real mass);
    int addPFacet(int id, const std::array<int, 3>& nodeSlots, Real radius, int material);
    // A pressure [force/length^2] on the given PFacet slots, along each one's inward normal: inward
    // meaning towards the axis through axisPoint along axisDir when the next step starts, and from then
    // on the side of the facet's own current normal. Replaces any earlier pressure; an empty list
    // removes it.
    void setMembranePressure(const std::vector<int>& pfacetSlots, Real pressure, const Vector3r& axisPoint,
                             const Vector3r& axisDir);

    // States: pos = YADE State.pos (a poly-ellipsoid's centroid), ori = State.ori (its principal
    // frame), vel, angVel.
    void setState(int slot, const BodyState& s) { bodies_.state[slot] = s; }
    // A periodic cell (nullptr: none). Periodic images move at velGrad * prevHSize * cellDist
    // relative to their body, with prevHSize the cell of the previous step (YADE's Cell.prevHSize:
    // the velocity gradient acted on it to make this step's cell).
    void setCell(const Matrix3r* hSize, const Matrix3r& velGrad = Matrix3r::Zero(),
                 const Matrix3r* prevHSize = nullptr);

    void step(Real dt);
    // Threads from the next step on; 0 = OpenMP's default (std::invalid_argument if < 0, as
    // EngineParams::threads in the constructor).
    void setThreads(int threads);

    // Per slot, after step: the sums over this step's contacts [force], [force*length].
    const Vector3r& force(int slot) const { return force_[slot]; }
    const Vector3r& torque(int slot) const { return torque_[slot]; }
    // Slots that got any force this step (what the host must write back), ascending.
    const std::vector<int>& loadedSlots() const { return loaded_; }

    const EngineBodies& bodies() const { return bodies_; }
    const std::vector<EngineContact>& pairs() const { return pairs_; }
    // Pair i's forces and torques of the last step (zero unless real, and after a restored state
    // until its first step).
    const ContactForces& pairForces(std::size_t i) const {
        static const ContactForces zero;
        return i < pairSum_.size() && pairSum_.size() == pairs_.size() ? pairSum_[i] : zero;
    }
    // Per pair, in the order of pairs(), when params().hasLawState(); empty otherwise.
    const std::vector<ContactLawState>& lawStates() const { return lawState_; }
    const EngineCounters& counters() const { return counters_; }
    const BroadPhase& broadPhase() const { return broad_; }
    const EngineParams& params() const { return params_; }
    const PeriodicCell* cell() const { return hasCell_ ? &cell_ : nullptr; }
    // Shape-frame pose of a poly-ellipsoid slot (geometric centre, shape -> global, centroid).
    Pose poseOf(int slot) const;
    // Smallest least semi-axis (or sphere radius) of the particles [length]: sets the Verlet margin.
    Real smallestSize() const;

    // The contact state a resumed run needs (shear history, normals, stiffnesses) as text with every
    // number exact (hexadecimal floating point). fromText throws std::invalid_argument on a corrupt or
    // mismatched state, naming what is wrong, and leaves the engine untouched.
    std::string stateToText() const;
    void stateFromText(const std::string& text);

  private:
    // Poses and tight boxes of this step's states; false if some state is not finite.
    bool computePosesAndBoxes();
    void poseAndBox(int slot, long& bad);
    // f(lo, hi, t) over chunks of [0, n) on the engine's threads (WorkerPool::forChunks); on the
    // calling thread alone when there is no pool or fewer than `least` items (then the workers cost
    // more than they save).
    template <class F> void forChunks(int n, int least, F&& f) {
        if (!pool_ || n < least) f(0, n, 0);
        else pool_->forChunks(n, 64, f);
    }
    void collectPairs();
    void evaluate(EngineContact& c, ContactLawState* ls, Real dt, ContactForces& forces) const;
    void hertzRadii(const EngineContact& c, Real& r1, Real& r2) const;
    bool geometry(EngineContact& c) const;
    // Drops the duplicate facet contacts of a mesh; contacts and created (this step's counts) drop with them.
    void selectOnMeshes(long& contacts, long& created);
    void accumulate();
    void buildIncidence();
    void addOnNodes(int pfacet, const Vector3r& point, const Vector3r& force, std::vector<char>& hit);
    void applyPressure(std::vector<char>& hit);
    BodyVelocity velocityOf(int slot, const Vector3r& point) const;

    EngineParams params_;
    EngineBodies bodies_;
    BroadPhase broad_;
    bool hasCell_ = false;
    PeriodicCell cell_;
    Matrix3r velGrad_ = Matrix3r::Zero();
    Matrix3r prevHSize_ = Matrix3r::Identity();
    std::vector<Pose> pose_;        // per slot (poly-ellipsoids only)
    std::vector<Aabb> boxes_;       // per slot, tight
    std::vector<char> inBroad_;     // per slot: takes part in the broad phase
    std::vector<EngineContact> pairs_, next_;
    // A pair's identity in functor order (EngineContact's first fields): the merge of a rebuild.
    struct PairIdentity {
        int b1, b2;
        Eigen::Vector3i cellDist;
        long long key() const { return pairKey(b1, b2); }
    };
    std::vector<PairIdentity> wallIds_, nextIds_;
    std::vector<ContactLawState> lawState_, nextLawState_;  // beside pairs_, next_ (hasLawState only)
    Ig2Params ig2Radii_;  // params_.ig2 with wantRadii: for pairs that may become Mindlin contacts
    std::vector<long long> wallKeys_, lastWallKeys_;
    bool pairsValid_ = false;  // pairs_ matches the broad phase's current list and the wall pairs
    std::vector<Vector3r> force_, torque_;
    // Per slot, its pairs (entries 2 * pair + side, in pair order) from incStart_[s] to incStart_[s + 1];
    // pairs whose body 1 is a PFacet, whose forces go to its nodes; valid until pairs_ changes.
    std::vector<int> incStart_, incEntry_, facetPairs_;
    std::vector<int> blockAt_;  // buildIncidence: per block of pairs and body, count then position
    bool incidenceValid_ = false;
    std::vector<char> hit_;  // per slot: got a force this step
    std::vector<ContactForces> pairSum_;  // per pair, this step: its forces (zero unless real)
    std::vector<char> pairReal_;          // per pair, this step: in contact
    std::vector<int> loaded_;
    std::vector<int> walls_, particles_;
    std::vector<Facet> facetGlobal_;  // per slot: a facet's triangle in global coordinates
    bool hasFacets_ = false;
    // Membrane pressure: facets, their outward sense (0 until the first step fixes it), the axis.
    std::vector<int> pressureFacets_;
    std::vector<int> pressureSense_;
    Real pressure_ = 0;
    Vector3r pressureAxisPoint_ = Vector3r::Zero(), pressureAxisDir_ = Vector3r::UnitZ();
    EngineCounters counters_;
    long stepsBefore_ = 0;     // steps of the run before this engine's (a restored state's), for stateToText
    std::unique_ptr<WorkerPool> pool_;  // threads > 1 only
    // One thread's counts in a loop, a cache line each (no line written by two threads).
    struct alignas(64) PerThread {
        long count = 0, contacts = 0, created = 0;
    };
    std::vector<PerThread> perThread_;
    // perThread_ zeroed, one entry per thread of this step.
    std::vector<PerThread>& clearedPerThread() {
        perThread_.assign(pool_ ? pool_->size() : 1, PerThread{});
        return perThread_;
    }
    Law2_ScGeom_FrictPhys_CundallStrack lawSpheres_, lawShapes_;
};

} // namespace pe
