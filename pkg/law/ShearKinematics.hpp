#pragma once
// Incremental shear kinematics of YADE's ScGeom (pkg/dem/ScGeom.cpp: precompute, rotate,
// getIncidentVel), for any contact geometry that has ScGeom's meaning.
//
// Each step, before the shear force is incremented, it is carried along with the contact by two small
// rotations, both first order (YADE's "approximated rotations", no renormalisation):
//   orthonormalAxis = n_old x n_new                     (the normal turned)
//   twistAxis       = dt/2 n_old . (w1 + w2) n_old       (the pair spun about the normal)
//   F <- F - F x orthonormalAxis;  F <- F - F x twistAxis
// On a new contact both axes are zero. The shear increment is dt times the tangential part (w.r.t.
// n_new) of the relative velocity of body 2 with respect to body 1 at the contact, computed either
//   SphereRadii (YADE's avoidGranularRatcheting = true, the default of Ig2_Sphere_Sphere_ScGeom and of
//   Ig2_Wall_Sphere_ScGeom.noRatch):
//     v = alpha (v2 - v1 + shiftVel) + w2 x (-r2 n) - w1 x (r1 n),  alpha = (r1 + r2) / (r1 + r2 - depth)
//   with r1, r2 the reference radii (McNamara's objective, ratchet-free form; exact only for spheres);
//   BranchVectors (avoidGranularRatcheting = false, YADE's choice for facets and boxes seen from outside):
//     v = (v2 + w2 x branch2) - (v1 + w1 x branch1) + shiftVel
//   the true material velocity difference, right for any shape.
// shiftVel is the velocity of body 2's periodic image relative to body 2, zero without a periodic cell:
// YADE's Cell::intrShiftVel(cellDist) = velGrad * prevHSize * cellDist, with the hSize of the previous
// step, while the image itself sits at pos2 + hSize * cellDist with this step's hSize (YADE moves the
// cell before the InteractionLoop); both checked against YADE in tests/python/test_law.py.
#include "geom/ScGeom.hpp"

namespace pe {

// A body's velocities at the time of the contact law (in YADE's leapfrog: velocities of the half step
// before, positions of this step).
struct BodyVelocity {
    Vector3r vel = Vector3r::Zero();    // of the centroid [length/time]
    Vector3r angVel = Vector3r::Zero(); // [rad/time]
};

enum class ContactKinematics { SphereRadii, BranchVectors };

struct ShearRotation {
    Vector3r orthonormalAxis = Vector3r::Zero(); // [rad]
    Vector3r twistAxis = Vector3r::Zero();       // [rad]
    // YADE's ScGeom::rotate: turns a tangential vector attached to the contact with it.
    void rotate(Vector3r& v) const {
        v -= v.cross(orthonormalAxis);
        v -= v.cross(twistAxis);
    }
};

// YADE's ScGeom::precompute with the previous normal passed in. prevNormal is ignored if isNew.
inline ShearRotation shearRotation(const Vector3r& prevNormal, const Vector3r& normal, const BodyVelocity& b1,
                                   const BodyVelocity& b2, Real dt, bool isNew) {
    ShearRotation r;
    if (!isNew) {
        r.orthonormalAxis = prevNormal.cross(normal);
        const Real angle = dt * 0.5 * prevNormal.dot(b1.angVel + b2.angVel);
        r.twistAxis = angle * prevNormal;
    }
    return r;
}

// Relative velocity of body 2 w.r.t. body 1 at the contact (YADE's ScGeom::getIncidentVel) [length/time].
inline Vector3r incidentVelocity(const ScGeom& g, Real radius1, Real radius2, const BodyVelocity& b1,
                                 const BodyVelocity& b2, const Vector3r& shiftVel, ContactKinematics kin) {
    if (kin == ContactKinematics::SphereRadii) {
        const Real alpha = (radius1 + radius2) / (radius1 + radius2 - g.penetrationDepth);
        Vector3r v = (b2.vel - b1.vel) * alpha + b2.angVel.cross(-radius2 * g.normal) -
                     b1.angVel.cross(radius1 * g.normal);
        v += alpha * shiftVel;
        return v;
    }
    Vector3r v = (b2.vel + b2.angVel.cross(g.branch2)) - (b1.vel + b1.angVel.cross(g.branch1));
    v += shiftVel;
    return v;
}

// dt times the tangential part of the incident velocity [length].
inline Vector3r shearIncrement(const ScGeom& g, Real radius1, Real radius2, const BodyVelocity& b1,
                               const BodyVelocity& b2, Real dt, const Vector3r& shiftVel,
                               ContactKinematics kin) {
    Vector3r v = incidentVelocity(g, radius1, radius2, b1, b2, shiftVel, kin);
    v = v - g.normal.dot(v) * g.normal;
    return v * dt;
}

} // namespace pe
