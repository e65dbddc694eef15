// ElasticSheet and cylinderSheet for the Python package (polyellipsoid.membrane's sheet membrane).
// Bulk data crosses as numpy arrays through the buffer protocol (no numpy headers): positions,
// velocities and forces out, velocities in, one call each.
#include "engine/ElasticSheet.hpp"
#include "engine/SheetMeshes.hpp"
#include "python/Exports.hpp"

#include <boost/python.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bp = boost::python;

namespace pe::py {

namespace {

std::vector<Vector3r> toVectors(const bp::object& seq, const char* what) {
    std::vector<Vector3r> out;
    const int n = int(bp::len(seq));
    out.reserve(n);
    for (int i = 0; i < n; ++i) {
        const bp::object p = seq[i];
        if (bp::len(p) != 3)
            throw std::invalid_argument(std::string(what) + ": entry " + std::to_string(i) +
                                        " is not 3 numbers");
        out.emplace_back(bp::extract<double>(p[0])(), bp::extract<double>(p[1])(),
                         bp::extract<double>(p[2])());
    }
    return out;
}

std::shared_ptr<ElasticSheet> makeSheet(const bp::object& nodes, const bp::object& triangles,
                                        const bp::object& masses, Real sheetStiffness, Real poisson) {
    std::vector<std::array<int, 3>> tris;
    const int nt = int(bp::len(triangles));
    for (int t = 0; t < nt; ++t) {
        const bp::object x = triangles[t];
        if (bp::len(x) != 3)
            throw std::invalid_argument("ElasticSheet: triangle " + std::to_string(t) +
                                        " is not 3 node indices");
        tris.push_back({bp::extract<int>(x[0])(), bp::extract<int>(x[1])(), bp::extract<int>(x[2])()});
    }
    std::vector<Real> m;
    const int nm = int(bp::len(masses));
    for (int i = 0; i < nm; ++i)
        m.push_back(bp::extract<double>(masses[i])());
    return std::make_shared<ElasticSheet>(toVectors(nodes, "ElasticSheet: nodes"), std::move(tris),
                                          std::move(m), sheetStiffness, poisson);
}

// A new numpy array (numpy.empty) of n x width doubles, filled by fill(data).
template <class Fill> bp::object newArray(int n, int width, Fill fill) {
    bp::object empty = bp::import("numpy").attr("empty");
    bp::object a = empty(bp::make_tuple(n, width), "float64");
    Py_buffer view;
    if (PyObject_GetBuffer(a.ptr(), &view, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE | PyBUF_FORMAT) != 0)
        bp::throw_error_already_set();
    const bool fits =
        view.itemsize == Py_ssize_t(sizeof(double)) && view.len == Py_ssize_t(sizeof(double)) * n * width;
    double* data = static_cast<double*>(view.buf);
    PyBuffer_Release(&view);
    if (!fits) throw std::logic_error("ElasticSheet: numpy gave an array of another layout");
    fill(data);
    return a;
}

bp::object vectorsArray(const std::vector<Vector3r>& v) {
    return newArray(int(v.size()), 3, [&](double* d) {
        for (std::size_t i = 0; i < v.size(); ++i)
            for (int k = 0; k < 3; ++k)
                d[3 * i + k] = v[i][k];
    });
}

bp::object positions(const ElasticSheet& s) {
    return vectorsArray(s.positions());
}
bp::object velocities(const ElasticSheet& s) {
    return vectorsArray(s.velocities());
}
bp::object forces(const ElasticSheet& s) {
    return vectorsArray(s.forces());
}
bp::object referencePositions(const ElasticSheet& s) {
    return vectorsArray(s.referencePositions());
}

// Element stresses, row t the 9 entries of triangle t's Cauchy stress resultant (row-major) [N/m].
bp::object elementStresses(const ElasticSheet& s) {
    return newArray(s.numTriangles(), 9, [&](double* d) {
        for (int t = 0; t < s.numTriangles(); ++t) {
            const Matrix3r m = s.elementStress(t);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    d[9 * t + 3 * i + j] = m(i, j);
        }
    });
}

// velocities: a C-contiguous float64 array of numNodes x 3 (numpy.ascontiguousarray), for the nodes
// in `nodes` (a list of indices) or all when nodes is None.
void setVelocities(ElasticSheet& s, const bp::object& array, const bp::object& nodes) {
    Py_buffer view;
    if (PyObject_GetBuffer(array.ptr(), &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) != 0)
        bp::throw_error_already_set();
    const bool ok =
        view.itemsize == Py_ssize_t(sizeof(double)) && view.format && std::string(view.format) == "d";
    const Py_ssize_t n = view.len / Py_ssize_t(sizeof(double));
    std::vector<double> v(static_cast<const double*>(view.buf),
                          static_cast<const double*>(view.buf) + (ok ? n : 0));
    PyBuffer_Release(&view);
    if (!ok) throw std::invalid_argument("ElasticSheet.setVelocities: velocities must be float64");
    if (n != 3 * Py_ssize_t(s.numNodes()))
        throw std::invalid_argument("ElasticSheet.setVelocities: " + std::to_string(n) + " numbers for " +
                                    std::to_string(s.numNodes()) + " nodes (need 3 a node)");
    if (nodes.is_none()) {
        for (int i = 0; i < s.numNodes(); ++i)
            s.setVelocity(i, Vector3r(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
    } else {
        const int m = int(bp::len(nodes));
        for (int k = 0; k < m; ++k) {
            const int i = bp::extract<int>(nodes[k])();
            if (i < 0 || i >= s.numNodes()) s.isFixed(i); // throws, naming the node
            s.setVelocity(i, Vector3r(v[3 * i], v[3 * i + 1], v[3 * i + 2]));
        }
    }
}

void setFixedNodes(ElasticSheet& s, const bp::object& nodes, bool fixed) {
    const int m = int(bp::len(nodes));
    for (int k = 0; k < m; ++k)
        s.setFixed(bp::extract<int>(nodes[k])(), fixed);
}

bp::tuple cylinderStress(const ElasticSheet& s, const Vector3r& point, const Vector3r& dir) {
    const ElasticSheet::CylinderStress c = s.cylinderStress(point, dir);
    return bp::make_tuple(c.hoop, c.axial);
}

bp::list triangles(const ElasticSheet& s) {
    bp::list l;
    for (int t = 0; t < s.numTriangles(); ++t) {
        const std::array<int, 3>& n = s.triangle(t);
        l.append(bp::make_tuple(n[0], n[1], n[2]));
    }
    return l;
}

// (nodes as (x, y, z) tuples, triangles as index triples, nCirc, nRings).
bp::tuple cylinder(Real nodeRadius, Real height, int nCirc, const Vector3r& base) {
    const SheetMesh m = cylinderSheet(nodeRadius, height, nCirc, base);
    bp::list nodes, tris;
    for (const Vector3r& x : m.nodes)
        nodes.append(bp::make_tuple(x[0], x[1], x[2]));
    for (const std::array<int, 3>& t : m.triangles)
        tris.append(bp::make_tuple(t[0], t[1], t[2]));
    return bp::make_tuple(nodes, tris, m.nCirc, m.nRings);
}

} // namespace

void exportSheet() {
    bp::class_<ElasticSheet, std::shared_ptr<ElasticSheet>, boost::noncopyable>(
        "ElasticSheet",
        "A thin elastic membrane of constant-strain triangles (engine/ElasticSheet.hpp), integrated by the "
        "engine it is attached to (EngineCore.attachSheet). Positions [m], velocities [m/s], forces [N] "
        "as numpy arrays.",
        bp::no_init)
        .def("__init__",
             bp::make_constructor(&makeSheet, bp::default_call_policies(),
                                  (bp::arg("nodes"), bp::arg("triangles"), bp::arg("masses"),
                                   bp::arg("sheetStiffness"), bp::arg("poisson"))),
             "nodes: (x, y, z) [m]; triangles: index triples wound consistently; masses [kg] per node; "
             "sheetStiffness Et [N/m]; poisson [-].")
        .def("numNodes", &ElasticSheet::numNodes)
        .def("numTriangles", &ElasticSheet::numTriangles)
        .def("triangles", &triangles, "Node index triples.")
        .def("positions", &positions, "Current node positions (numNodes x 3) [m].")
        .def("referencePositions", &referencePositions, "Reference (unstressed) node positions [m].")
        .def("velocities", &velocities, "Node velocities at the last half step (numNodes x 3) [m/s].")
        .def("forces", &forces,
             "Total force on each node at the last step [N]; on a clamped node, on its support.")
        .def("elementStresses", &elementStresses,
             "Cauchy stress resultant per triangle, 9 entries a row [N/m].")
        .def("cylinderStress", &cylinderStress, (bp::arg("axisPoint"), bp::arg("axisDirection")),
             "(hoop, axial) mean stress resultants [N/m] about the axis.")
        .def("setVelocities", &setVelocities, (bp::arg("velocities"), bp::arg("nodes") = bp::object()),
             "Velocities (numNodes x 3 float64, C order) [m/s] of the nodes listed (None: all).")
        .def("setFixed", &setFixedNodes, (bp::arg("nodes"), bp::arg("fixed")),
             "Clamp (fixed=True) or free these nodes.")
        .def("isFixed", &ElasticSheet::isFixed, bp::arg("node"))
        .def("resetReference", &ElasticSheet::resetReference,
             "The current shape becomes the unstressed one (velocities kept).")
        .def("setPressure", &ElasticSheet::setPressure, bp::arg("pressure"),
             "Pressure [Pa] on the front of the faces (their winding's side).")
        .def("pressure", &ElasticSheet::pressure)
        .def("windingSense", &ElasticSheet::windingSense, (bp::arg("axisPoint"), bp::arg("axisDirection")),
             "+1 if the faces point away from the axis, -1 if towards it.")
        .def("setDamping", &ElasticSheet::setDamping, bp::arg("damping"), "NewtonIntegrator's damping [-].")
        .def("damping", &ElasticSheet::damping)
        .def("criticalTimeStep", &ElasticSheet::criticalTimeStep, "Stable time step of the free nodes [s].")
        .def("elasticEnergy", &ElasticSheet::elasticEnergy, "[J]")
        .def("kineticEnergy", &ElasticSheet::kineticEnergy, "[J]")
        .def(
            "stateToText", &ElasticSheet::stateToText,
            "The whole sheet as text (hexadecimal doubles), for checkpoints: ElasticSheet.fromText reads it.")
        .def("fromText", &ElasticSheet::fromText, bp::arg("text"),
             "The sheet a stateToText() text describes; ValueError naming the record of a corrupt one.")
        .staticmethod("fromText");
    bp::def("cylinderSheet", &cylinder,
            (bp::arg("nodeRadius"), bp::arg("height"), bp::arg("nCirc"), bp::arg("base")),
            "(nodes, triangles, nCirc, nRings) of membrane.cylindricalMembrane's layout "
            "(engine/SheetMeshes.hpp).");
}

} // namespace pe::py
