#pragma once
// What the engine keeps of a pair it follows, in two parts. Every candidate of the broad phase (or
// particle near a wall) has an EnginePair: its identity, flags and warm-start normal, all that a pair
// not in contact needs for its next step. Only a pair in contact (or one that was last step) has an
// EngineContact as well: its geometry, stiffnesses and shear history. In a dense packing a particle
// has four or five times as many candidates as contacts, so the full record for each candidate was
// most of the engine's memory. Pairs are kept from step to step, sorted by (slot1, slot2), so that a
// pair finds its history again by a merge, not a hash look-up.
#include "geom/FacetContacts.hpp"
#include "geom/ScGeom.hpp"
#include "law/FrictPhys.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "law/MindlinPhys.hpp"
#include "law/RollingResistance.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>

namespace pe {

// The identity of the pair of slots (b1, b2), independent of their order: sorts pairs by lower slot.
inline long long pairKey(int b1, int b2) {
    return (long long)std::min(b1, b2) << 32 | (unsigned)std::max(b1, b2);
}

struct EnginePair {
    // Slots in functor order: body 1 is the boundary (wall, box, sphere, facet) when there is one,
    // as in YADE's Ig2_Wall_Sphere & co.; for two poly-ellipsoids the lower slot.
    int b1 = -1, b2 = -1;
    Eigen::Vector3i cellDist = Eigen::Vector3i::Zero(); // body 2 taken at pos2 + hSize * cellDist
    int contact = -1;        // index of its EngineContact (PairList::contacts()); >= 0 whenever real
    bool real = false;       // in contact this step (forces applied)
    bool hasNormal = false;  // normal holds a warm start from an earlier step
    bool sphereLike = false; // both bodies spheres: YADE's sphere kinematics and torque arms
    bool created = false;    // became a contact this step
    // An angular particle's pair: the support vertices (body 1's along the normal, body 2's against
    // it; a wall pair: the particle's lowest in [0]) the polytope solvers start from with the normal;
    // -1: none. (Vertex counts fit: OctahedronMesh's largest level has 1026.)
    std::array<std::int16_t, 2> warmVertex = {-1, -1};
    // A pair proved apart by a gap g sleeps while its two bodies' travel since then (BodyPoses::travel,
    // summed) stays below the gap: it is evaluated again once travel1 + travel2 reaches skipUntil
    // (travel at the proof plus the gap, less a rounding margin). -1: evaluated every step.
    Real skipUntil = -1;
    // The last geometry's normal (1 -> 2), which the narrow phase starts from; its contact's
    // geom.normal is the same while it has one.
    Vector3r normal = Vector3r::UnitX();

    // The pair's identity, independent of functor order.
    long long key() const { return pairKey(b1, b2); }
};

// The state of a pair in contact. This step's forces and torques are the engine's pairForces(),
// kept in a compact array of their own that the per-body sums read.
struct EngineContact {
    FacetFeature feature; // facet contacts: the triangle feature touched (face, edge, vertex)
    ScGeom geom;          // this step's geometry (normal 1 -> 2)
    FrictPhys phys;       // stiffnesses and shear history
};

// What the optional laws keep per contact. The engine holds these in an array beside its contacts
// (same index) only when a scene selects the Mindlin law or rolling resistance, so that the default
// EngineContact stays as small as it was.
struct ContactLawState {
    MindlinPhys mindlin;       // law Mindlin: the Hertz-Mindlin state (FrictPhys mirrors its forces)
    RollingResistance rolling; // krot or ktwist > 0: bending and twisting moments
};

} // namespace pe
