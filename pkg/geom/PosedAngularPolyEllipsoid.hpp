#pragma once
// An AngularPolyEllipsoid at a pose, as the polytope interface of ConvexPolytopeMtd.hpp (centre,
// radius, support with a warm index, vertex, neighbours) and of PolytopeContactPatch.hpp.
//
// Nothing per particle is stored: a vertex is D_s u_i turned and shifted when asked for, the vertex
// graph is the shared OctahedronMesh's, and support is the shape's own hill climbing from a warm
// index (a local maximum of a linear function on a convex polyhedron's vertex graph is global).
//
// The circumscribing smooth poly-ellipsoid (same semi-axes: every vertex lies on it, so the angular
// particle is inside it) gives a cheap upper bound of the support function, smoothSupport(d) =
// |D_s R^T d|, with no climb: if the smooth pair is separated along a direction, so is the angular one.
#include "shape/AngularPolyEllipsoid.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace pe {

class PosedAngularPolyEllipsoid {
  public:
    // Holds a reference to shape, which must outlive the view.
    PosedAngularPolyEllipsoid(const AngularPolyEllipsoid& shape, const Vector3r& centre,
                              const Eigen::Quaterniond& ori)
        : shape_(shape), pos_(centre), rot_(ori.normalized().toRotationMatrix()) {
        const auto& a = shape.semiAxes();
        radius_ = *std::max_element(a.begin(), a.end());
    }

    const AngularPolyEllipsoid& shape() const { return shape_; }
    const Matrix3r& rotation() const { return rot_; }
    const Vector3r& centre() const { return pos_; }
    // Largest semi-axis: no vertex is farther from the centre [length].
    Real radius() const { return radius_; }
    int numVertices() const { return shape_.vertexCount(); }
    Vector3r vertex(int i) const { return pos_ + rot_ * shape_.vertex(i); }
    const int* neighboursBegin(int i) const { return shape_.mesh().neighbours(i); }
    const int* neighboursEnd(int i) const {
        return shape_.mesh().neighbours(i) + shape_.mesh().neighbourCount(i);
    }
    // Index of a vertex maximising d . x (d world); a warm index out of range means none.
    int support(const Vector3r& d, int warm = -1) const {
        if (warm >= numVertices()) warm = -1;
        return shape_.supportVertex(rot_.transpose() * d, warm < 0 ? -1 : warm);
    }
    // max over the circumscribing smooth particle of d . (x - centre) (d world) [length]: >= the
    // angular particle's own support value.
    Real smoothSupport(const Vector3r& d) const {
        const Vector3r m = rot_.transpose() * d;
        return shape_.octantAxes(m).cwiseProduct(m).norm();
    }

  private:
    const AngularPolyEllipsoid& shape_;
    Vector3r pos_;
    Matrix3r rot_;
    Real radius_;
};

} // namespace pe
