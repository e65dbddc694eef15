#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "python/Checks.hpp"
#include "python/Exports.hpp"
#include "python/PyPolyEllipsoid.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace bp = boost::python;

namespace pe::py {

namespace {

// What contact() hands back: the ScGeom fields a script reads.
struct PyContact {
    Real penetrationDepth;
    Vector3r normal, contactPoint, branch1, branch2;
    bool converged;
    int iterations;
};

const Eigen::Quaterniond& checkRotation(const Eigen::Quaterniond& q, const char* name) {
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > 1e-6) {
        std::ostringstream s;
        s.precision(17);
        s << name << " = Quaternion(" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z()
          << ") (w, x, y, z) must be a finite unit quaternion";
        throw std::invalid_argument(s.str());
    }
    return q;
}

Pose pose(const PyPolyEllipsoid& s, const Vector3r& pos, const Eigen::Quaterniond& ori) {
    const Eigen::Quaterniond q = ori.normalized();
    return Pose{pos, q, pos + q * s.mass.centroid};
}

bp::object contact(const PyPolyEllipsoid& s1, const Vector3r& pos1, const Eigen::Quaterniond& ori1,
                   const PyPolyEllipsoid& s2, const Vector3r& pos2, const Eigen::Quaterniond& ori2,
                   const bp::object& previousNormal) {
    checkFinite(pos1, "pos1");
    checkRotation(ori1, "ori1");
    checkFinite(pos2, "pos2");
    checkRotation(ori2, "ori2");
    Vector3r warm;
    const bool haveWarm = optionalDirection(previousNormal, "previousNormal", warm);
    ScGeom g;
    const bool touch = Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(s1.shape, pose(s1, pos1, ori1), s2.shape,
                                                                  pose(s2, pos2, ori2),
                                                                  haveWarm ? &warm : nullptr, Ig2Params{}, g);
    // A solver that did not converge is reported, never passed off as "separated".
    if (!touch && g.converged) return bp::object();
    return bp::object(PyContact{g.penetrationDepth, g.normal, g.contactPoint, g.branch1, g.branch2,
                                g.converged, g.iterations});
}

std::string repr(const PyContact& c) {
    std::ostringstream s;
    s.precision(6);
    s << "<Contact penetrationDepth=" << c.penetrationDepth << " normal=(" << c.normal[0] << ", "
      << c.normal[1] << ", " << c.normal[2] << ") converged=" << (c.converged ? "True" : "False") << ">";
    return s.str();
}

} // namespace

void exportGeom() {
    bp::class_<PyContact>(
        "Contact",
        "Contact geometry of two poly-ellipsoids, with YADE ScGeom's meaning (returned by contact()).",
        bp::no_init)
        .def_readonly("penetrationDepth", &PyContact::penetrationDepth, "Overlap along the normal [m], > 0.")
        .add_property("normal",
                      bp::make_getter(&PyContact::normal, bp::return_value_policy<bp::return_by_value>()),
                      "Unit contact normal, global, from body 1 to body 2.")
        .add_property(
            "contactPoint",
            bp::make_getter(&PyContact::contactPoint, bp::return_value_policy<bp::return_by_value>()),
            "Contact point, global [m]: midway between the two touching points, as YADE's spheres.")
        .add_property("branch1",
                      bp::make_getter(&PyContact::branch1, bp::return_value_policy<bp::return_by_value>()),
                      "contactPoint - centroid of body 1 [m].")
        .add_property("branch2",
                      bp::make_getter(&PyContact::branch2, bp::return_value_policy<bp::return_by_value>()),
                      "contactPoint - centroid of body 2 [m].")
        .def_readonly("converged", &PyContact::converged,
                      "False if the solver stopped before its tolerance: the numbers are then not a result.")
        .def_readonly("iterations", &PyContact::iterations, "Newton iterations spent (0 for spheres).")
        .def("__repr__", &repr);

    bp::def(
        "contact", &contact,
        (bp::arg("shape1"), bp::arg("pos1"), bp::arg("ori1"), bp::arg("shape2"), bp::arg("pos2"),
         bp::arg("ori2"), bp::arg("previousNormal") = bp::object()),
        "contact(shape1, pos1, ori1, shape2, pos2, ori2, previousNormal=None) -> Contact or None\n\n"
        "Contact geometry of two PolyEllipsoids (Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom). posN is the "
        "geometric "
        "centre [m] and oriN the rotation shape frame -> global of body N (the shape-frame pose, not YADE's "
        "State.pos/ori, which are the centroid and principal frame). Branch vectors are measured from the "
        "centroids pos + ori * shape.centroid. previousNormal (a Vector3, the pair's last normal, "
        "overlapping or "
        "separating) warm-starts the search. Returns None when the bodies are apart; a Contact otherwise, or "
        "one with converged=False if the solver failed. ValueError names a NaN/inf position, a non-unit "
        "orientation or a zero previousNormal.");
}

} // namespace pe::py
