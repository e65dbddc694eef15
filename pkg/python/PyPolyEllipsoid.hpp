#pragma once
// The Python PolyEllipsoid: the shape with its mass properties computed once (they are asked for
// often and never change). Shared by every binding file that takes a shape from Python.
#include "shape/MassProperties.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe::py {

struct PyPolyEllipsoid {
    PolyEllipsoid shape;
    MassProperties mass;
    explicit PyPolyEllipsoid(const PolyEllipsoid& s) : shape(s), mass(massProperties(s)) {}
};

} // namespace pe::py
