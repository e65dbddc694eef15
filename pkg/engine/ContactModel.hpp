#pragma once
// ContactModel: what happens to each followed pair in a step, given where the bodies are. The
// narrow phase by the kinds of the two bodies (Ig2_<Shape>_PolyEllipsoid_ScGeom, warm-started from
// the pair's last normal), a new contact's physics from the materials (Ip2_FrictMat_FrictMat_FrictPhys,
// or _MindlinPhys with Hertz radii from the local curvatures), then the law (Law2_ScGeom_FrictPhys_
// CundallStrack or Law2_ScGeom_MindlinPhys_Mindlin, optional rolling resistance). Each pair writes
// only its own records, so the pairs are shared out between threads in any way. A pair without a
// contact record (engine/EngineContact.hpp) that is found touching is evaluated again once it has
// one, from the same inputs: the same bits as if it had had one all along.
#include "base/Types.hpp"
#include "engine/BodyPoses.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "engine/EngineParams.hpp"
#include "engine/EngineThreads.hpp"
#include "engine/PairList.hpp"
#include "engine/PeriodicCell.hpp"
#include "engine/WorkerPool.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "law/ContactForces.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "law/ShearKinematics.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace pe {

// What the contact model reads of this step's scene.
struct ContactScene {
    const EngineBodies& bodies;
    const BodyPoses& poses;
    const PeriodicCell* cell; // nullptr: none
    // Periodic only: an image moves at velGrad * prevHSize * cellDist relative to its body.
    const Matrix3r& velGrad;
    const Matrix3r& prevHSize;
};

// This step's counts over the pairs.
struct ContactCounts {
    long nonConverged = 0; // narrow-phase calls that reported no convergence
    long contacts = 0;     // pairs in contact
    long created = 0;      // of which became contacts this step
    long asleep = 0;       // pairs not solved: asleep (EngineContact::skipUntil)
};

class ContactModel {
  public:
    explicit ContactModel(const EngineParams& p);

    // Every pair's geometry and law for a step of dt [time], on the pool's threads: the pairs and
    // their contact records (and law states, beside them when the law keeps one) updated, records
    // given to the pairs that became contacts and taken from those that stopped, each contact's
    // forces in forces[k] (k its record's index; sized to the records) and live[i] = pair i's
    // record index if it is in contact, else -1.
    ContactCounts evaluate(PairList& list, const ContactScene& scene, Real dt,
                           std::vector<ContactForces>& forces, std::vector<int>& live, WorkerPool* pool);

  private:
    // warmTouching: this step's warm-started narrow phase of the pair found it touching already
    // (which, for a pair that is then solved again cold, need not be done twice).
    void evaluate(EnginePair& p, EngineContact& c, ContactLawState* ls, const ContactScene& scene, Real dt,
                  ContactForces& forces, bool warmTouching = false) const;
    // The narrow phase into geom (feature: a facet's feature touched; warmVertex: an angular pair's
    // support vertices, for the pair to keep when its caller does): true if the pair overlaps
    // (converged, depth >= 0). Reads the pair's warm start, writes nothing of the pair.
    bool geometry(const EnginePair& p, ScGeom& geom, FacetFeature& feature,
                  std::array<std::int16_t, 2>& warmVertex, const ContactScene& scene) const;
    // The same for a pair whose body 2 is an angular particle.
    bool angularGeometry(const EnginePair& p, const Pose& p2, ScGeom& geom, FacetFeature& feature,
                         std::array<std::int16_t, 2>& warmVertex, const ContactScene& scene) const;
    // A new contact's physics from the materials (and the law state's, when the law keeps one).
    void makePhysics(const EnginePair& p, EngineContact& c, ContactLawState* ls,
                     const ContactScene& scene) const;
    // The Hertz radii of the two surfaces where they touch [length] (+inf where flat).
    void hertzRadii(const EnginePair& p, const EngineContact& c, const ContactScene& scene, Real& r1,
                    Real& r2) const;
    BodyVelocity velocityOf(int slot, const Vector3r& point, const ContactScene& scene) const;

    // The contact settings of the engine's parameters (its thread count is not read here).
    EngineParams params_;
    Ig2Params ig2Radii_; // params_.ig2 with wantRadii: for pairs that may become Mindlin contacts
    Law2_ScGeom_FrictPhys_CundallStrack lawSpheres_, lawShapes_;
    std::vector<ThreadCounts> counts_; // per thread, of evaluate's loops
    std::vector<int> pending_;         // pairs found touching without a record, in pair order
};

} // namespace pe
