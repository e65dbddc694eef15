#pragma once
// Exact axis-aligned bounding box of a rotated poly-ellipsoid, from its support function:
// along global axis e_i the particle reaches from p_i - h(-R^T e_i) to p_i + h(R^T e_i).
// Tight (every face touches the particle), unlike a bounding sphere.
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>

namespace pe {

struct Aabb {
    Vector3r min, max; // [length]
};

struct Bo1_PolyEllipsoid_Aabb {
    // pos: geometric centre (shape-frame origin) in global coordinates [length]; ori: rotation from
    // shape frame to global. Optional margin is added on every side [length] (a Verlet skin).
    static Aabb go(const PolyEllipsoid& shape, const Vector3r& pos, const Eigen::Quaterniond& ori,
                   Real margin = 0);
};

} // namespace pe
