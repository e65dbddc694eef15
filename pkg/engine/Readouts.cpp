#include "engine/Readouts.hpp"

#include <cmath>
#include <limits>

namespace pe {

Matrix3r loveWeberStress(const PolyEllipsoidEngine& e, Real volume) {
    Matrix3r s = Matrix3r::Zero();
    const auto& kind = e.bodies().kind;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EngineContact& c = e.pairs()[i];
        if (!c.real) continue;
        const Vector3r& f2 = e.pairForces(i).force2;
        if (kind[c.b1] == BodyKind::PolyEllipsoid) s -= c.geom.branch1 * f2.transpose();
        if (kind[c.b2] == BodyKind::PolyEllipsoid) s += c.geom.branch2 * f2.transpose();
    }
    return s / volume;
}

Matrix3r fabricTensor(const PolyEllipsoidEngine& e, int* count) {
    Matrix3r F = Matrix3r::Zero();
    int n = 0;
    const auto& kind = e.bodies().kind;
    for (const EngineContact& c : e.pairs()) {
        if (!c.real || kind[c.b1] != BodyKind::PolyEllipsoid) continue;
        F += c.geom.normal * c.geom.normal.transpose();
        ++n;
    }
    if (count) *count = n;
    return n ? Matrix3r(F / n) : Matrix3r(Matrix3r::Zero());
}

Real unbalancedForce(const PolyEllipsoidEngine& e, const Vector3r& gravity) {
    Real sumF = 0, sumC = 0;
    int nP = 0, nC = 0;
    const EngineBodies& b = e.bodies();
    for (int s = 0; s < b.size(); ++s) {
        if (b.kind[s] != BodyKind::PolyEllipsoid) continue;
        sumF += (e.force(s) + b.mass[s] * gravity).norm();
        ++nP;
    }
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        if (!e.pairs()[i].real) continue;
        sumC += e.pairForces(i).force2.norm();
        ++nC;
    }
    if (nP == 0 || nC == 0 || sumC == 0) return std::numeric_limits<Real>::quiet_NaN();
    return (sumF / nP) / (sumC / nC);
}

} // namespace pe
