#pragma once
// Law2_ScGeom_FrictPhys_CundallStrack: linear elastic normal force, incremental elastic shear force
// with a Coulomb cap (Cundall & Strack 1979), with YADE 2023.02a's conventions and numbers
// (pkg/dem/ElasticContactLaw.cpp, pkg/dem/ScGeom.cpp, LawFunctor::applyForceAtContactPoint).
//
// One call per contact per step, in this order (YADE's Ig2 precompute, then the Law2):
//   1. rotation of the shear force from last step's normal (phys.normal) to this one (ShearKinematics.hpp),
//      phys.normal <- geom.normal, phys.shearInc <- shear increment;
//   2. depth < 0 (contact lost): return false, the caller erases the contact (YADE: requestErase; a
//      later contact is new, with zero shear force); with neverErase both forces are zeroed instead
//      and the contact lives on;
//   3. Fn = kn max(depth, 0) n;  Fs <- rotate(Fs) - ks shearInc;  |Fs| <= tan(phi) |Fn| (scaled back);
//   4. force on body 1 F1 = -Fn - Fs, on body 2 -F1; torques about the centroids
//        sphericalBodies (YADE's default): T1 = (r1 - depth/2) n x F1, T2 = (r2 - depth/2) n x F1
//        otherwise (applyForceAtContactPoint): T1 = branch1 x F1, T2 = -branch2 x F1.
//      With YADE's reference radii the first form is right for the sphere of a sphere-sphere, wall-sphere
//      or facet-sphere pair and wrong (but unused: fixed bodies) for walls and facets; use the second
//      for any non-sphere.
// Optional viscous damping (phys.cn, phys.cs > 0; YADE's Law2_ScGeom_ViscElPhys_Basic form): with v
// the incident velocity (same kinematics), vn = n.v, vt its tangential part,
//   |Fn| = max(kn depth - cn vn, 0)   (never attractive),
//   the Coulomb cap uses that |Fn|; if the elastic shear did not slip, -cs vt is added to the force
//   (not to the shear history). With cn = cs = 0 this branch is never entered.
#include "geom/ScGeom.hpp"
#include "law/ContactForces.hpp"
#include "law/FrictPhys.hpp"
#include "law/RollingResistance.hpp"
#include "law/ShearKinematics.hpp"

namespace pe {

struct Law2_ScGeom_FrictPhys_CundallStrack {
    bool neverErase = false; // keep contacts whose depth went negative (with zero forces)
    bool sphericalBodies =
        true; // torque lever arms from phys.radius1/2 (YADE's default), else branch vectors

    // geom: this step's contact (normal 1 -> 2, depth, contact point, branch vectors from the centroids;
    //   branch2 taken from body 2's periodic image if the pair crosses the cell).
    // phys: the contact's state from Ip2 and from the previous call; updated.
    // b1, b2: velocities of the two bodies; shiftVel: velocity of body 2's periodic image relative to
    //   body 2 (0 without periodic cell); dt [time]; isNew: first call for this contact (its shear force
    //   starts from zero and phys.normal is not read); kin: how the contact velocity is computed
    //   (SphereRadii reproduces YADE's spheres, walls, boxes hit from inside; BranchVectors facets, boxes
    //   from outside and any non-sphere).
    // rolling: optional rolling/twisting resistance state of this contact (RollingResistance.hpp).
    // Returns false when the contact is lost and must be erased (out is then untouched).
    bool go(const ScGeom& geom, FrictPhys& phys, const BodyVelocity& b1, const BodyVelocity& b2,
            const Vector3r& shiftVel, Real dt, bool isNew, ContactKinematics kin, ContactForces& out,
            RollingResistance* rolling = nullptr) const;
};

} // namespace pe
