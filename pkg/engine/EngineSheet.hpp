#pragma once
// EngineSheet: an ElasticSheet membrane (engine/ElasticSheet.hpp) in the engine's step, with no YADE
// body for any part of it. Its nodes and triangles take slots of their own in the registry, after
// every YADE body's, as a PFacet membrane's GridNodes and PFacets do (kinds Node and Facet, the
// triangles swept by the PFacet radius), so the poses, the broad phase, the pair list, the contact
// model (velocity at a contact point interpolated from the nodes') and the mesh rule (one contact
// where neighbouring triangles report the same one) serve it unchanged. Per step: the nodes' states
// are copied in from the sheet before the poses; after the force sums, each node's share of the
// contact forces (MembraneLoads: w_k F, which keeps resultant and moment; the torques of a thick
// PFacet's lever are dropped, the sheet's nodes carry none) goes to the sheet, which adds its
// elasticity and its own pressure and integrates its free nodes. Clamped nodes follow a wall: each
// step their velocity along the wall's axis is set to the wall's (the other components are the
// caller's), so they move as the wall does in that step.
// Ids: the triangles carry the YADE-like ids firstId + t (what contacts() reports as id1), the nodes
// firstId + numTriangles + i; the caller chooses firstId above every YADE id.
#include "base/Types.hpp"
#include "engine/BodyRegistry.hpp"
#include "engine/ElasticSheet.hpp"
#include "engine/ForceSums.hpp"

#include <array>
#include <memory>
#include <vector>

namespace pe {

class EngineSheet {
  public:
    // Adds the sheet's nodes, then its triangles, to registry. radius: the triangles' thickness
    // radius [length] (>= 0); material: an index of registry's materials; clamps: (node, wall slot)
    // pairs. Throws std::invalid_argument naming a wrong value (a sheet attached already, a node out
    // of range, a slot that is not a wall, an id range that overflows int).
    void attach(std::shared_ptr<ElasticSheet> sheet, Real radius, int material, int firstId,
                const std::vector<std::array<int, 2>>& clamps, BodyRegistry& registry);
    bool attached() const { return sheet_ != nullptr; }
    const std::shared_ptr<ElasticSheet>& sheet() const { return sheet_; }
    // The first of the sheet's slots (its nodes, then its triangles; the rest of the slots); -1 if
    // none is attached.
    int firstSlot() const { return firstSlot_; }
    int firstId() const { return firstId_; }
    // Before the poses: clamped velocities from the walls, then the nodes' states from the sheet.
    void statesIn(BodyRegistry& registry) const;
    // After the force sums: the nodes' contact loads to the sheet, then one sheet step of dt [time].
    void step(const ForceSums& sums, Real dt) const;

  private:
    std::shared_ptr<ElasticSheet> sheet_;
    int firstSlot_ = -1, firstId_ = 0;
    std::vector<std::array<int, 3>> clamps_; // node, wall slot, wall axis
};

} // namespace pe
