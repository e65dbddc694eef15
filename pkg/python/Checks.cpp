#include "python/Checks.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace bp = boost::python;

namespace pe::py {

namespace {
std::string str(const Vector3r& v) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
    return s.str();
}
} // namespace

Real checkFinite(Real v, const char* name) {
    if (!std::isfinite(v)) {
        std::ostringstream s;
        s << name << " = " << v << " must be finite";
        throw std::invalid_argument(s.str());
    }
    return v;
}

const Vector3r& checkFinite(const Vector3r& v, const char* name) {
    if (!v.allFinite()) throw std::invalid_argument(std::string(name) + " = " + str(v) + " must be finite");
    return v;
}

const Vector3r& checkDirection(const Vector3r& v, const char* name) {
    checkFinite(v, name);
    if (v.squaredNorm() == 0)
        throw std::invalid_argument(std::string(name) + " = (0, 0, 0) is not a direction");
    return v;
}

bool optionalDirection(const bp::object& v, const char* name, Vector3r& out) {
    if (v.is_none()) return false;
    bp::extract<Vector3r> x(v);
    if (!x.check()) throw std::invalid_argument(std::string(name) + " must be None or a Vector3");
    out = checkDirection(x(), name);
    return true;
}

std::array<Real, 6> toArray6(const bp::object& seq, const char* name) {
    const std::string what = bp::extract<std::string>(bp::str(seq))();
    if (!PyObject_HasAttrString(seq.ptr(), "__len__") || bp::len(seq) != 6)
        throw std::invalid_argument(std::string(name) + " = " + what +
                                    " must be six numbers (a+, a-, b+, b-, c+, c-)");
    std::array<Real, 6> a;
    for (int i = 0; i < 6; ++i) {
        bp::extract<Real> x(seq[i]);
        if (!x.check())
            throw std::invalid_argument(std::string(name) + " = " + what + ": item " + std::to_string(i) +
                                        " is not a number");
        a[i] = x();
    }
    return a;
}

} // namespace pe::py
