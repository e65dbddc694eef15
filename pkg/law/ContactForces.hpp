#pragma once
// What one contact does to its two bodies in one step; filled by the Law2 functors.
#include "geom/ScGeom.hpp"

namespace pe {

struct ContactForces {
    Vector3r force2 = Vector3r::Zero();  // on body 2 [force]; body 1 gets -force2
    Vector3r torque1 = Vector3r::Zero(); // on body 1 about its centroid [force*length]
    Vector3r torque2 = Vector3r::Zero(); // on body 2 about its centroid [force*length]
};

// Fills out from force1, the force on body 1, applied at the contact point (YADE's
// LawFunctor::applyForceAtContactPoint): body 2 gets -force1; the torques about the centroids use
// YADE's sphere lever arms (r_i - depth/2) n when sphericalBodies (its Law2 default), else the branch
// vectors. radius1, radius2 are the contact's reference radii [length], depth its penetration [length].
inline void applyForceAtContactPoint(const ScGeom& geom, const Vector3r& force1, Real radius1, Real radius2,
                                     Real depth, bool sphericalBodies, ContactForces& out) {
    out.force2 = -force1;
    if (sphericalBodies) {
        out.torque1 = (radius1 - 0.5 * depth) * geom.normal.cross(force1);
        out.torque2 = (radius2 - 0.5 * depth) * geom.normal.cross(force1);
    } else {
        out.torque1 = geom.branch1.cross(force1);
        out.torque2 = -geom.branch2.cross(force1);
    }
}

} // namespace pe
