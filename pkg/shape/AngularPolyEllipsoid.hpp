#pragma once
// AngularPolyEllipsoid: the polyhedron inscribed in a poly-ellipsoid on the shared OctahedronMesh.
//
// Vertex i is x_i = D_s u_i, with u_i the mesh direction and D_s = diag(a, b, c) the semi-axes of its
// octant (PolyEllipsoid's rule: a coordinate > 0 picks +, else -; a zero coordinate makes the choice
// irrelevant, so the map is continuous across the principal planes). That is the paper's parametric
// form (eq 2) at the vertex's direction, so every vertex lies on the smooth particle.
//
// Why the particle is convex with the mesh's own faces, for every six positive semi-axes:
// 1. Let K be the polyhedron of the directions u_i. It is convex (tested) and, like the mesh, mirror
//    symmetric in each principal plane.
// 2. Each face lies in one closed octant (the octahedron's edges lie in the principal planes, and
//    subdivision never crosses them), so on each face the map u -> D_s u is one linear map: the face
//    stays a planar triangle, and x_i is the vertex of the piecewise-linear map
//    Phi = Phi_x o Phi_y o Phi_z applied to K, where Phi_z scales z by c+ above z = 0 and by c- below
//    (Phi_y, Phi_x likewise).
// 3. A convex body symmetric under z -> -z is {(w, z) : w in W, |z| <= g(w)} with W convex and g
//    concave. Phi_z makes it {-c- g(w) <= z <= c+ g(w)}: convex again, and still symmetric in x and y
//    because Phi_z commutes with those reflections. Applying Phi_y, then Phi_x, the same way shows
//    Phi(K) is convex, and its boundary is the image of the mesh, face by face.
// 4. Strictness survives too. An edge (p, q) with opposite vertices r, s is convex when
//    det(q - p, r - p, s - p) < 0. Inside an octant the map multiplies it by det D_s > 0. Across
//    z = 0 (directions p, q in the plane, r above, s = mirror(r) below, a and b common to both
//    faces) the mapped determinant is -a b (c+ + c-) r_z ((q - p) x (r - p))_z: one sign for all
//    c+, c- > 0, the sphere's.
// So no combination of finite positive semi-axes is refused; a radial projection (x_i = the surface
// point in direction u_i) has no such structure and loses convexity on elongated or flat shapes
// (tested on a needle).
//
// The particle holds only its semi-axes and level; vertices are computed on demand from the shared
// mesh. Geometry is in the shape frame, origin at the geometric centre (as PolyEllipsoid).
#include "shape/OctahedronMesh.hpp"
#include "shape/Tessellation.hpp"

#include <Eigen/Geometry>
#include <array>

namespace pe {

class AngularPolyEllipsoid {
  public:
    // Semi-axes (a+, a-, b+, b-, c+, c-) [length] and mesh level 0..OctahedronMesh::maxLevel. Throws
    // std::invalid_argument naming the value for a non-positive, NaN or infinite semi-axis or a level
    // out of range.
    AngularPolyEllipsoid(const std::array<Real, 6>& semiAxes, int level);

    const std::array<Real, 6>& semiAxes() const { return ax_; }
    int level() const { return mesh_->level(); }
    const OctahedronMesh& mesh() const { return *mesh_; }
    int vertexCount() const { return mesh_->vertexCount(); }

    // The octant's semi-axes (a, b, c) for the signs of v (PolyEllipsoid::octantAxes's rule) [length].
    Vector3r octantAxes(const Vector3r& v) const {
        return {v[0] > 0 ? ax_[0] : ax_[1], v[1] > 0 ? ax_[2] : ax_[3], v[2] > 0 ? ax_[4] : ax_[5]};
    }
    // Vertex i, shape frame [length]; i must be in 0..vertexCount() - 1 (not checked).
    Vector3r vertex(int i) const {
        const Vector3r& u = mesh_->directions()[i];
        return octantAxes(u).cwiseProduct(u);
    }

    // Index of a vertex maximising n.x, found by hill climbing on the mesh graph from vertex `start`
    // (pass the previous step's answer as a warm start; -1 starts from the octahedron vertex nearest
    // n). On a convex polyhedron every vertex that is not a maximiser has a strictly better neighbour,
    // so the climb ends at the exact maximum over the vertices (up to rounding in n.x). Throws
    // std::invalid_argument if start is out of range.
    int supportVertex(const Vector3r& n, int start = -1) const;
    // Support point and support function h(n) = max over the particle of n.x [length]; warm is the
    // start vertex on entry (-1: none) and the maximiser on return.
    Vector3r support(const Vector3r& n, int& warm) const;
    Real supportFunction(const Vector3r& n, int& warm) const;

    // Exact axis-aligned box of the particle turned by ori (shape frame to global), relative to the
    // geometric centre [length]: the extremes of the rotated vertices.
    Eigen::AlignedBox3d aabb(const Eigen::Quaterniond& ori) const;

    // Vertices and faces (counter-clockwise outward), e.g. for VTK output.
    TriangleMesh surface() const;

  private:
    std::array<Real, 6> ax_;
    const OctahedronMesh* mesh_;
};

} // namespace pe
