#include "engine/MembraneLoads.hpp"

#include "engine/Membrane.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pe {

void MembraneLoads::setPressure(const std::vector<int>& slots, Real pressure, const Vector3r& axisPoint,
                                const Vector3r& axisDir, const EngineBodies& bodies) {
    if (!std::isfinite(pressure))
        throw std::invalid_argument("membrane pressure = " + std::to_string(pressure) + " must be finite");
    if (!(axisPoint.allFinite() && axisDir.allFinite() && axisDir.norm() > 0))
        throw std::invalid_argument(
            "membrane pressure: the axis point and a non-zero direction must be finite");
    for (int s : slots)
        if (s < 0 || s >= bodies.size() || !bodies.isPFacet(s))
            throw std::invalid_argument("membrane pressure: slot " + std::to_string(s) + " is not a PFacet");
    pressureFacets_ = slots;
    pressureSense_.assign(slots.size(), 0);
    pressure_ = pressure;
    pressureAxisPoint_ = axisPoint;
    pressureAxisDir_ = axisDir.normalized();
}

void MembraneLoads::adoptSenses(const MembraneLoads& from, const std::vector<int>& slotMap) {
    if (pressureFacets_.empty() || from.pressureFacets_.empty()) return;
    int n = 0;
    for (int s : pressureFacets_)
        n = std::max(n, s + 1);
    std::vector<int> senseOf(n, 0);
    for (std::size_t i = 0; i < from.pressureFacets_.size(); ++i) {
        const int old = from.pressureFacets_[i];
        const int s = old < int(slotMap.size()) ? slotMap[old] : -1;
        if (s >= 0 && s < n) senseOf[s] = from.pressureSense_[i];
    }
    for (std::size_t i = 0; i < pressureFacets_.size(); ++i)
        if (pressureSense_[i] == 0) pressureSense_[i] = senseOf[pressureFacets_[i]];
}

void MembraneLoads::addLoads(const std::vector<EnginePair>& pairs, const std::vector<EngineContact>& contacts,
                             const std::vector<ContactForces>& forces, const EngineBodies& bodies,
                             bool hasFacets, const std::vector<Facet>& facets, ForceSums& sums) {
    if (!valid_) {
        facetPairs_.clear();
        if (hasFacets)
            for (int i = 0; i < int(pairs.size()); ++i)
                if (bodies.isPFacet(pairs[i].b1)) facetPairs_.push_back(i);
        valid_ = true;
    }
    for (int i : facetPairs_) {
        const EnginePair& p = pairs[i];
        if (p.real)
            addOnNodes(p.b1, contacts[p.contact].geom.contactPoint, -forces[p.contact].force2, bodies, facets,
                       sums);
    }
    if (!pressureFacets_.empty()) addPressure(bodies, facets, sums);
}

void MembraneLoads::addOnNodes(int s, const Vector3r& point, const Vector3r& force,
                               const EngineBodies& bodies, const std::vector<Facet>& facets,
                               ForceSums& sums) const {
    const Facet& f = facets[s];
    const NodeLoads l = splitOnNodes({f.v[0], f.v[1], f.v[2]}, point, force);
    for (int k = 0; k < 3; ++k) {
        const int n = bodies.facetNodes[s][k];
        sums.addForce(n, l.force[k]);
        sums.addTorque(n, l.torque[k]);
    }
}

void MembraneLoads::addPressure(const EngineBodies& bodies, const std::vector<Facet>& facets,
                                ForceSums& sums) {
    for (std::size_t i = 0; i < pressureFacets_.size(); ++i) {
        const int s = pressureFacets_[i];
        const Facet& f = facets[s];
        const std::array<Vector3r, 3> v{f.v[0], f.v[1], f.v[2]};
        if (pressureSense_[i] == 0) pressureSense_[i] = outwardSense(v, pressureAxisPoint_, pressureAxisDir_);
        // Inward: against the outward area vector; a third on each node (the pressure is uniform).
        const Vector3r f3 = (-pressure_ * pressureSense_[i] / 3.0) * areaVector(v);
        for (int k = 0; k < 3; ++k)
            sums.addForce(bodies.facetNodes[s][k], f3);
    }
}

} // namespace pe
