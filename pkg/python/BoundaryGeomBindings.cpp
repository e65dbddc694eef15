#include "geom/Ig2_Box_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Facet_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Sphere_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Wall_PolyEllipsoid_ScGeom.hpp"
#include "python/Checks.hpp"
#include "python/Exports.hpp"
#include "python/PyPolyEllipsoid.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace bp = boost::python;

namespace pe::py {

namespace {

// What the contact*() functions hand back: the ScGeom fields a script reads, and for facets the
// feature touched (the input of the mesh rule, geom/FacetContacts.hpp).
struct PyBoundaryContact {
    Real penetrationDepth;
    Vector3r normal, contactPoint, branch1, branch2;
    bool converged;
    int iterations;
    std::string feature; // "face", "edge0".."edge2", "vertex0".."vertex2"; "" for non-facets
};

std::string num(Real v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

const Eigen::Quaterniond& checkRotation(const Eigen::Quaterniond& q, const char* name) {
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > 1e-6)
        throw std::invalid_argument(std::string(name) + " = Quaternion(" + num(q.w()) + ", " + num(q.x()) +
                                    ", " + num(q.y()) + ", " + num(q.z()) +
                                    ") (w, x, y, z) must be a finite unit quaternion");
    return q;
}

Pose pose(const PyPolyEllipsoid& s, const Vector3r& pos, const Eigen::Quaterniond& ori) {
    checkFinite(pos, "pos");
    checkRotation(ori, "ori");
    const Eigen::Quaterniond q = ori.normalized();
    return Pose{pos, q, pos + q * s.mass.centroid};
}

bp::object result(bool touch, const ScGeom& g, const std::string& feature = "") {
    // A solver that did not converge is reported, never passed off as "separated".
    if (!touch && g.converged) return bp::object();
    return bp::object(PyBoundaryContact{g.penetrationDepth, g.normal, g.contactPoint, g.branch1, g.branch2,
                                        g.converged, g.iterations, feature});
}

bp::object contactWall(int axis, Real position, int sense, const PyPolyEllipsoid& s, const Vector3r& pos,
                       const Eigen::Quaterniond& ori) {
    if (axis < 0 || axis > 2)
        throw std::invalid_argument("axis = " + std::to_string(axis) + " must be 0, 1 or 2");
    checkFinite(position, "position");
    if (sense < -1 || sense > 1)
        throw std::invalid_argument("sense = " + std::to_string(sense) + " must be -1, 0 or 1");
    ScGeom g;
    const bool touch =
        Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{axis, position, sense}, s.shape, pose(s, pos, ori), g);
    return result(touch, g);
}

bp::object contactBox(const Vector3r& center, const Vector3r& extents, const Eigen::Quaterniond& boxOri,
                      const PyPolyEllipsoid& s, const Vector3r& pos, const Eigen::Quaterniond& ori) {
    checkFinite(center, "center");
    checkFinite(extents, "extents");
    if (!(extents.array() > 0).all())
        throw std::invalid_argument("extents = (" + num(extents[0]) + ", " + num(extents[1]) + ", " +
                                    num(extents[2]) + ") must be > 0 (half-sizes)");
    checkRotation(boxOri, "boxOri");
    ScGeom g;
    const bool touch = Ig2_Box_PolyEllipsoid_ScGeom::go(Box{center, extents, boxOri.normalized()}, s.shape,
                                                        pose(s, pos, ori), g);
    return result(touch, g);
}

bp::object contactSphere(const Vector3r& center, Real radius, const PyPolyEllipsoid& s, const Vector3r& pos,
                         const Eigen::Quaterniond& ori) {
    checkFinite(center, "center");
    if (!(std::isfinite(radius) && radius > 0))
        throw std::invalid_argument("radius = " + num(radius) + " must be finite and > 0");
    ScGeom g;
    const bool touch =
        Ig2_Sphere_PolyEllipsoid_ScGeom::go(Sphere{center, radius}, s.shape, pose(s, pos, ori), g);
    return result(touch, g);
}

bp::object contactFacet(const Vector3r& v0, const Vector3r& v1, const Vector3r& v2, Real radius,
                        const PyPolyEllipsoid& s, const Vector3r& pos, const Eigen::Quaterniond& ori,
                        const bp::object& previousNormal) {
    Vector3r warm;
    const bool haveWarm = optionalDirection(previousNormal, "previousNormal", warm);
    if (haveWarm) warm.normalize();
    checkFinite(v0, "v0");
    checkFinite(v1, "v1");
    checkFinite(v2, "v2");
    if (!(std::isfinite(radius) && radius >= 0))
        throw std::invalid_argument("radius = " + num(radius) + " must be finite and >= 0");
    const Real scale = std::max({(v1 - v0).norm(), (v2 - v1).norm(), (v0 - v2).norm()});
    if (!((v1 - v0).cross(v2 - v0).norm() > 1e-12 * scale * scale))
        throw std::invalid_argument("v0, v1, v2 = a degenerate triangle (zero area)");
    ScGeom g;
    FacetFeature f;
    // branch1 from the triangle's incentre: the position utils.facet gives a YADE facet body.
    const Real a = (v2 - v1).norm(), b = (v0 - v2).norm(), cc = (v1 - v0).norm();
    const Vector3r bodyPos = (a * v0 + b * v1 + cc * v2) / (a + b + cc);
    // With a previous normal the solve stops at the first proof of separation (a contact is the same
    // bits either way; a separated pair is None either way).
    const bool touch =
        Ig2_Facet_PolyEllipsoid_ScGeom::go(Facet{{v0, v1, v2}, radius}, bodyPos, s.shape, pose(s, pos, ori),
                                           g, &f, haveWarm, haveWarm ? &warm : nullptr);
    const std::string feature = f.type == FacetFeature::Face   ? "face"
                                : f.type == FacetFeature::Edge ? "edge" + std::to_string(f.index)
                                                               : "vertex" + std::to_string(f.index);
    return result(touch, g, feature);
}

std::string repr(const PyBoundaryContact& c) {
    std::ostringstream s;
    s.precision(6);
    s << "<BoundaryContact penetrationDepth=" << c.penetrationDepth << " normal=(" << c.normal[0] << ", "
      << c.normal[1] << ", " << c.normal[2] << ")" << (c.feature.empty() ? "" : " feature=" + c.feature)
      << " converged=" << (c.converged ? "True" : "False") << ">";
    return s.str();
}

} // namespace

void exportBoundaryGeom() {
    using V = bp::return_value_policy<bp::return_by_value>;
    bp::class_<PyBoundaryContact>(
        "BoundaryContact",
        "Contact geometry of a boundary (body 1: wall, box, sphere, facet) and a poly-ellipsoid (body 2), "
        "with YADE "
        "ScGeom's meaning (returned by contactWall, contactBox, contactSphere, contactFacet).",
        bp::no_init)
        .def_readonly("penetrationDepth", &PyBoundaryContact::penetrationDepth,
                      "Overlap along the normal [m].")
        .add_property("normal", bp::make_getter(&PyBoundaryContact::normal, V()),
                      "Unit contact normal, global, from the boundary to the particle.")
        .add_property(
            "contactPoint", bp::make_getter(&PyBoundaryContact::contactPoint, V()),
            "Contact point, global [m]: on the wall plane for walls (as YADE's Ig2_Wall_Sphere_ScGeom), "
            "midway across the overlap otherwise.")
        .add_property(
            "branch1", bp::make_getter(&PyBoundaryContact::branch1, V()),
            "contactPoint - position of body 1 [m] (wall: position * e_axis; box and sphere: centre; "
            "facet: the triangle's incentre, where utils.facet puts the body).")
        .add_property("branch2", bp::make_getter(&PyBoundaryContact::branch2, V()),
                      "contactPoint - centroid of the particle [m].")
        .def_readonly("converged", &PyBoundaryContact::converged,
                      "False if a solver stopped before its tolerance: the numbers are then not a result.")
        .def_readonly("iterations", &PyBoundaryContact::iterations,
                      "Newton iterations spent (0 for closed forms).")
        .def_readonly(
            "feature", &PyBoundaryContact::feature,
            "Facets: 'face', 'edgeK' (v[K] to v[K+1]) or 'vertexK', the triangle feature touched; '' "
            "otherwise.")
        .def("__repr__", &repr);

    const char* poseDoc =
        " pos and ori are the particle's shape-frame pose: geometric centre [m] and rotation shape "
        "frame -> global (not YADE's State.pos/ori, the centroid and principal frame). Returns None "
        "when apart, else a BoundaryContact. ValueError names a NaN/inf or otherwise bad argument.";
    bp::def(
        "contactWall", &contactWall,
        (bp::arg("axis"), bp::arg("position"), bp::arg("sense"), bp::arg("shape"), bp::arg("pos"),
         bp::arg("ori")),
        (std::string("contactWall(axis, position, sense, shape, pos, ori) -> BoundaryContact or None\n\n"
                     "A YADE Wall (the plane x[axis] = position [m]; sense -1, 0, 1 as Wall.sense) against a "
                     "PolyEllipsoid (Ig2_Wall_PolyEllipsoid_ScGeom, closed form).") +
         poseDoc)
            .c_str());
    bp::def("contactBox", &contactBox,
            (bp::arg("center"), bp::arg("extents"), bp::arg("boxOri"), bp::arg("shape"), bp::arg("pos"),
             bp::arg("ori")),
            (std::string(
                 "contactBox(center, extents, boxOri, shape, pos, ori) -> BoundaryContact or None\n\n"
                 "A solid YADE Box (centre [m], half-sizes [m], orientation box frame -> global) against a "
                 "PolyEllipsoid (Ig2_Box_PolyEllipsoid_ScGeom).") +
             poseDoc)
                .c_str());
    bp::def("contactSphere", &contactSphere,
            (bp::arg("center"), bp::arg("radius"), bp::arg("shape"), bp::arg("pos"), bp::arg("ori")),
            (std::string("contactSphere(center, radius, shape, pos, ori) -> BoundaryContact or None\n\n"
                         "A YADE Sphere or GridNode (centre, radius [m]) against a PolyEllipsoid "
                         "(Ig2_Sphere_PolyEllipsoid_ScGeom).") +
             poseDoc)
                .c_str());
    bp::def(
        "contactFacet", &contactFacet,
        (bp::arg("v0"), bp::arg("v1"), bp::arg("v2"), bp::arg("radius"), bp::arg("shape"), bp::arg("pos"),
         bp::arg("ori"), bp::arg("previousNormal") = bp::object()),
        (std::string(
             "contactFacet(v0, v1, v2, radius, shape, pos, ori, previousNormal=None) -> BoundaryContact or "
             "None\n\n"
             "A triangle (global vertices [m]) swept by a ball of radius [m] (0: YADE Facet, > 0: PFacet) "
             "against a PolyEllipsoid (Ig2_Facet_PolyEllipsoid_ScGeom). One facet alone: on a mesh the "
             "engine keeps one contact per shared edge or vertex (geom/FacetContacts.hpp). "
             "previousNormal (a Vector3 from the facet to the particle, e.g. the pair's last normal) is "
             "tried first: a pair it still separates returns None at the cost of one support function; "
             "a contact is the same either way.\n\n"
             "    >>> c = contactFacet(v0, v1, v2, 0.001, shape, pos, ori)\n"
             "    >>> contactFacet(v0, v1, v2, 0.001, shape, pos, ori, previousNormal=c.normal)") +
         poseDoc)
            .c_str());
}

} // namespace pe::py
