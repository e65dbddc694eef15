#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "python/Checks.hpp"
#include "python/Exports.hpp"
#include "python/PyPolyEllipsoid.hpp"
#include "shape/Descriptors.hpp"
#include "shape/MassProperties.hpp"
#include "shape/PolyEllipsoid.hpp"
#include "shape/Tessellation.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <memory>
#include <sstream>

namespace bp = boost::python;

namespace pe::py {

namespace {

std::shared_ptr<PyPolyEllipsoid> makeShape(const bp::object& axes) {
    const std::array<Real, 6> a = toArray6(axes, "PolyEllipsoid: semiAxes");
    return std::make_shared<PyPolyEllipsoid>(PolyEllipsoid(a));
}

bp::tuple semiAxes(const PyPolyEllipsoid& p) {
    const auto& a = p.shape.semiAxes();
    return bp::make_tuple(a[0], a[1], a[2], a[3], a[4], a[5]);
}

Real F(const PyPolyEllipsoid& p, const Vector3r& x) {
    return p.shape.F(checkFinite(x, "x"));
}
Vector3r gradF(const PyPolyEllipsoid& p, const Vector3r& x) {
    return p.shape.gradF(checkFinite(x, "x"));
}
Matrix3r hessianF(const PyPolyEllipsoid& p, const Vector3r& x) {
    return p.shape.hessianF(checkFinite(x, "x"));
}
Vector3r support(const PyPolyEllipsoid& p, const Vector3r& n) {
    return p.shape.support(checkDirection(n, "n"));
}
Real supportFunction(const PyPolyEllipsoid& p, const Vector3r& n) {
    return p.shape.supportFunction(checkDirection(n, "n"));
}
Vector3r surfacePoint(const PyPolyEllipsoid& p, Real theta, Real phi) {
    checkFinite(theta, "theta");
    checkFinite(phi, "phi");
    return p.shape.surfacePoint(theta, phi);
}
Vector3r surfaceNormal(const PyPolyEllipsoid& p, Real theta, Real phi) {
    checkFinite(theta, "theta");
    checkFinite(phi, "phi");
    return p.shape.surfaceNormal(theta, phi);
}
Vector3r normalAt(const PyPolyEllipsoid& p, const Vector3r& x) {
    checkFinite(x, "x");
    if (x.squaredNorm() == 0)
        throw std::invalid_argument("normalAt: x = (0, 0, 0) is the centre, not a surface point");
    return p.shape.normalAt(x);
}
bp::tuple curvatures(const PyPolyEllipsoid& p, const Vector3r& x) {
    checkFinite(x, "x");
    if (x.squaredNorm() == 0)
        throw std::invalid_argument("curvatures: x = (0, 0, 0) is the centre, not a surface point");
    const auto c = p.shape.curvatures(x);
    return bp::make_tuple(c.k1, c.k2, c.dir1, c.dir2);
}
bp::tuple curvatureRadii(const PyPolyEllipsoid& p, const Vector3r& x) {
    const auto c = p.shape.curvatures(checkFinite(x, "x"));
    return bp::make_tuple(1 / c.k1, 1 / c.k2);
}
bp::tuple mesh(const PyPolyEllipsoid& p, int resolution) {
    const TriangleMesh m = tessellate(p.shape, resolution);
    bp::list v, t;
    for (const auto& x : m.vertices)
        v.append(x);
    for (const auto& tri : m.triangles)
        t.append(bp::make_tuple(tri[0], tri[1], tri[2]));
    return bp::make_tuple(v, t);
}
bp::tuple aabb(const PyPolyEllipsoid& p, const Eigen::Quaterniond& ori, const Vector3r& pos) {
    checkFinite(pos, "pos");
    if (!ori.coeffs().allFinite() || std::abs(ori.norm() - 1) > 1e-6)
        throw std::invalid_argument("aabb: orientation must be a finite unit quaternion");
    const Aabb b = Bo1_PolyEllipsoid_Aabb::go(p.shape, pos, ori.normalized());
    return bp::make_tuple(b.min, b.max);
}
std::string repr(const PyPolyEllipsoid& p) {
    const auto& a = p.shape.semiAxes();
    std::ostringstream s;
    s.precision(17);
    s << "PolyEllipsoid((" << a[0] << ", " << a[1] << ", " << a[2] << ", " << a[3] << ", " << a[4] << ", "
      << a[5] << "))";
    return s.str();
}
Real volume(const PyPolyEllipsoid& p) {
    return p.mass.volume;
}
Vector3r centroid(const PyPolyEllipsoid& p) {
    return p.mass.centroid;
}
Matrix3r inertiaTensor(const PyPolyEllipsoid& p) {
    return p.mass.inertia;
}
Vector3r principalInertia(const PyPolyEllipsoid& p) {
    return p.mass.principalInertia;
}
Eigen::Quaterniond principalOrientation(const PyPolyEllipsoid& p) {
    return p.mass.principalOrientation;
}
Real area(const PyPolyEllipsoid& p) {
    return surfaceArea(p.shape);
}
Real spher(const PyPolyEllipsoid& p) {
    return sphericity(p.shape);
}
Eigen::Vector2d aspect(const PyPolyEllipsoid& p) {
    return aspectRatios(p.shape);
}
Real eqRadius(const PyPolyEllipsoid& p) {
    return equivalentRadius(p.shape);
}
bool symmetric(const PyPolyEllipsoid& p) {
    return p.shape.isSymmetric();
}
Real minAxis(const PyPolyEllipsoid& p) {
    return p.shape.minSemiAxis();
}
Real maxAxis(const PyPolyEllipsoid& p) {
    return p.shape.maxSemiAxis();
}
} // namespace

void exportShape() {
    bp::class_<PyPolyEllipsoid, std::shared_ptr<PyPolyEllipsoid>>(
        "PolyEllipsoid",
        "Poly-ellipsoid shape: eight ellipsoid octants with semi-axes (a+, a-, b+, b-, c+, c-) along "
        "+x, -x, +y, -y, +z, -z of its shape frame (origin at the geometric centre) [m].\n\n"
        "Everything is in the shape frame. Mass properties are for unit density [kg/m^3 = 1].\n\n"
        ">>> s = PolyEllipsoid((1, .7, .6, .5, .5, .35))\n>>> round(s.volume, 6)\n0.83226\n",
        bp::no_init)
        .def("__init__", bp::make_constructor(&makeShape, bp::default_call_policies(), bp::arg("semiAxes")),
             "PolyEllipsoid((a+, a-, b+, b-, c+, c-)) [m]; ValueError names a non-positive, NaN or "
             "infinite semi-axis.")
        .def("__repr__", &repr)
        .add_property("semiAxes", &semiAxes, "(a+, a-, b+, b-, c+, c-) [m]")
        .add_property("isSymmetric", &symmetric, "True for an ellipsoid (a+ = a-, b+ = b-, c+ = c-).")
        .add_property("minSemiAxis", &minAxis, "Smallest semi-axis [m].")
        .add_property("maxSemiAxis", &maxAxis, "Largest semi-axis [m].")
        .add_property("volume", &volume, "Volume [m^3], closed form.")
        .add_property("centroid", &centroid, "Centroid from the geometric centre, shape frame [m].")
        .add_property("inertiaTensor", &inertiaTensor,
                      "Inertia tensor about the centroid, shape frame, unit density [m^5] "
                      "(multiply by density for kg m^2). Products of inertia included.")
        .add_property("principalInertia", &principalInertia,
                      "Principal moments, ascending, unit density [m^5].")
        .add_property("principalOrientation", &principalOrientation,
                      "Quaternion q from principal frame to shape frame: x_shape = q * x_principal.")
        .add_property("surfaceArea", &area, "Surface area [m^2] (Carlson R_G, machine precision).")
        .add_property("sphericity", &spher, "Area of the equal-volume sphere over the particle's area [-].")
        .add_property(
            "aspectRatios", &aspect,
            "Vector2(longest/shortest, intermediate/longest) of the extents a++a-, b++b-, c++c- [-].")
        .add_property("equivalentRadius", &eqRadius, "Radius of the sphere of equal volume [m].")
        .def("F", &F, bp::arg("x"), "Implicit function (x/a)^2+(y/b)^2+(z/c)^2-1 of the point's octant [-].")
        .def("gradF", &gradF, bp::arg("x"), "Gradient of F at x [1/m].")
        .def("hessianF", &hessianF, bp::arg("x"), "Hessian of F at x (diagonal, per octant) [1/m^2].")
        .def("support", &support, bp::arg("n"), "Surface point whose outward normal is n [m].")
        .def("supportFunction", &supportFunction, bp::arg("n"),
             "h(n) = max over the particle of n.x [m] (degree-1 homogeneous in n).")
        .def("surfacePoint", &surfacePoint, (bp::arg("theta"), bp::arg("phi")),
             "Paper eq 2: (a sin(theta) sin(phi), b cos(theta) sin(phi), c cos(phi)) [m], angles [rad].")
        .def("surfaceNormal", &surfaceNormal, (bp::arg("theta"), bp::arg("phi")),
             "Outward unit normal at surfacePoint(theta, phi).")
        .def("normalAt", &normalAt, bp::arg("x"), "Outward unit normal at surface point x.")
        .def("curvatures", &curvatures, bp::arg("x"),
             "(k1, k2, dir1, dir2): principal curvatures k1 >= k2 [1/m] at surface point x and their "
             "unit tangent directions.")
        .def("curvatureRadii", &curvatureRadii, bp::arg("x"), "(1/k1, 1/k2) at surface point x [m].")
        .def("aabb", &aabb, (bp::arg("orientation"), bp::arg("pos") = Vector3r::Zero().eval()),
             "(min, max): exact axis-aligned box of the particle turned by orientation (shape frame to "
             "global) with its geometric centre at pos [m] (Bo1_PolyEllipsoid_Aabb).")
        .def("mesh", &mesh, bp::arg("resolution"),
             "(vertices, triangles): a closed triangle mesh of the surface, 8*resolution^2 triangles, "
             "vertices exactly on the surface [m], triangles outward counter-clockwise.");
}

} // namespace pe::py
