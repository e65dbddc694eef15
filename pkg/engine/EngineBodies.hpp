#pragma once
// The bodies the engine handles, in flat arrays indexed by slot (not by YADE id): poly-ellipsoids and
// the YADE bodies they can touch. States are copied in from YADE once per step; forces go back out.
#include "law/FrictMat.hpp"
#include "shape/AngularMassProperties.hpp"
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/MassProperties.hpp"
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace pe {

// Node: a membrane's GridNode that is a vertex of some PFacet; it touches nothing itself (its PFacets
// do) but receives their forces. AngularPolyEllipsoid: the polyhedron inscribed in a poly-ellipsoid
// (shape/AngularPolyEllipsoid.hpp), a particle as PolyEllipsoid is. New kinds go last: a checkpoint
// names the kinds by number.
enum class BodyKind : std::uint8_t { PolyEllipsoid, Sphere, Box, Facet, Wall, Node, AngularPolyEllipsoid };

// The particles: the kinds the engine moves and pairs with everything else.
inline bool isParticle(BodyKind k) {
    return k == BodyKind::PolyEllipsoid || k == BodyKind::AngularPolyEllipsoid;
}

// One body's YADE state: State.pos (the centroid), State.ori (for a poly-ellipsoid its principal
// frame), State.vel, State.angVel, all global.
struct BodyState {
    Vector3r pos = Vector3r::Zero();                         // [length]
    Eigen::Quaterniond ori = Eigen::Quaterniond::Identity(); // body frame -> global
    Vector3r vel = Vector3r::Zero();                         // [length/time]
    Vector3r angVel = Vector3r::Zero();                      // [rad/time]
};

// A shape with what the engine derives from it once: mass properties and the constant map from the
// principal frame YADE integrates to the shape frame the geometry works in.
struct ShapeEntry {
    PolyEllipsoid shape;
    MassProperties mass; // unit density
    // Sphere limit: all six semi-axes equal; contacts then use YADE's sphere conventions.
    bool isSphere;
    explicit ShapeEntry(const PolyEllipsoid& s)
        : shape(s), mass(massProperties(s)), isSphere(s.maxSemiAxis() == s.minSemiAxis()) {}
};

// An angular shape with its mass properties (unit density), derived once.
struct AngularShapeEntry {
    AngularPolyEllipsoid shape;
    MassProperties mass;
    Real maxSemiAxis, minSemiAxis; // [length]
    explicit AngularShapeEntry(const AngularPolyEllipsoid& s)
        : shape(s), mass(massProperties(s)),
          maxSemiAxis(*std::max_element(s.semiAxes().begin(), s.semiAxes().end())),
          minSemiAxis(*std::min_element(s.semiAxes().begin(), s.semiAxes().end())) {}
};

struct EngineBodies {
    // Per slot.
    std::vector<int> yadeId; // id in O.bodies
    std::vector<BodyKind> kind;
    std::vector<int> material; // index into materials
    std::vector<int> shape;    // PolyEllipsoid: index into shapes; AngularPolyEllipsoid: into angularShapes
    std::vector<Real> radius;  // Sphere: radius; Facet: thickness radius (PFacet); particles: the
                               // volume-equivalent radius [length]
    std::vector<Vector3r> extents;                      // Box: half-sizes [length]
    std::vector<int> wallAxis;                          // Wall: 0, 1, 2
    std::vector<int> wallSense;                         // Wall: -1, 0, +1
    std::vector<std::array<Vector3r, 3>> facetVertices; // Facet: in the body's frame [length]
    std::vector<std::array<int, 3>> facetNodes;         // PFacet: slots of its three nodes; else -1
    std::vector<Real> mass; // [mass] (0 for fixed boundaries: only damping reads it)
    std::vector<BodyState> state;
    // Shape library (shared by bodies of equal semi-axes) and materials.
    std::vector<ShapeEntry> shapes;
    std::vector<AngularShapeEntry> angularShapes;
    std::vector<FrictMat> materials;

    // A particle's mass properties (unit density); s must be a particle's slot.
    const MassProperties& massOf(int s) const {
        return kind[s] == BodyKind::AngularPolyEllipsoid ? angularShapes[shape[s]].mass
                                                         : shapes[shape[s]].mass;
    }
    // A particle's largest and least semi-axes [length]; s must be a particle's slot.
    Real maxSemiAxisOf(int s) const {
        return kind[s] == BodyKind::AngularPolyEllipsoid ? angularShapes[shape[s]].maxSemiAxis
                                                         : shapes[shape[s]].shape.maxSemiAxis();
    }
    Real minSemiAxisOf(int s) const {
        return kind[s] == BodyKind::AngularPolyEllipsoid ? angularShapes[shape[s]].minSemiAxis
                                                         : shapes[shape[s]].shape.minSemiAxis();
    }

    bool isPFacet(int s) const { return facetNodes[s][0] >= 0; }
    int size() const { return int(kind.size()); }
    int add(int id, BodyKind k, int mat) {
        yadeId.push_back(id);
        kind.push_back(k);
        material.push_back(mat);
        shape.push_back(-1);
        radius.push_back(0);
        extents.push_back(Vector3r::Zero());
        wallAxis.push_back(-1);
        wallSense.push_back(0);
        facetVertices.push_back({Vector3r::Zero(), Vector3r::Zero(), Vector3r::Zero()});
        facetNodes.push_back({-1, -1, -1});
        mass.push_back(0);
        state.emplace_back();
        return size() - 1;
    }
};

} // namespace pe
