#pragma once
// Optional rolling and twisting resistance, the incremental moment law of YADE's
// Law2_ScGeom_MindlinPhys_Mindlin with includeMoment (pkg/dem/HertzMindlin.cpp), usable with either
// Law2 here. Per contact, only where a scene asks for it (the laws take a null pointer otherwise):
//   w = w2 - w1,  wb = w - (n.w) n,  wt = (n.w) n
//   momentBend  <- rotate(momentBend)  - kr  wb dt
//   momentTwist <- rotate(momentTwist) - ktw wt dt
//   |momentBend| <= maxBendPl |normalForce|  (scaled back; no cap if maxBendPl = 0)
//   torque1 -= momentBend + momentTwist,  torque2 += momentBend + momentTwist
// (Law2_ScGeom_FrictPhys_CundallStrack applies it only while depth >= 0, Mindlin as YADE.)
// YADE's Ip2_FrictMat_FrictMat_MindlinPhys sets kr = krot, ktw = ktwist, maxBendPl = eta (r1 + r2) / 2.
#include "law/ContactForces.hpp"
#include "law/ShearKinematics.hpp"

namespace pe {

struct RollingResistance {
    Real kr = 0;        // bending stiffness [force*length/rad]
    Real ktw = 0;       // twisting stiffness [force*length/rad]
    Real maxBendPl = 0; // plastic bending limit per unit normal force [length]; 0 = elastic
    Vector3r momentBend = Vector3r::Zero();  // on body 2 [force*length]
    Vector3r momentTwist = Vector3r::Zero(); // on body 2 [force*length]
};

// YADE's Ip2 numbers: krot, ktwist [N m/rad], eta [-], radii [length].
inline RollingResistance rollingResistance(Real krot, Real ktwist, Real eta, Real radius1, Real radius2) {
    RollingResistance r;
    r.kr = krot;
    r.ktw = ktwist;
    r.maxBendPl = eta * ((radius1 + radius2) / 2.);
    return r;
}

// Called by the laws after their forces, with the step's shear rotation and |normalForce|; a new
// contact starts from zero moments.
inline void applyRollingResistance(RollingResistance& r, const ShearRotation& rot, bool isNew,
                                   const Vector3r& n, const BodyVelocity& b1, const BodyVelocity& b2, Real dt,
                                   Real normalForce, ContactForces& out) {
    if (isNew) r.momentBend = r.momentTwist = Vector3r::Zero();
    const Vector3r relAngVel = b2.angVel - b1.angVel;
    const Vector3r relAngVelBend = relAngVel - n.dot(relAngVel) * n;
    rot.rotate(r.momentBend);
    r.momentBend = r.momentBend - r.kr * (relAngVelBend * dt);
    const Vector3r relAngVelTwist = n.dot(relAngVel) * n;
    rot.rotate(r.momentTwist);
    r.momentTwist = r.momentTwist - r.ktw * (relAngVelTwist * dt);
    const Real momentMax = r.maxBendPl * normalForce;
    const Real scalarMoment = r.momentBend.norm();
    if (momentMax > 0 && scalarMoment > momentMax) r.momentBend *= momentMax / scalarMoment;
    const Vector3r moment = r.momentTwist + r.momentBend;
    out.torque1 += -moment;
    out.torque2 += moment;
}

} // namespace pe
