#pragma once
// YADE's boundary shapes (Boundaries.hpp) as polytopes for ConvexPolytopeMtd.hpp, with no storage
// beyond the pose: a Box (8 vertices, 12 edges), a point (a Sphere's centre; the radius is added by
// the caller) and a Facet's triangle (the sweep radius added by the caller). radius() is only the
// solver's length scale: for the point and the triangle the caller passes the other body's, so that
// the tolerances are relative to the particle.
#include "shape/Boundaries.hpp"

#include <Eigen/Geometry>

namespace pe {

class PosedBox {
  public:
    explicit PosedBox(const Box& b)
        : c_(b.center), h_(b.extents), rot_(b.ori.normalized().toRotationMatrix()), r_(b.extents.norm()) {}
    const Vector3r& centre() const { return c_; }
    Real radius() const { return r_; }
    // Vertex i: bit k of i set for +extents[k].
    Vector3r vertex(int i) const {
        return c_ +
               rot_ * Vector3r(i & 1 ? h_.x() : -h_.x(), i & 2 ? h_.y() : -h_.y(), i & 4 ? h_.z() : -h_.z());
    }
    const int* neighboursBegin(int i) const { return table[i]; }
    const int* neighboursEnd(int i) const { return table[i] + 3; }
    int support(const Vector3r& d, int = -1) const {
        const Vector3r m = rot_.transpose() * d;
        return (m.x() > 0 ? 1 : 0) | (m.y() > 0 ? 2 : 0) | (m.z() > 0 ? 4 : 0);
    }

  private:
    static constexpr int table[8][3] = {{1, 2, 4}, {0, 3, 5}, {3, 0, 6}, {2, 1, 7},
                                        {5, 6, 0}, {4, 7, 1}, {7, 4, 2}, {6, 5, 3}};
    Vector3r c_, h_;
    Matrix3r rot_;
    Real r_;
};

class PosedPoint {
  public:
    PosedPoint(const Vector3r& x, Real scale) : x_(x), scale_(scale) {}
    const Vector3r& centre() const { return x_; }
    Real radius() const { return scale_; }
    Vector3r vertex(int) const { return x_; }
    const int* neighboursBegin(int) const { return nullptr; }
    const int* neighboursEnd(int) const { return nullptr; }
    int support(const Vector3r&, int = -1) const { return 0; }

  private:
    Vector3r x_;
    Real scale_;
};

class PosedTriangle {
  public:
    PosedTriangle(const Vector3r* v, Real scale)
        : v_{v[0], v[1], v[2]}, c_((v[0] + v[1] + v[2]) / 3), scale_(scale) {}
    const Vector3r& centre() const { return c_; }
    Real radius() const { return scale_; }
    Vector3r vertex(int i) const { return v_[i]; }
    const Vector3r* vertices() const { return v_; }
    const int* neighboursBegin(int i) const { return table[i]; }
    const int* neighboursEnd(int i) const { return table[i] + 2; }
    int support(const Vector3r& d, int = -1) const {
        const Real h0 = d.dot(v_[0]), h1 = d.dot(v_[1]), h2 = d.dot(v_[2]);
        return h0 >= h1 ? (h0 >= h2 ? 0 : 2) : (h1 >= h2 ? 1 : 2);
    }

  private:
    static constexpr int table[3][2] = {{1, 2}, {2, 0}, {0, 1}};
    Vector3r v_[3], c_;
    Real scale_;
};

} // namespace pe
