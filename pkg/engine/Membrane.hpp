#pragma once
// PFacet membranes (YADE's gridpfacet): a PFacet is a triangle spanned by three GridNodes and swept by
// a ball of the PFacet's radius. Its mass and motion are the nodes'; so a force on the facet is shared
// out among the nodes, and a confining pressure acts on each facet along its current inward normal.
#include "base/Types.hpp"

#include <Eigen/Geometry>
#include <array>

namespace pe {

// Weights w_i >= 0, summing to 1, of the point q = sum w_i v_i of the triangle closest to p
// (degenerate triangles: the closest point of their longest edge).
Vector3r triangleWeights(const Vector3r& p, const std::array<Vector3r, 3>& v);

struct NodeLoads {
    std::array<Vector3r, 3> force, torque; // [force], [force*length]
};

// A force F applied at p on the facet, as forces and torques on its nodes with the same resultant and
// the same moment about any point: node i takes w_i F (w from triangleWeights, which makes the
// moments agree for p on the triangle), and the rest of the moment, (p - q) x F with q the closest
// point of the triangle (the lever of the facet's thickness radius), is split as equal torques.
NodeLoads splitOnNodes(const std::array<Vector3r, 3>& v, const Vector3r& p, const Vector3r& F);

// The area vector (v1 - v0) x (v2 - v0) / 2: normal by the winding of the nodes, times the area
// [length^2].
inline Vector3r areaVector(const std::array<Vector3r, 3>& v) {
    return 0.5 * (v[1] - v[0]).cross(v[2] - v[0]);
}

// +1 if the facet's area vector points away from the axis through axisPoint along axisDir, -1 if
// towards it, 0 if it cannot tell (centroid on the axis, or the facet seen edge-on). Taken once, when
// the pressure is set, so that later the pressure follows each facet's own current normal.
int outwardSense(const std::array<Vector3r, 3>& v, const Vector3r& axisPoint, const Vector3r& axisDir);

} // namespace pe
