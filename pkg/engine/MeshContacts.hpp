#pragma once
// MeshContacts: the mesh-duplicate rule in the step. Where neighbouring facets of a mesh each
// report the same contact with a particle (at a shared edge or vertex), only one is kept
// (geom/FacetContacts.hpp has the rule); the dropped ones are no contacts this step, as if their
// narrow phase had found none.
//
// An angular particle's face on a flat patch of the mesh (coplanar facets) overlaps each of them in
// a part of its face patch, and each facet's contact has its own part's centroid as its point. The
// rule keeps one of those face contacts; its point then moves to the area centroid of all the
// parts (each one's patch area, ScGeom::patchArea), and its torques by the moment of its force
// about the move, so that the weight of a face resting across a shared edge acts at the face
// patch's centre, as on a single facet or a wall, not at a part's. (Its shear increment this step
// was taken at the part's point: the difference is the spin times the move, and nothing for a
// particle at rest.)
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
    void select(std::vector<EnginePair>& pairs, std::vector<EngineContact>& contacts,
                const EngineBodies& bodies, const std::vector<Facet>& facets,
                std::vector<ContactForces>& forces, std::vector<int>& live, ContactCounts& counts);

  private:
    std::vector<int> byParticle_;       // the facet contacts, by particle then pair order
    std::vector<FacetContactRef> refs_; // one particle's facet contacts
    std::unique_ptr<bool[]> keep_;      // beside refs_: whether each one is kept
    std::vector<int> group_;            // an angular particle's facet contacts (pair indices)
    std::size_t keepSize_ = 0;
};

} // namespace pe
