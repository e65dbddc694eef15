#pragma once
// MindlinPhys: per-contact state of the Hertz-Mindlin law (YADE's MindlinPhys, pkg/dem/HertzMindlin.hpp),
// plus the previous normal and reference radii YADE keeps in ScGeom. Made by
// Ip2_FrictMat_FrictMat_MindlinPhys, stepped by Law2_ScGeom_MindlinPhys_Mindlin.
#include "base/Types.hpp"

namespace pe {

struct MindlinPhys {
    // From Ip2, fixed for the contact's life.
    Real kno = 0;                    // Fn = kno depth^1.5 [force/length^1.5]
    Real kso = 0;                    // ks = kso depth^0.5 [force/length^1.5]
    Real tangensOfFrictionAngle = 0; // [-]
    Real betan = 0, betas = 0;       // damping as fractions of critical (of the tangent stiffness), 0 = off
    Real mbar = 0;                   // reduced mass for the damping [mass] (set with betan, betas)
    Real radius1 = 0, radius2 = 0;   // reference radii [length] (ReferenceRadii.hpp; curvature radii for PEs)
    // Updated each step.
    Real kn = 0, ks = 0;                      // tangent stiffnesses of this step [force/length]
    Vector3r normalForce = Vector3r::Zero();  // on body 2, damping included [force]
    Vector3r shearForce = Vector3r::Zero();   // on body 2, damping included [force]
    Vector3r shearElastic = Vector3r::Zero(); // elastic (history) part of the shear force [force]
    Vector3r normal = Vector3r::Zero();       // last step's normal
};

} // namespace pe
