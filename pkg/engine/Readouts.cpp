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
    const Ownership& own = e.ownership();
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& c = e.pairs()[i];
        if (!c.real) continue;
        const Vector3r& f2 = e.pairForces(i).force2;
        const ScGeom& g = e.contactOf(i).geom;
        if (isParticle(kind[c.b1]) && own.local(c.b1)) s -= f2 * g.branch1.transpose();
        if (isParticle(kind[c.b2]) && own.local(c.b2)) s += f2 * g.branch2.transpose();
    }
    return s / volume;
}

Matrix3r fabricTensor(const PolyEllipsoidEngine& e, int* count) {
    Matrix3r F = Matrix3r::Zero();
    int n = 0;
    const auto& kind = e.bodies().kind;
    const Ownership& own = e.ownership();
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        const EnginePair& c = e.pairs()[i];
        if (!c.real || !isParticle(kind[c.b1]) || !own.counts(c)) continue;
        const Vector3r& normal = e.contactOf(i).geom.normal;
        F += normal * normal.transpose();
        ++n;
    }
    if (count) *count = n;
    return n ? Matrix3r(F / n) : Matrix3r(Matrix3r::Zero());
}

CoordinationCounts coordinationCounts(const PolyEllipsoidEngine& e, bool withBoundaries) {
    const EngineBodies& b = e.bodies();
    const Ownership& own = e.ownership();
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
    CoordinationCounts c;
    for (int s = 0; s < b.size(); ++s) {
        if (!isParticle(b.kind[s]) || !own.local(s)) continue;
        c.sum += n[s];
        ++c.N;
        c.N0 += n[s] == 0;
        c.N1 += n[s] == 1;
    }
    return c;
}

Real coordinationFromCounts(const CoordinationCounts& c, bool skipFree) {
    if (!skipFree) return c.N > 0 ? Real(c.sum) / Real(c.N) : nan;
    const long free = c.N - c.N0 - c.N1;
    return free > 0 ? Real(c.sum - c.N1) / Real(free) : nan;
}

Real coordinationNumber(const PolyEllipsoidEngine& e, bool withBoundaries, bool skipFree) {
    return coordinationFromCounts(coordinationCounts(e, withBoundaries), skipFree);
}

UnbalancedSums unbalancedSums(const PolyEllipsoidEngine& e, const std::vector<Vector3r>& resultants) {
    UnbalancedSums u;
    for (const Vector3r& f : resultants) {
        const Real x = f.norm();
        u.sumF += x;
        u.maxF = std::max(u.maxF, x);
    }
    u.nF = long(resultants.size());
    const Ownership& own = e.ownership();
    for (std::size_t i = 0; i < e.pairs().size(); ++i) {
        if (!e.pairs()[i].real || !own.counts(e.pairs()[i])) continue;
        u.sumC += e.pairForces(i).force2.norm();
        ++u.nC;
    }
    return u;
}

Real unbalancedFromSums(const UnbalancedSums& u, bool useMaxForce) {
    if (u.nF == 0 || u.nC == 0 || u.sumC == 0) return nan;
    const Real meanF = u.sumF / Real(u.nF);
    return (useMaxForce ? u.maxF : meanF) / (u.sumC / Real(u.nC));
}

Real unbalancedForce(const PolyEllipsoidEngine& e, const std::vector<Vector3r>& resultants,
                     bool useMaxForce) {
    return unbalancedFromSums(unbalancedSums(e, resultants), useMaxForce);
}

} // namespace pe
