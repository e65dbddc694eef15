#pragma once
// OctahedronMesh: the unit-sphere triangulation shared by every AngularPolyEllipsoid of one level.
//
// Level 0 is the octahedron with vertices +-e_x, +-e_y, +-e_z; each level splits every triangle into
// four through its edge midpoints, pushed back onto the unit sphere. Level L has 4^(L+1) + 2 vertices,
// 8 * 4^L faces and 12 * 4^L edges (6, 18, 66, 258, 1026 vertices for L = 0..4).
//
// Properties the particle relies on (all tested in tests/cpp/shape/test_OctahedronMesh.cpp):
// - every face lies in one closed octant, because the octahedron's edges lie in the principal planes
//   and subdivision never crosses an edge of the face it splits;
// - a vertex on a principal plane has that coordinate exactly 0 (midpoints of two zeros are zero);
// - the mesh is mapped onto itself, bit for bit, by each of the three coordinate reflections
//   (negation is exact in floating point and the construction commutes with it);
// - the polyhedron of the directions is strictly convex: every edge's opposite vertices lie strictly
//   below the other face's plane.
//
// The tables are built once per process on first use (a thread-safe function-local static) and never
// change; a particle holds a pointer to one.
#include "base/Types.hpp"

#include <Eigen/Core>
#include <vector>

namespace pe {

class OctahedronMesh {
  public:
    static constexpr int maxLevel = 4;
    // The mesh of a level 0..maxLevel; throws std::invalid_argument naming the level otherwise.
    static const OctahedronMesh& ofLevel(int level);

    int level() const { return level_; }
    int vertexCount() const { return int(directions_.size()); }
    int faceCount() const { return int(faces_.size()); }
    int edgeCount() const { return int(adjacency_.size()) / 2; }
    // Unit directions u_i [dimensionless]; the first six are +x, -x, +y, -y, +z, -z.
    const std::vector<Vector3r>& directions() const { return directions_; }
    // Vertex indices, counter-clockwise seen from outside.
    const std::vector<Eigen::Vector3i>& faces() const { return faces_; }
    // Vertices joined to vertex i by an edge: neighbours(i)[0 .. neighbourCount(i)).
    const int* neighbours(int i) const { return adjacency_.data() + offsets_[i]; }
    int neighbourCount(int i) const { return offsets_[i + 1] - offsets_[i]; }
    // Index of the octahedron vertex (0..5) nearest to direction n: a start for hill climbing.
    static int nearestAxisVertex(const Vector3r& n);

  private:
    OctahedronMesh() = default;
    static OctahedronMesh octahedron();
    OctahedronMesh subdivided() const;
    void buildAdjacency();

    int level_ = 0;
    std::vector<Vector3r> directions_;
    std::vector<Eigen::Vector3i> faces_;
    std::vector<int> offsets_;   // vertexCount() + 1 entries into adjacency_
    std::vector<int> adjacency_; // each edge twice, once from each end
};

} // namespace pe
