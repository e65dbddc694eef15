#include "shape/AngularPolyEllipsoid.hpp"

#include "shape/PolyEllipsoid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pe {

namespace {
const OctahedronMesh& meshOfLevel(int level) {
    if (level < 0 || level > OctahedronMesh::maxLevel)
        throw std::invalid_argument("AngularPolyEllipsoid: level = " + std::to_string(level) +
                                    " must be in 0.." + std::to_string(OctahedronMesh::maxLevel));
    return OctahedronMesh::ofLevel(level);
}
} // namespace

AngularPolyEllipsoid::AngularPolyEllipsoid(const std::array<Real, 6>& semiAxes, int level)
    : ax_(semiAxes), mesh_(&meshOfLevel(level)) {
    try {
        // The smooth particle's constructor holds the rule for the semi-axes and its message.
        PolyEllipsoid{semiAxes};
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("Angular" + std::string(e.what()));
    }
}

int AngularPolyEllipsoid::supportVertex(const Vector3r& n, int start) const {
    if (start < -1 || start >= vertexCount())
        throw std::invalid_argument("AngularPolyEllipsoid::supportVertex: start = " + std::to_string(start) +
                                    " is not a vertex index (0.." + std::to_string(vertexCount() - 1) +
                                    ") nor -1");
    int v = start < 0 ? OctahedronMesh::nearestAxisVertex(n) : start;
    Real best = n.dot(vertex(v));
    for (;;) {
        // Steepest ascent: strictly increasing, so it ends, at most after vertexCount() moves.
        int next = v;
        const int* nb = mesh_->neighbours(v);
        for (int k = 0, m = mesh_->neighbourCount(v); k < m; ++k) {
            const Real h = n.dot(vertex(nb[k]));
            if (h > best) {
                best = h;
                next = nb[k];
            }
        }
        if (next == v) return v;
        v = next;
    }
}

Vector3r AngularPolyEllipsoid::support(const Vector3r& n, int& warm) const {
    warm = supportVertex(n, warm);
    return vertex(warm);
}

Real AngularPolyEllipsoid::supportFunction(const Vector3r& n, int& warm) const {
    return n.dot(support(n, warm));
}

Eigen::AlignedBox3d AngularPolyEllipsoid::aabb(const Eigen::Quaterniond& ori) const {
    const Matrix3r R = ori.toRotationMatrix();
    Eigen::AlignedBox3d box;
    for (int i = 0; i < vertexCount(); ++i)
        box.extend(R * vertex(i));
    return box;
}

TriangleMesh AngularPolyEllipsoid::surface() const {
    TriangleMesh m;
    m.vertices.reserve(vertexCount());
    for (int i = 0; i < vertexCount(); ++i)
        m.vertices.push_back(vertex(i));
    m.triangles = mesh_->faces();
    return m;
}

} // namespace pe
