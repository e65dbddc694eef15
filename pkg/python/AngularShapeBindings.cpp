// Python class AngularPolyEllipsoid: the polyhedron inscribed in a poly-ellipsoid on the shared
// octahedron mesh (shape/AngularPolyEllipsoid.hpp), with its exact mass properties.
#include "python/Checks.hpp"
#include "python/Exports.hpp"
#include "python/PyAngularPolyEllipsoid.hpp"

#include <algorithm>
#include <boost/python.hpp>
#include <cmath>
#include <memory>
#include <sstream>

namespace bp = boost::python;

namespace pe::py {

namespace {

using Self = PyAngularPolyEllipsoid;

std::shared_ptr<Self> make(const bp::object& axes, int level) {
    return std::make_shared<Self>(
        AngularPolyEllipsoid(toArray6(axes, "AngularPolyEllipsoid: semiAxes"), level));
}

bp::tuple semiAxes(const Self& p) {
    const auto& a = p.shape.semiAxes();
    return bp::make_tuple(a[0], a[1], a[2], a[3], a[4], a[5]);
}
int level(const Self& p) {
    return p.shape.level();
}
int vertexCount(const Self& p) {
    return p.shape.vertexCount();
}
Real volume(const Self& p) {
    return p.mass.volume;
}
Vector3r centroid(const Self& p) {
    return p.mass.centroid;
}
Matrix3r inertia(const Self& p) {
    return p.mass.inertia;
}
Vector3r principalInertia(const Self& p) {
    return p.mass.principalInertia;
}
Eigen::Quaterniond principalOrientation(const Self& p) {
    return p.mass.principalOrientation;
}
Real area(const Self& p) {
    return p.area;
}
Real equivalentRadius(const Self& p) {
    return std::cbrt(p.mass.volume * 3 / (4 * M_PI));
}
Real maxSemiAxis(const Self& p) {
    const auto& a = p.shape.semiAxes();
    return *std::max_element(a.begin(), a.end());
}
Real minSemiAxis(const Self& p) {
    const auto& a = p.shape.semiAxes();
    return *std::min_element(a.begin(), a.end());
}
// The polyhedron as PolyEllipsoid.mesh gives a surface: (vertices, triangles); resolution is the
// smooth shape's and means nothing here (the polyhedron is its own mesh).
bp::tuple mesh(const Self& p, int resolution) {
    bp::list v, t;
    for (int i = 0; i < p.shape.vertexCount(); ++i)
        v.append(p.shape.vertex(i));
    for (const auto& f : p.shape.mesh().faces())
        t.append(bp::make_tuple(f[0], f[1], f[2]));
    return bp::make_tuple(v, t);
}
bp::list vertices(const Self& p) {
    bp::list v;
    for (int i = 0; i < p.shape.vertexCount(); ++i)
        v.append(p.shape.vertex(i));
    return v;
}
bp::list faces(const Self& p) {
    bp::list t;
    for (const auto& f : p.shape.mesh().faces())
        t.append(bp::make_tuple(f[0], f[1], f[2]));
    return t;
}
Vector3r support(const Self& p, const Vector3r& n) {
    int warm = -1;
    return p.shape.support(checkDirection(n, "n"), warm);
}
Real supportFunction(const Self& p, const Vector3r& n) {
    int warm = -1;
    return p.shape.supportFunction(checkDirection(n, "n"), warm);
}
bp::tuple aabb(const Self& p, const Eigen::Quaterniond& ori, const Vector3r& pos) {
    checkFinite(pos, "pos");
    if (!ori.coeffs().allFinite() || std::abs(ori.norm() - 1) > 1e-6)
        throw std::invalid_argument("aabb: orientation must be a finite unit quaternion");
    const Eigen::AlignedBox3d b = p.shape.aabb(ori.normalized());
    return bp::make_tuple(Vector3r(b.min() + pos), Vector3r(b.max() + pos));
}
std::string repr(const Self& p) {
    const auto& a = p.shape.semiAxes();
    std::ostringstream s;
    s.precision(17);
    s << "AngularPolyEllipsoid((" << a[0] << ", " << a[1] << ", " << a[2] << ", " << a[3] << ", " << a[4]
      << ", " << a[5] << "), " << p.shape.level() << ")";
    return s.str();
}
} // namespace

void exportAngularShape() {
    bp::class_<Self, std::shared_ptr<Self>>(
        "AngularPolyEllipsoid",
        "Angular poly-ellipsoid: the convex polyhedron inscribed in PolyEllipsoid(semiAxes) whose "
        "vertices are the octant-scaled directions of the octahedron subdivided `level` times "
        "(6, 18, 66, 258, 1026 vertices for level 0..4), all on the smooth surface [m].\n\n"
        "Shape frame as PolyEllipsoid; mass properties are the polyhedron's, exact, unit density.\n\n"
        ">>> s = AngularPolyEllipsoid((1, .7, .6, .5, .5, .35), 2)\n>>> len(s.vertices())\n66\n",
        bp::no_init)
        .def(
            "__init__",
            bp::make_constructor(&make, bp::default_call_policies(), (bp::arg("semiAxes"), bp::arg("level"))),
            "AngularPolyEllipsoid((a+, a-, b+, b-, c+, c-), level) [m]; ValueError names a non-positive, "
            "NaN or infinite semi-axis or a level outside 0..4.")
        .def("__repr__", &repr)
        .add_property("semiAxes", &semiAxes, "(a+, a-, b+, b-, c+, c-) [m]")
        .add_property("level", &level, "Subdivisions of the octahedron, 0..4.")
        .add_property("vertexCount", &vertexCount, "4^(level+1) + 2.")
        .add_property("volume", &volume, "Volume of the polyhedron [m^3].")
        .add_property("centroid", &centroid, "Centroid from the geometric centre, shape frame [m].")
        .add_property("inertia", &inertia,
                      "Inertia tensor about the centroid, shape frame, unit density [m^5] (Matrix3).")
        .add_property("principalInertia", &principalInertia,
                      "Principal moments, ascending, unit density [m^5].")
        .add_property("principalOrientation", &principalOrientation,
                      "Quaternion q from principal frame to shape frame: x_shape = q * x_principal.")
        .add_property("surfaceArea", &area, "Sum of the face areas [m^2].")
        .add_property("equivalentRadius", &equivalentRadius,
                      "Radius of the sphere of the polyhedron's volume [m].")
        .add_property("maxSemiAxis", &maxSemiAxis,
                      "Largest semi-axis [m] (no vertex is farther from the centre).")
        .add_property("minSemiAxis", &minSemiAxis, "Least semi-axis [m].")
        .def("mesh", &mesh, bp::arg("resolution") = 0,
             "(vertices, triangles) of the polyhedron, as PolyEllipsoid.mesh (resolution is ignored: the "
             "polyhedron is its own mesh) [m].")
        .def("vertices", &vertices, "List of the vertices (Vector3), shape frame [m].")
        .def("faces", &faces, "List of (i, j, k) vertex indices, counter-clockwise seen from outside.")
        .def("support", &support, bp::arg("n"), "A vertex maximising n.x [m].")
        .def("supportFunction", &supportFunction, bp::arg("n"), "max over the particle of n.x [m].")
        .def("aabb", &aabb, (bp::arg("orientation"), bp::arg("pos") = Vector3r::Zero().eval()),
             "(min, max): exact axis-aligned box of the particle turned by orientation (shape frame to "
             "global) with its geometric centre at pos [m].");
}

} // namespace pe::py
