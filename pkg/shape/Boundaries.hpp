#pragma once
// YADE's boundary shapes as plain data in global coordinates: what a poly-ellipsoid meets besides
// other poly-ellipsoids. The engine fills them from YADE's bodies each step (shape + state), so
// they carry position and orientation, unlike PolyEllipsoid which lives in its own frame.
#include "base/Types.hpp"

#include <Eigen/Geometry>

namespace pe {

// YADE Wall: the infinite plane x[axis] = position. sense says which side interacts, as YADE's
// Wall.sense: +1 the positive side only (contact normal +e_axis), -1 the negative side only (normal
// -e_axis), 0 both (normal towards the side the particle is on).
struct Wall {
    int axis;      // 0, 1, 2 = global x, y, z
    Real position; // [length]
    int sense;     // -1, 0, +1
};

// YADE Box (e.g. the six of utils.aabbWalls): a solid cuboid.
struct Box {
    Vector3r center;        // global [length]
    Vector3r extents;       // half-sizes along the box's own axes [length]
    Eigen::Quaterniond ori; // box frame -> global
};

// YADE Sphere body (GridNodes included).
struct Sphere {
    Vector3r center; // global [length]
    Real radius;     // [length]
};

// A triangle swept by a ball: radius 0 is YADE's Facet, radius > 0 a PFacet (Minkowski sum of the
// triangle and a ball of that radius).
struct Facet {
    Vector3r v[3]; // vertices, global [length]
    Real radius;   // [length], >= 0
};

} // namespace pe
