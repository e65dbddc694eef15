#pragma once
// Checks on values entering from Python: each failure is a std::invalid_argument (a Python
// ValueError) that names the argument and its value.
#include "shape/PolyEllipsoid.hpp"

#include <array>
#include <boost/python/object.hpp>
#include <string>

namespace pe::py {

Real checkFinite(Real v, const char* name);
const Vector3r& checkFinite(const Vector3r& v, const char* name);
// Finite and not zero.
const Vector3r& checkDirection(const Vector3r& v, const char* name);
// None (false) or a Vector3 direction into out (true), checked as checkDirection.
bool optionalDirection(const boost::python::object& v, const char* name, Vector3r& out);
// A sequence of six numbers.
std::array<Real, 6> toArray6(const boost::python::object& seq, const char* name);

} // namespace pe::py
