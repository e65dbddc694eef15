#pragma once
// BodyRegistry: the bodies an engine is given, each checked where it enters (an error names the
// value it refuses), and the part each one plays in a step, sorted out once: poly-ellipsoids,
// walls (met by a sweep, not the broad phase), passive boundaries (in the broad phase, but their
// mutual pairs are YADE's business), membrane nodes (no geometry of their own).
#include "base/Types.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/MemoryUse.hpp"
#include "law/FrictMat.hpp"
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/PolyEllipsoid.hpp"

#include <array>
#include <cstddef>
#include <unordered_map>
#include <utility>
#include <vector>

namespace pe {

// Everything but a particle (smooth or angular poly-ellipsoid): a body only particles are paired with.
inline bool isBoundary(BodyKind k) {
    return !isParticle(k);
}

class BodyRegistry {
  public:
    // PolyEllipsoidEngine's add* (its header documents them): each returns the body's slot.
    int addMaterial(const FrictMat& m);
    int addPolyEllipsoid(int id, const PolyEllipsoid& shape, int material, Real mass);
    // An angular poly-ellipsoid (beside smooth ones or not: Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom).
    int addAngularPolyEllipsoid(int id, const AngularPolyEllipsoid& shape, int material, Real mass);
    int addSphere(int id, Real radius, int material, Real mass);
    int addBox(int id, const Vector3r& extents, int material);
    int addFacet(int id, const std::array<Vector3r, 3>& vertices, Real radius, int material);
    int addWall(int id, int axis, int sense, int material);
    int addNode(int id, Real mass);
    int addPFacet(int id, const std::array<int, 3>& nodeSlots, Real radius, int material);

    // Room for n bodies in all, so that a large body set's arrays are allocated once, at their size.
    void reserve(int n);

    void setState(int slot, const BodyState& s) { bodies_.state[slot] = s; }
    const EngineBodies& bodies() const { return bodies_; }
    // Smallest least semi-axis (or sphere radius) of the particles [length]; +inf without any.
    Real smallestSize() const;

    // The roles below are sorted out by sortRoles, and current while no body was added since.
    void sortRoles();
    bool rolesCurrent() const { return int(inBroad_.size()) == bodies_.size(); }
    // Per slot: 0 not in the broad phase (walls, nodes), 1 a particle, 2 a passive boundary.
    const std::vector<char>& inBroad() const { return inBroad_; }
    const std::vector<int>& particles() const { return particles_; }
    const std::vector<int>& walls() const { return walls_; }
    bool hasFacets() const { return hasFacets_; }

    // Bytes of the per-slot body arrays, the shape library and the roles.
    void addMemoryUse(MemoryUse& out) const;

  private:
    // Semi-axes -> index into bodies_.shapes: bodies of equal semi-axes share one entry, found in O(1)
    // whatever the number of distinct shapes.
    struct SemiAxesHash {
        std::size_t operator()(const std::array<Real, 6>& a) const;
    };
    std::unordered_map<std::array<Real, 6>, int, SemiAxesHash> shapeIndex_;
    // (semi-axes, level) -> index into bodies_.angularShapes, likewise.
    struct AngularKeyHash {
        std::size_t operator()(const std::pair<std::array<Real, 6>, int>& k) const {
            return SemiAxesHash()(k.first) ^ std::size_t(k.second);
        }
    };
    std::unordered_map<std::pair<std::array<Real, 6>, int>, int, AngularKeyHash> angularIndex_;
    EngineBodies bodies_;
    std::vector<char> inBroad_;
    std::vector<int> particles_, walls_;
    bool hasFacets_ = false;
};

} // namespace pe
