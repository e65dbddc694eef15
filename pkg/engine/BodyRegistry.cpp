#include "engine/BodyRegistry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace pe {

namespace {
bool inBroadPhase(BodyKind k) {
    return k != BodyKind::Wall && k != BodyKind::Node;
}

void checkMaterialIndex(int mat, const EngineBodies& b) {
    if (mat < 0 || mat >= int(b.materials.size()))
        throw std::invalid_argument("material index " + std::to_string(mat) + " is not among the " +
                                    std::to_string(b.materials.size()) + " materials added");
}
} // namespace

int BodyRegistry::addMaterial(const FrictMat& m) {
    checkFrictMat(m, "material");
    bodies_.materials.push_back(m);
    return int(bodies_.materials.size()) - 1;
}

int BodyRegistry::addPolyEllipsoid(int id, const PolyEllipsoid& shape, int material, Real mass) {
    checkMaterialIndex(material, bodies_);
    // Bodies of equal semi-axes share one library entry.
    const auto found = shapeIndex_.try_emplace(shape.semiAxes(), int(bodies_.shapes.size()));
    const int idx = found.first->second;
    if (found.second) bodies_.shapes.emplace_back(shape);
    const int s = bodies_.add(id, BodyKind::PolyEllipsoid, material);
    bodies_.shape[s] = idx;
    bodies_.mass[s] = mass;
    const ShapeEntry& e = bodies_.shapes[idx];
    bodies_.radius[s] = e.isSphere ? shape.maxSemiAxis() : std::cbrt(e.mass.volume * 3 / (4 * M_PI));
    return s;
}

int BodyRegistry::addAngularPolyEllipsoid(int id, const AngularPolyEllipsoid& shape, int material,
                                          Real mass) {
    checkMaterialIndex(material, bodies_);
    if (!(std::isfinite(mass) && mass >= 0))
        throw std::invalid_argument("angular poly-ellipsoid " + std::to_string(id) +
                                    ": mass = " + std::to_string(mass) + " must be >= 0");
    const auto found =
        angularIndex_.try_emplace({shape.semiAxes(), shape.level()}, int(bodies_.angularShapes.size()));
    const int idx = found.first->second;
    if (found.second) bodies_.angularShapes.emplace_back(shape);
    const int s = bodies_.add(id, BodyKind::AngularPolyEllipsoid, material);
    bodies_.shape[s] = idx;
    bodies_.mass[s] = mass;
    bodies_.radius[s] = std::cbrt(bodies_.angularShapes[idx].mass.volume * 3 / (4 * M_PI));
    return s;
}

std::size_t BodyRegistry::SemiAxesHash::operator()(const std::array<Real, 6>& a) const {
    // FNV-1a over the bits: equal semi-axes (all > 0, so no -0 and no NaN) hash alike.
    std::uint64_t h = 1469598103934665603ull;
    for (Real x : a) {
        std::uint64_t bits;
        std::memcpy(&bits, &x, sizeof bits);
        h = (h ^ bits) * 1099511628211ull;
    }
    return std::size_t(h ^ (h >> 32));
}

void BodyRegistry::reserve(int n) {
    if (n < 0) throw std::invalid_argument("reserve: n = " + std::to_string(n) + " must be >= 0");
    EngineBodies& b = bodies_;
    const std::size_t m = std::size_t(n);
    b.yadeId.reserve(m);
    b.kind.reserve(m);
    b.material.reserve(m);
    b.shape.reserve(m);
    b.radius.reserve(m);
    b.extents.reserve(m);
    b.wallAxis.reserve(m);
    b.wallSense.reserve(m);
    b.facetVertices.reserve(m);
    b.facetNodes.reserve(m);
    b.mass.reserve(m);
    b.state.reserve(m);
}

void BodyRegistry::addMemoryUse(MemoryUse& out) const {
    const EngineBodies& b = bodies_;
    out.emplace_back("bodies: per slot",
                     bytesOf(b.yadeId) + bytesOf(b.kind) + bytesOf(b.material) + bytesOf(b.shape) +
                         bytesOf(b.radius) + bytesOf(b.extents) + bytesOf(b.wallAxis) + bytesOf(b.wallSense) +
                         bytesOf(b.facetVertices) + bytesOf(b.facetNodes) + bytesOf(b.mass));
    out.emplace_back("bodies: states", bytesOf(b.state));
    // An unordered_map node holds its key, value and next pointer; the buckets one pointer each.
    out.emplace_back("bodies: shape library",
                     bytesOf(b.shapes) + bytesOf(b.materials) +
                         shapeIndex_.size() * (sizeof(std::array<Real, 6>) + 2 * sizeof(void*)) +
                         shapeIndex_.bucket_count() * sizeof(void*));
    out.emplace_back("bodies: roles", bytesOf(inBroad_) + bytesOf(particles_) + bytesOf(walls_));
}

int BodyRegistry::addSphere(int id, Real radius, int material, Real mass) {
    checkMaterialIndex(material, bodies_);
    if (!(std::isfinite(radius) && radius > 0))
        throw std::invalid_argument("sphere " + std::to_string(id) + ": radius = " + std::to_string(radius) +
                                    " must be > 0");
    const int s = bodies_.add(id, BodyKind::Sphere, material);
    bodies_.radius[s] = radius;
    bodies_.mass[s] = mass;
    return s;
}

int BodyRegistry::addBox(int id, const Vector3r& extents, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(extents.allFinite() && extents.minCoeff() >= 0))
        throw std::invalid_argument("box " + std::to_string(id) + ": extents must be finite and >= 0");
    const int s = bodies_.add(id, BodyKind::Box, material);
    bodies_.extents[s] = extents;
    return s;
}

int BodyRegistry::addFacet(int id, const std::array<Vector3r, 3>& v, Real radius, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(v[0].allFinite() && v[1].allFinite() && v[2].allFinite() && std::isfinite(radius) && radius >= 0))
        throw std::invalid_argument("facet " + std::to_string(id) +
                                    ": vertices must be finite and radius >= 0");
    const int s = bodies_.add(id, BodyKind::Facet, material);
    bodies_.facetVertices[s] = v;
    bodies_.radius[s] = radius;
    return s;
}

int BodyRegistry::addWall(int id, int axis, int sense, int material) {
    checkMaterialIndex(material, bodies_);
    if (axis < 0 || axis > 2)
        throw std::invalid_argument("wall " + std::to_string(id) + ": axis = " + std::to_string(axis) +
                                    " must be 0, 1 or 2");
    if (sense < -1 || sense > 1)
        throw std::invalid_argument("wall " + std::to_string(id) + ": sense = " + std::to_string(sense) +
                                    " must be -1, 0 or 1");
    const int s = bodies_.add(id, BodyKind::Wall, material);
    bodies_.wallAxis[s] = axis;
    bodies_.wallSense[s] = sense;
    return s;
}

int BodyRegistry::addNode(int id, Real mass) {
    if (!(std::isfinite(mass) && mass >= 0))
        throw std::invalid_argument("node " + std::to_string(id) + ": mass = " + std::to_string(mass) +
                                    " must be >= 0");
    const int s = bodies_.add(id, BodyKind::Node, -1);
    bodies_.mass[s] = mass;
    return s;
}

int BodyRegistry::addPFacet(int id, const std::array<int, 3>& nodes, Real radius, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(std::isfinite(radius) && radius >= 0))
        throw std::invalid_argument("pfacet " + std::to_string(id) + ": radius = " + std::to_string(radius) +
                                    " must be >= 0");
    for (int k = 0; k < 3; ++k) {
        const int n = nodes[k];
        if (n < 0 || n >= bodies_.size() || bodies_.kind[n] != BodyKind::Node)
            throw std::invalid_argument("pfacet " + std::to_string(id) + ": node slot " + std::to_string(n) +
                                        " is not a node added with addNode");
        for (int j = 0; j < k; ++j)
            if (nodes[j] == n)
                throw std::invalid_argument("pfacet " + std::to_string(id) + ": node slot " +
                                            std::to_string(n) + " appears twice");
    }
    const int s = bodies_.add(id, BodyKind::Facet, material);
    bodies_.facetNodes[s] = nodes;
    bodies_.radius[s] = radius;
    return s;
}

Real BodyRegistry::smallestSize() const {
    Real r = std::numeric_limits<Real>::infinity();
    for (int s = 0; s < bodies_.size(); ++s) {
        if (isParticle(bodies_.kind[s])) r = std::min(r, bodies_.minSemiAxisOf(s));
    }
    return r;
}

void BodyRegistry::sortRoles() {
    const int n = bodies_.size();
    particles_.clear();
    walls_.clear();
    inBroad_.assign(n, 1);
    for (int s = 0; s < n; ++s) {
        const BodyKind k = bodies_.kind[s];
        if (isParticle(k)) particles_.push_back(s);
        if (k == BodyKind::Facet) hasFacets_ = true;
        if (k == BodyKind::Wall) walls_.push_back(s);
        // Boundaries are passive: their mutual pairs are YADE's business, not even listed.
        inBroad_[s] = !inBroadPhase(k) ? 0 : isBoundary(k) ? 2 : 1;
    }
}

} // namespace pe
