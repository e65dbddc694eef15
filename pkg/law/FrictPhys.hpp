#pragma once
// FrictPhys: everything one contact keeps from step to step under Law2_ScGeom_FrictPhys_CundallStrack.
//
// YADE splits this between FrictPhys (stiffnesses, forces) and ScGeom (the previous normal and the
// reference radii that ScGeom::precompute reads); here it is one flat, trivially copyable struct so
// that the engine can keep all contacts in one array. Made by Ip2_FrictMat_FrictMat_FrictPhys::go.
#include "base/Types.hpp"

namespace pe {

struct FrictPhys {
    // From Ip2, fixed for the life of the contact (YADE calls Ip2 only when a contact has no phys yet).
    Real kn = 0;                     // normal stiffness [force/length]
    Real ks = 0;                     // shear stiffness [force/length]
    Real tangensOfFrictionAngle = 0; // [-]
    // Optional viscous damping, 0 = off (YADE's FrictPhys has none; see Law2 for the form).
    Real cn = 0; // normal damping coefficient [force*time/length]
    Real cs = 0; // shear damping coefficient [force*time/length]
    // YADE's ScGeom.radius1/radius2 (= refR1/refR2): lever arms of the sphere kinematics and of the
    // sphere torques, and the radii Ip2 made kn, ks from. See ReferenceRadii.hpp for YADE's values.
    Real radius1 = 0; // [length]
    Real radius2 = 0; // [length]
    // State: forces on body 2 (body 1 gets the opposite), and the normal of the last step.
    Vector3r normalForce = Vector3r::Zero(); // [force]
    Vector3r shearForce = Vector3r::Zero();  // elastic (history) part [force]
    Vector3r normal = Vector3r::Zero();      // unit, last step's contact normal, 1 -> 2
    Vector3r shearInc = Vector3r::Zero();    // shear displacement increment of the last step [length]
};

} // namespace pe
