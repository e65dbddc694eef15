#pragma once
// Exact convexity checks of a closed triangle mesh, with CGAL's exact predicates on the mesh's own
// double coordinates (no tolerance).
#include "base/Types.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Face_filtered_graph.h>
#include <CGAL/convexity_check_3.h>
#include <Eigen/Core>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace pe::test {

using ExactKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using ExactPoint = ExactKernel::Point_3;

inline ExactPoint exactPoint(const Vector3r& x) {
    return {x[0], x[1], x[2]};
}

// Each edge of a closed, consistently oriented triangle mesh with the vertex opposite it in each of
// its two faces; built once per topology.
struct EdgeQuad {
    int p, q, r, s; // edge p -> q in the face (p, q, r); s opposite it in the other face
};
inline std::vector<EdgeQuad> edgeQuads(const std::vector<Eigen::Vector3i>& faces) {
    std::map<std::pair<int, int>, int> opposite; // directed edge -> the vertex opposite it
    for (const auto& f : faces)
        for (int e = 0; e < 3; ++e)
            opposite[{f[e], f[(e + 1) % 3]}] = f[(e + 2) % 3];
    std::vector<EdgeQuad> quads;
    for (const auto& [edge, r] : opposite)
        if (edge.first < edge.second)
            quads.push_back({edge.first, edge.second, r, opposite.at({edge.second, edge.first})});
    return quads;
}

// Number of edges that are not strictly convex: s, opposite the edge in the neighbouring face, must
// lie strictly on the inner side of the plane of the outward face (p, q, r), exactly.
inline int nonConvexEdges(const std::vector<Vector3r>& x, const std::vector<EdgeQuad>& quads) {
    int bad = 0;
    for (const auto& e : quads)
        if (CGAL::orientation(exactPoint(x[e.p]), exactPoint(x[e.q]), exactPoint(x[e.r]),
                              exactPoint(x[e.s])) != CGAL::NEGATIVE)
            ++bad;
    return bad;
}

// A CGAL surface mesh of the faces, whose points setPoints() replaces for each new particle.
class ExactSurface {
  public:
    using Mesh = CGAL::Surface_mesh<ExactPoint>;
    ExactSurface(int vertexCount, const std::vector<Eigen::Vector3i>& faces) {
        for (int i = 0; i < vertexCount; ++i)
            v_.push_back(mesh_.add_vertex(ExactPoint(0, 0, 0)));
        for (const auto& f : faces)
            mesh_.add_face(v_[f[0]], v_[f[1]], v_[f[2]]);
        all_ = std::make_unique<AllFaces>(mesh_, CGAL::faces(mesh_));
    }
    void setPoints(const std::vector<Vector3r>& x) {
        for (std::size_t i = 0; i < v_.size(); ++i)
            mesh_.point(v_[i]) = exactPoint(x[i]);
    }
    const Mesh& mesh() const { return mesh_; }
    // CGAL's global check: every face locally convex, an interior point on the inner side of every
    // face plane, and a ray from it crossing the surface once. CGAL 5.5's check takes the mesh by
    // value once per face, quadratic in its size (96 ms a shape at level 4 measured); a view of all
    // faces (Face_filtered_graph: a reference and three bitsets) is the same graph, cheap to copy.
    bool isStronglyConvex() const { return CGAL::is_strongly_convex_3(*all_); }

  private:
    using AllFaces = CGAL::Face_filtered_graph<Mesh>;
    Mesh mesh_;
    std::unique_ptr<AllFaces> all_;
    std::vector<Mesh::Vertex_index> v_;
};

} // namespace pe::test
