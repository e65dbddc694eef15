#pragma once
// One pair the engine follows: a candidate of the broad phase (or a particle near a wall), in contact
// or not. Kept from step to step, sorted by (slot1, slot2), so that a pair finds its warm-start normal
// and shear history again by a merge, not a hash look-up.
#include "geom/FacetContacts.hpp"
#include "geom/ScGeom.hpp"
#include "law/FrictPhys.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "law/MindlinPhys.hpp"
#include "law/RollingResistance.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace pe {

// The identity of the pair of slots (b1, b2), independent of their order: sorts pairs by lower slot.
inline long long pairKey(int b1, int b2) {
    return (long long)std::min(b1, b2) << 32 | (unsigned)std::max(b1, b2);
}

struct EngineContact {
    // Slots in functor order: body 1 is the boundary (wall, box, sphere, facet) when there is one,
    // as in YADE's Ig2_Wall_Sphere & co.; for two poly-ellipsoids the lower slot.
    int b1 = -1, b2 = -1;
    Eigen::Vector3i cellDist = Eigen::Vector3i::Zero(); // body 2 taken at pos2 + hSize * cellDist
    bool real = false;                                  // in contact this step (forces applied)
    bool hasNormal = false;                             // geom.normal holds a warm start from an earlier step
    bool sphereLike = false; // both bodies spheres: YADE's sphere kinematics and torque arms
    bool created = false;    // became a contact this step
    FacetFeature feature;    // facet contacts: the triangle feature touched (face, edge, vertex)
    // A pair proved apart by a gap g sleeps while its two bodies' travel since then (BodyPoses::travel,
    // summed) stays below the gap: it is evaluated again once travel1 + travel2 reaches skipUntil
    // (travel at the proof plus the gap, less a rounding margin). -1: evaluated every step.
    Real skipUntil = -1;
    ScGeom geom;    // this step's geometry (normal 1 -> 2)
    FrictPhys phys; // stiffnesses and shear history; meaningful while real
    // This step's forces and torques are the engine's pairForces(), not kept here: a record is read
    // and written at every step, and 72 bytes less of it is that much less memory traffic.

    // The pair's identity, independent of functor order.
    long long key() const { return pairKey(b1, b2); }
};

// What the optional laws keep per contact. The engine holds these in an array beside its pairs (same
// order) only when a scene selects the Mindlin law or rolling resistance, so that the default
// EngineContact stays as small as it was. Meaningful while the pair is real.
struct ContactLawState {
    MindlinPhys mindlin;       // law Mindlin: the Hertz-Mindlin state (FrictPhys mirrors its forces)
    RollingResistance rolling; // krot or ktwist > 0: bending and twisting moments
};

} // namespace pe
