#pragma once
// Triangle mesh of a poly-ellipsoid surface, for output (VTK) and cross-checks.
#include "shape/PolyEllipsoid.hpp"

#include <vector>

namespace pe {

struct TriangleMesh {
    std::vector<Vector3r> vertices;         // on the surface, shape frame [length]
    std::vector<Eigen::Vector3i> triangles; // vertex indices, counter-clockwise seen from outside
};

// Subdivides each face of the octahedron |x|+|y|+|z| = 1 into resolution^2 triangles, pushes the
// vertices to the unit sphere and maps them by the octant's semi-axes. Every octahedron face lies in
// one octant, so no triangle straddles a principal plane and every vertex is exactly on the surface
// (|F| ~ 1e-16). resolution >= 1; 8 resolution^2 triangles, 4 resolution^2 + 2 vertices.
TriangleMesh tessellate(const PolyEllipsoid& shape, int resolution);

// Sum of the triangle areas [length^2]; converges to the surface area from below as O(resolution^-2).
Real meshArea(const TriangleMesh& mesh);

} // namespace pe
