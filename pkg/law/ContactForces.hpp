#pragma once
// What one contact does to its two bodies in one step; filled by the Law2 functors.
#include "shape/PolyEllipsoid.hpp"

namespace pe {

struct ContactForces {
    Vector3r force2 = Vector3r::Zero();   // on body 2 [force]; body 1 gets -force2
    Vector3r torque1 = Vector3r::Zero();  // on body 1 about its centroid [force*length]
    Vector3r torque2 = Vector3r::Zero();  // on body 2 about its centroid [force*length]
};

} // namespace pe
