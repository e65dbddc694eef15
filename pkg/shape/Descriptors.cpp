#include "shape/Descriptors.hpp"

#include "shape/MassProperties.hpp"

#include <algorithm>
#include <boost/math/special_functions/ellint_rg.hpp>
#include <cmath>

namespace pe {

Real surfaceArea(const PolyEllipsoid& shape) {
    Real area = 0;
    for (int k = 0; k < 8; ++k) {
        const Vector3r D = shape.octantAxes(Vector3r((k & 1) ? -1 : 1, (k & 2) ? -1 : 1, (k & 4) ? -1 : 1));
        const Real a2 = D[0] * D[0], b2 = D[1] * D[1], c2 = D[2] * D[2];
        area += 4 * M_PI * boost::math::ellint_rg(b2 * c2, c2 * a2, a2 * b2) / 8;
    }
    return area;
}

Real equivalentRadius(const PolyEllipsoid& shape) {
    return std::cbrt(3 * massProperties(shape).volume / (4 * M_PI));
}

Real sphericity(const PolyEllipsoid& shape) {
    const Real r = equivalentRadius(shape);
    return 4 * M_PI * r * r / surfaceArea(shape);
}

Eigen::Vector2d aspectRatios(const PolyEllipsoid& shape) {
    const auto& s = shape.semiAxes();
    Real L[3] = {s[0] + s[1], s[2] + s[3], s[4] + s[5]};
    std::sort(L, L + 3);
    return {L[2] / L[0], L[1] / L[2]};
}

} // namespace pe
