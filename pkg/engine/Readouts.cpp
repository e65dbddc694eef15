#include "engine/Readouts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pe {

namespace {
constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
}

Matrix3r loveWeberStress(const PolyEllipsoidEngine& e, Real volume) {
    Matrix3r s = Matrix3r::Zero();
    const auto& kind = e.bodies().kind;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& c = e.pairs()[i];
        if (!c.real) continue;
        const Vector3r& f2 = e.pairForces(i).force2;
        const ScGeom& g = e.contactOf(i).geom;
        if (isParticle(kind[c.b1])) s -= f2 * g.branch1.transpose();
        if (isParticle(kind[c.b2])) s += f2 * g.branch2.transpose();
    }
    return s / volume;
}

Matrix3r fabricTensor(const PolyEllipsoidEngine& e, int* count) {
    Matrix3r F = Matrix3r::Zero();
    int n = 0;
    const auto& kind = e.bodies().kind;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& c = e.pairs()[i];
        if (!c.real || !isParticle(kind[c.b1])) continue;
        const Vector3r& normal = e.contactOf(i).geom.normal;
        F += normal * normal.transpose();
        ++n;
    }
    if (count) *count = n;
    return n ? Matrix3r(F / n) : Matrix3r(Matrix3r::Zero());
}

Real coordinationNumber(const PolyEllipsoidEngine& e, bool withBoundaries, bool skipFree) {
    const EngineBodies& b = e.bodies();
    std::vector<int> n(b.size(), 0);
    for (const EnginePair& c : e.pairs()) {
        if (!c.real) continue;
        const bool p1 = isParticle(b.kind[c.b1]), p2 = isParticle(b.kind[c.b2]);
        if (p1 && p2) {
            ++n[c.b1];
            ++n[c.b2];
        } else if (withBoundaries) {
            ++n[p1 ? c.b1 : c.b2]; // a pair has at least one poly-ellipsoid
        }
    }
    long sum = 0, N = 0, N0 = 0, N1 = 0;
    for (int s = 0; s < b.size(); ++s) {
        if (!isParticle(b.kind[s])) continue;
        sum += n[s];
        ++N;
        N0 += n[s] == 0;
        N1 += n[s] == 1;
    }
    if (!skipFree) return N > 0 ? Real(sum) / Real(N) : nan;
    const long free = N - N0 - N1;
    return free > 0 ? Real(sum - N1) / Real(free) : nan;
}

Real unbalancedForce(const PolyEllipsoidEngine& e, const std::vector<Vector3r>& resultants,
                     bool useMaxForce) {
    Real sumF = 0, maxF = 0;
    for (const Vector3r& f : resultants) {
        const Real x = f.norm();
        sumF += x;
        maxF = std::max(maxF, x);
    }
    Real sumC = 0;
    long nC = 0;
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        if (!e.pairs()[i].real) continue;
        sumC += e.pairForces(i).force2.norm();
        ++nC;
    }
    if (resultants.empty() || nC == 0 || sumC == 0) return nan;
    const Real meanF = sumF / Real(resultants.size());
    return (useMaxForce ? maxF : meanF) / (sumC / Real(nC));
}

} // namespace pe
