#pragma once
// The Python AngularPolyEllipsoid: the shape with its mass properties and area computed once (they
// never change). Shared by the shape's bindings and the engine's, which takes the shape from Python.
#include "shape/AngularMassProperties.hpp"
#include "shape/AngularPolyEllipsoid.hpp"

namespace pe::py {

struct PyAngularPolyEllipsoid {
    AngularPolyEllipsoid shape;
    MassProperties mass;
    Real area;
    explicit PyAngularPolyEllipsoid(const AngularPolyEllipsoid& s)
        : shape(s), mass(massProperties(s)), area(surfaceArea(s)) {}
};

} // namespace pe::py
