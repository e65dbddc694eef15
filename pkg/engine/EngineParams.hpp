#pragma once
// EngineParams: what a script chooses for the engine's contacts (margin, geometry solver, law,
// damping, rolling resistance) and its thread count, with the checks that refuse a bad choice by
// name when the engine is made.
#include "base/Types.hpp"
#include "geom/ConvexPolytopeMtd.hpp"
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"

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
    // Pairs proved apart sleep until their bodies have travelled their gap (EngineContact::skipUntil;
    // open space only). Off: every pair is solved every step, with the same results.
    bool sleepingPairs = true;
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
    // Angular particles' contact point (PolytopeMtdParams::contactPoint): the overlap patch's centroid
    // (the default: a resting face's centre) or the witness points' midpoint (energy-conserving).
    ContactPointRule angularContactPoint = ContactPointRule::PatchCentroid;
    // Threads for the loops over bodies and pairs; 0 = OpenMP's default (YADE's -j, OMP_NUM_THREADS).
    int threads = 0;
};

// Throw std::invalid_argument naming the value: every field of p, and a thread count (>= 0).
void checkEngineParams(const EngineParams& p);
void checkThreads(int threads);

} // namespace pe
