#pragma once
// Law2_ScGeom_MindlinPhys_Mindlin: Hertz normal force and Mindlin (no-slip tangent) shear stiffness with
// a Coulomb cap, with YADE 2023.02a's numbers (pkg/dem/HertzMindlin.cpp; no adhesion, no moments):
//   depth < 0: false (erase), or with neverErase zero forces and kn = ks = 0, nothing else updated;
//   Fn = kno depth^1.5,  kn = 3/2 kno depth^0.5,  ks = kso depth^0.5 (tangent stiffnesses);
//   shearElastic <- rotate(shearElastic) - ks vt dt, vt dt the Ig2's shear increment (kinematics kin);
//   damping (betan or betas > 0): cn = 2 betan sqrt(mbar kn), cs = 2 betas sqrt(mbar ks);
//     normalForce = Fn n - cn vn n, set to 0 if that pulls; vn from the branch-vector velocity even
//     where kin is SphereRadii (as YADE: getIncidentVel(..., false));
//   Coulomb with |normalForce|: sliding scales shearElastic back and the shear force is shearElastic,
//     otherwise shearForce = shearElastic - cs vt;
//   force on body 1: -normalForce - shearForce; torques from the branch vectors (YADE's
//     applyForceAtContactPoint; YADE uses (r_i - depth/2) n instead in periodic cells: sphericalBodies);
//   then the optional moments (RollingResistance.hpp, YADE's includeMoment).
#include "geom/ScGeom.hpp"
#include "law/ContactForces.hpp"
#include "law/MindlinPhys.hpp"
#include "law/RollingResistance.hpp"
#include "law/ShearKinematics.hpp"

namespace pe {

struct Law2_ScGeom_MindlinPhys_Mindlin {
    bool neverErase = false;
    bool sphericalBodies = false; // true: torque lever arms (r_i - depth/2) n, as YADE does in periodic cells

    // Arguments as Law2_ScGeom_FrictPhys_CundallStrack::go.
    bool go(const ScGeom& geom, MindlinPhys& phys, const BodyVelocity& b1, const BodyVelocity& b2,
            const Vector3r& shiftVel, Real dt, bool isNew, ContactKinematics kin, ContactForces& out,
            RollingResistance* rolling = nullptr) const;
};

} // namespace pe
