#pragma once
// Meshes for ElasticSheet. cylinderSheet is the layout of py/polyellipsoid/membrane.py's
// cylindricalMembrane (YADE gridpfacet): the same node rings, in the same order, and the same
// triangles, so that a sheet and a gridpfacet membrane of the same parameters are the same mesh.
#include "base/Types.hpp"

#include <array>
#include <vector>

namespace pe {

struct SheetMesh {
    std::vector<Vector3r> nodes;               // [m]
    std::vector<std::array<int, 3>> triangles; // node indices, wound outward
    int nCirc = 0;                             // nodes per ring
    int nRings = 0;                            // rings, bottom (0) to top (nRings - 1)
    // The node indices of ring j: j nCirc, ..., (j + 1) nCirc - 1.
    std::vector<int> ring(int j) const;
};

// A triangulated cylinder about the axis through base along +z: nRows + 1 rings of nCirc nodes at
// nodeRadius [m] (membrane.py's node centres: its inner radius plus half the thickness), ring j
// turned by half a segment j times, so the triangles are nearly equilateral; nRows the nearest whole
// number (>= 1) of rows of height side sqrt(3) / 2 in height [m], side = 2 nodeRadius sin(pi/nCirc).
// Node j nCirc + i sits at angle 2 pi (i + j/2) / nCirc and height j height / nRows. Per row and
// segment i two triangles, (lo_i, lo_i+1, hi_i) and (lo_i+1, hi_i+1, hi_i), both wound outward.
// Throws std::invalid_argument naming a radius or height that is not > 0, or nCirc < 6.
SheetMesh cylinderSheet(Real nodeRadius, Real height, int nCirc, const Vector3r& base = Vector3r::Zero());

} // namespace pe
