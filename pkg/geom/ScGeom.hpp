#pragma once
// Contact geometry with the meaning of YADE's ScGeom, produced by every Ig2_* functor here.
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>

namespace pe {

// Where a particle is: its geometric centre (the shape-frame origin) and the rotation from its shape
// frame to global axes; centroid is its centre of mass in global coordinates (what YADE's State.pos
// holds), from which branch vectors are measured.
struct Pose {
    Vector3r centre;        // [length]
    Eigen::Quaterniond ori; // shape frame -> global
    Vector3r centroid;      // [length]
};

struct ScGeom {
    Vector3r contactPoint = Vector3r::Zero(); // global [length]: midway across the overlap
    Vector3r normal = Vector3r::UnitX();      // unit, global, pointing from body 1 to body 2
    Real penetrationDepth = 0;                // > 0 overlapping, < 0 separated (where known) [length]
    Vector3r branch1 = Vector3r::Zero();      // contactPoint - centroid1 [length]
    Vector3r branch2 = Vector3r::Zero();      // contactPoint - centroid2 [length]
    bool converged = true;                    // false: the solver did not reach its tolerance
    int iterations = 0;                       // solver iterations spent (0 for closed forms)
    // An angular particle's contact at the centroid of its overlap patch (PolytopeContactPatch.hpp):
    // the patch's area [length^2]; 0 where the point is another rule's (smooth particles, spheres, a
    // patch of no area).
    Real patchArea = 0;
    // Principal curvature radii of both surfaces at their touching points [length], filled only when
    // asked for (a Hertzian law needs them); +inf for a flat face.
    Real radii1[2] = {0, 0};
    Real radii2[2] = {0, 0};
};

} // namespace pe
