// Module _polyellipsoid: the compiled half of the Python package polyellipsoid.
// Vector3, Quaternion, Matrix3 cross this boundary through YADE's own Boost.Python converters
// (YADE's minieigenHP must be imported first; the package does that).
#include "python/Exports.hpp"

#include <boost/python.hpp>

BOOST_PYTHON_MODULE(_polyellipsoid) {
    boost::python::docstring_options doc(true, true, false);
    pe::py::exportShape();
    pe::py::exportAngularShape();
    pe::py::exportGeom();
    pe::py::exportBoundaryGeom();
    pe::py::exportLaw();
    pe::py::exportSheet();
    pe::py::exportEngine();
    pe::py::exportDriver();
}
