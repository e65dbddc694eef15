#pragma once
// The core's basic numeric types, in a header of their own so that a file needing only numbers and
// vectors does not pull in the particle's shape. Double precision throughout: YADE's Debian build
// is double, and its Boost.Python converters for Vector3 and Matrix3 are Eigen types over double.
#include <Eigen/Core>

namespace pe {

using Real = double;
using Vector3r = Eigen::Vector3d;
using Matrix3r = Eigen::Matrix3d;

} // namespace pe
