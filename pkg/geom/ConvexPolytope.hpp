#pragma once
// A convex polytope in its own frame (vertices, the edges between them, vertex adjacency), and
// PosedPolytope, the view of one at a pose that the contact solver (ConvexPolytopeMtd.hpp) queries
// in world coordinates. The shape is geometry only: where a body is and how it is turned belong to
// its state and are handed to the view per call.
//
// The faces given to the constructor may be any convex polygons (a box's squares) or triangles of a
// triangulated hull; edges shared by two coplanar faces are kept (they do no harm: the support
// search and the contact patch only need the vertex graph to be connected and every hull edge in it).
#include "base/Types.hpp"

#include <Eigen/Geometry>
#include <utility>
#include <vector>

namespace pe {

class ConvexPolytope {
  public:
    // faces: vertex indices of each face, counter-clockwise seen from outside. Throws
    // std::invalid_argument for fewer than 4 vertices, an index out of range, a face of fewer than
    // 3 vertices, or an edge not shared by exactly two faces (an open or non-manifold surface).
    ConvexPolytope(std::vector<Vector3r> vertices, const std::vector<std::vector<int>>& faces);

    int numVertices() const { return int(vertices_.size()); }
    const Vector3r& vertex(int i) const { return vertices_[i]; }
    int numEdges() const { return int(edges_.size()); }
    const std::pair<int, int>& edge(int k) const { return edges_[k]; }
    // Vertices sharing an edge with vertex i: neighbours_[firstNeighbour_[i] .. firstNeighbour_[i+1]).
    const int* neighboursBegin(int i) const { return neighbours_.data() + firstNeighbour_[i]; }
    const int* neighboursEnd(int i) const { return neighbours_.data() + firstNeighbour_[i + 1]; }
    // Largest vertex distance from the frame's origin [length]: the solver's length scale.
    Real radius() const { return radius_; }

    // Index of a vertex maximising d . v (d in this frame). Hill-climbs the vertex graph from warm
    // (any index; out of range means none): a local maximum of a linear function over a convex
    // polytope's vertex graph is a global one. Small polytopes are scanned instead.
    int support(const Vector3r& d, int warm = -1) const;

  private:
    std::vector<Vector3r> vertices_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<int> firstNeighbour_, neighbours_;
    Real radius_;
};

// A polytope at a pose: x_world = pos + ori * x_local. Holds a reference to the shape: the shape must
// outlive the view.
class PosedPolytope {
  public:
    PosedPolytope(const ConvexPolytope& shape, const Vector3r& pos, const Eigen::Quaterniond& ori)
        : shape_(shape), pos_(pos), rot_(ori.normalized().toRotationMatrix()) {}

    const ConvexPolytope& shape() const { return shape_; }
    int numVertices() const { return shape_.numVertices(); }
    Vector3r vertex(int i) const { return pos_ + rot_ * shape_.vertex(i); }
    int numEdges() const { return shape_.numEdges(); }
    const std::pair<int, int>& edge(int k) const { return shape_.edge(k); }
    Real radius() const { return shape_.radius(); }
    const Vector3r& centre() const { return pos_; }
    const int* neighboursBegin(int i) const { return shape_.neighboursBegin(i); }
    const int* neighboursEnd(int i) const { return shape_.neighboursEnd(i); }
    // World index of a vertex maximising d . x (d world).
    int support(const Vector3r& d, int warm = -1) const { return shape_.support(rot_.transpose() * d, warm); }

  private:
    const ConvexPolytope& shape_;
    Vector3r pos_;
    Matrix3r rot_;
};

} // namespace pe
