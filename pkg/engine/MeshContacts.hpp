#pragma once
// MeshContacts: the mesh-duplicate rule in the step. Where neighbouring facets of a mesh each
// report the same contact with a particle (at a shared edge or vertex), only one is kept
// (geom/FacetContacts.hpp has the rule); the dropped ones are no contacts this step, as if their
// narrow phase had found none.
#include "engine/ContactModel.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineContact.hpp"
#include "geom/FacetContacts.hpp"
#include "law/ContactForces.hpp"
#include "shape/Boundaries.hpp"

#include <memory>
#include <vector>

namespace pe {

class MeshContacts {
  public:
    // Drops the duplicates among this step's facet contacts (facets: per slot, the facets' global
    // triangles); a dropped pair is no longer real, its forces (by its contact record) are zeroed,
    // live[i] = -1, and counts loses it (and its creation). Allocates nothing once its buffers have
    // grown to the largest step.
    void select(std::vector<EnginePair>& pairs, const std::vector<EngineContact>& contacts,
                const EngineBodies& bodies, const std::vector<Facet>& facets,
                std::vector<ContactForces>& forces, std::vector<int>& live, ContactCounts& counts);

  private:
    std::vector<int> byParticle_;       // the facet contacts, by particle then pair order
    std::vector<FacetContactRef> refs_; // one particle's facet contacts
    std::unique_ptr<bool[]> keep_;      // beside refs_: whether each one is kept
    std::size_t keepSize_ = 0;
};

} // namespace pe
