#pragma once
// MembraneLoads: a PFacet membrane's part of the step's force sums. A PFacet has no mass of its
// own, so its contacts' forces go to its three nodes (engine/Membrane.hpp splits them), and the
// confining pressure, an engine setting, acts on each facet of the membrane along its current
// inward normal, a third on each node.
#include "base/Types.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "engine/ForceSums.hpp"
#include "law/ContactForces.hpp"
#include "shape/Boundaries.hpp"

#include <vector>

namespace pe {

class MembraneLoads {
  public:
    // PolyEllipsoidEngine::setMembranePressure (its header documents it), checked against bodies.
    void setPressure(const std::vector<int>& pfacetSlots, Real pressure, const Vector3r& axisPoint,
                     const Vector3r& axisDir, const EngineBodies& bodies);
    // Adds to sums, in this order: the forces of this step's PFacet contacts on their nodes, in pair
    // order, then the pressure (facets: per slot, the facets' global triangles; forces: per contact
    // record).
    void addLoads(const std::vector<EnginePair>& pairs, const std::vector<EngineContact>& contacts,
                  const std::vector<ContactForces>& forces, const EngineBodies& bodies, bool hasFacets,
                  const std::vector<Facet>& facets, ForceSums& sums);
    // After PolyEllipsoidEngine::adoptContacts: each pressure facet that `from` loaded too (slotMap:
    // from's slot -> this one's, -1 if gone) keeps the inward sense `from` fixed for it.
    void adoptSenses(const MembraneLoads& from, const std::vector<int>& slotMap);
    // The pair list changed: the next addLoads finds the PFacets' pairs again.
    void invalidate() { valid_ = false; }

  private:
    void addOnNodes(int pfacet, const Vector3r& point, const Vector3r& force, const EngineBodies& bodies,
                    const std::vector<Facet>& facets, ForceSums& sums) const;
    void addPressure(const EngineBodies& bodies, const std::vector<Facet>& facets, ForceSums& sums);

    std::vector<int> facetPairs_; // the pairs whose body 1 is a PFacet, while valid_
    bool valid_ = false;
    // The pressure's facets, their outward sense (0 until the first step fixes it), the axis.
    std::vector<int> pressureFacets_;
    std::vector<int> pressureSense_;
    Real pressure_ = 0; // [force/length^2]
    Vector3r pressureAxisPoint_ = Vector3r::Zero(), pressureAxisDir_ = Vector3r::UnitZ();
};

} // namespace pe
