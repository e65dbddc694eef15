#include "shape/AngularMassProperties.hpp"

namespace pe {

MassProperties massProperties(const AngularPolyEllipsoid& shape) {
    Real V = 0;
    Vector3r first = Vector3r::Zero();
    Matrix3r S = Matrix3r::Zero();
    for (const auto& f : shape.mesh().faces()) {
        const Vector3r a = shape.vertex(f[0]), b = shape.vertex(f[1]), c = shape.vertex(f[2]);
        const Real v = a.dot(b.cross(c)) / 6;
        const Vector3r sum = a + b + c;
        V += v;
        first += v / 4 * sum;
        S += v / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    }
    return massPropertiesFromMoments(V, first, S);
}

Real surfaceArea(const AngularPolyEllipsoid& shape) {
    Real A = 0;
    for (const auto& f : shape.mesh().faces()) {
        const Vector3r a = shape.vertex(f[0]);
        A += (shape.vertex(f[1]) - a).cross(shape.vertex(f[2]) - a).norm() / 2;
    }
    return A;
}

} // namespace pe
