#include "engine/PolyEllipsoidEngine.hpp"

#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "engine/Membrane.hpp"
#include "engine/WallClock.hpp"
#include "geom/Ig2_Box_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Facet_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Sphere_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Wall_PolyEllipsoid_ScGeom.hpp"
#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"
#include "law/ReferenceRadii.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <sstream>
#include <stdexcept>

namespace pe {

namespace {
bool isBoundary(BodyKind k) { return k != BodyKind::PolyEllipsoid; }
bool inBroadPhase(BodyKind k) { return k != BodyKind::Wall && k != BodyKind::Node; }
} // namespace

const char* contactLawName(ContactLaw law) {
    return law == ContactLaw::Mindlin ? "Mindlin" : "CundallStrack";
}

namespace {
void checkThreads(int threads) {
    if (threads < 0) throw std::invalid_argument("threads = " + std::to_string(threads) + " must be >= 0");
}

bool isFinite(const BodyState& st) {
    return st.pos.allFinite() && st.vel.allFinite() && st.angVel.allFinite() && st.ori.coeffs().allFinite();
}
} // namespace

PolyEllipsoidEngine::PolyEllipsoidEngine(const EngineParams& p) : params_(p) {
    checkThreads(p.threads);
    if (!(std::isfinite(p.verletFraction) && p.verletFraction >= 0))
        throw std::invalid_argument("verletFraction = " + std::to_string(p.verletFraction) + " must be >= 0");
    if (!(p.normalDampingRatio >= 0 && p.shearDampingRatio >= 0))
        throw std::invalid_argument("damping ratios must be >= 0");
    if (p.law != ContactLaw::CundallStrack && p.law != ContactLaw::Mindlin)
        throw std::invalid_argument("law = " + std::to_string(int(p.law)) + " is not a contact law");
    auto nonNegative = [](const char* what, Real v) {
        if (!(std::isfinite(v) && v >= 0))
            throw std::invalid_argument(std::string(what) + " = " + std::to_string(v) + " must be finite and >= 0");
    };
    nonNegative("betan", p.betan);
    nonNegative("betas", p.betas);
    nonNegative("krot", p.krot);
    nonNegative("ktwist", p.ktwist);
    nonNegative("rollingFriction", p.rollingFriction);
    // Each law has its own damping form; a ratio meant for the other would be silently ignored.
    if (p.law == ContactLaw::Mindlin && (p.normalDampingRatio > 0 || p.shearDampingRatio > 0))
        throw std::invalid_argument("normalDamping/shearDamping are the CundallStrack law's damping; the Mindlin law "
                                    "takes betan, betas (YADE's Ip2_FrictMat_FrictMat_MindlinPhys)");
    if (p.law == ContactLaw::CundallStrack && (p.betan > 0 || p.betas > 0))
        throw std::invalid_argument("betan = " + std::to_string(p.betan) + ", betas = " + std::to_string(p.betas) +
                                    " are the Mindlin law's damping; with CundallStrack use normalDamping/shearDamping");
    if (p.rollingFriction > 0 && !(p.krot > 0))
        throw std::invalid_argument("rollingFriction = " + std::to_string(p.rollingFriction) +
                                    " limits a rolling moment that only a rolling stiffness krot > 0 builds up (krot = " +
                                    std::to_string(p.krot) + ")");
    ig2Radii_ = p.ig2;
    ig2Radii_.wantRadii = true;
    lawSpheres_.sphericalBodies = true;
    lawShapes_.sphericalBodies = false;
    lawSpheres_.neverErase = lawShapes_.neverErase = p.neverErase;
}

int PolyEllipsoidEngine::addMaterial(const FrictMat& m) {
    checkFrictMat(m, "material");
    bodies_.materials.push_back(m);
    return int(bodies_.materials.size()) - 1;
}

namespace {
void checkMaterialIndex(int mat, const EngineBodies& b) {
    if (mat < 0 || mat >= int(b.materials.size()))
        throw std::invalid_argument("material index " + std::to_string(mat) + " is not among the " +
                                    std::to_string(b.materials.size()) + " materials added");
}
} // namespace

int PolyEllipsoidEngine::addPolyEllipsoid(int id, const PolyEllipsoid& shape, int material, Real mass) {
    checkMaterialIndex(material, bodies_);
    // Bodies of equal semi-axes share one library entry.
    int idx = -1;
    for (int i = int(bodies_.shapes.size()) - 1; i >= 0 && i >= int(bodies_.shapes.size()) - 64; --i)
        if (bodies_.shapes[i].shape.semiAxes() == shape.semiAxes()) idx = i;
    if (idx < 0) {
        bodies_.shapes.emplace_back(shape);
        idx = int(bodies_.shapes.size()) - 1;
    }
    const int s = bodies_.add(id, BodyKind::PolyEllipsoid, material);
    bodies_.shape[s] = idx;
    bodies_.mass[s] = mass;
    bodies_.radius[s] = bodies_.shapes[idx].isSphere ? shape.maxSemiAxis()
                                                     : std::cbrt(bodies_.shapes[idx].mass.volume * 3 / (4 * M_PI));
    return s;
}

int PolyEllipsoidEngine::addSphere(int id, Real radius, int material, Real mass) {
    checkMaterialIndex(material, bodies_);
    if (!(std::isfinite(radius) && radius > 0))
        throw std::invalid_argument("sphere " + std::to_string(id) + ": radius = " + std::to_string(radius) + " must be > 0");
    const int s = bodies_.add(id, BodyKind::Sphere, material);
    bodies_.radius[s] = radius;
    bodies_.mass[s] = mass;
    return s;
}

int PolyEllipsoidEngine::addBox(int id, const Vector3r& extents, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(extents.allFinite() && extents.minCoeff() >= 0))
        throw std::invalid_argument("box " + std::to_string(id) + ": extents must be finite and >= 0");
    const int s = bodies_.add(id, BodyKind::Box, material);
    bodies_.extents[s] = extents;
    return s;
}

int PolyEllipsoidEngine::addFacet(int id, const std::array<Vector3r, 3>& v, Real radius, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(v[0].allFinite() && v[1].allFinite() && v[2].allFinite() && std::isfinite(radius) && radius >= 0))
        throw std::invalid_argument("facet " + std::to_string(id) + ": vertices must be finite and radius >= 0");
    const int s = bodies_.add(id, BodyKind::Facet, material);
    bodies_.facetVertices[s] = v;
    bodies_.radius[s] = radius;
    return s;
}

int PolyEllipsoidEngine::addWall(int id, int axis, int sense, int material) {
    checkMaterialIndex(material, bodies_);
    if (axis < 0 || axis > 2) throw std::invalid_argument("wall " + std::to_string(id) + ": axis = " + std::to_string(axis) + " must be 0, 1 or 2");
    if (sense < -1 || sense > 1) throw std::invalid_argument("wall " + std::to_string(id) + ": sense = " + std::to_string(sense) + " must be -1, 0 or 1");
    const int s = bodies_.add(id, BodyKind::Wall, material);
    bodies_.wallAxis[s] = axis;
    bodies_.wallSense[s] = sense;
    return s;
}

int PolyEllipsoidEngine::addNode(int id, Real mass) {
    if (!(std::isfinite(mass) && mass >= 0))
        throw std::invalid_argument("node " + std::to_string(id) + ": mass = " + std::to_string(mass) + " must be >= 0");
    const int s = bodies_.add(id, BodyKind::Node, -1);
    bodies_.mass[s] = mass;
    return s;
}

int PolyEllipsoidEngine::addPFacet(int id, const std::array<int, 3>& nodes, Real radius, int material) {
    checkMaterialIndex(material, bodies_);
    if (!(std::isfinite(radius) && radius >= 0))
        throw std::invalid_argument("pfacet " + std::to_string(id) + ": radius = " + std::to_string(radius) + " must be >= 0");
    for (int k = 0; k < 3; ++k) {
        const int n = nodes[k];
        if (n < 0 || n >= bodies_.size() || bodies_.kind[n] != BodyKind::Node)
            throw std::invalid_argument("pfacet " + std::to_string(id) + ": node slot " + std::to_string(n) +
                                        " is not a node added with addNode");
        for (int j = 0; j < k; ++j)
            if (nodes[j] == n)
                throw std::invalid_argument("pfacet " + std::to_string(id) + ": node slot " + std::to_string(n) + " appears twice");
    }
    const int s = bodies_.add(id, BodyKind::Facet, material);
    bodies_.facetNodes[s] = nodes;
    bodies_.radius[s] = radius;
    return s;
}

void PolyEllipsoidEngine::setMembranePressure(const std::vector<int>& slots, Real pressure, const Vector3r& axisPoint,
                                              const Vector3r& axisDir) {
    if (!std::isfinite(pressure)) throw std::invalid_argument("membrane pressure = " + std::to_string(pressure) + " must be finite");
    if (!(axisPoint.allFinite() && axisDir.allFinite() && axisDir.norm() > 0))
        throw std::invalid_argument("membrane pressure: the axis point and a non-zero direction must be finite");
    for (int s : slots)
        if (s < 0 || s >= bodies_.size() || !bodies_.isPFacet(s))
            throw std::invalid_argument("membrane pressure: slot " + std::to_string(s) + " is not a PFacet");
    pressureFacets_ = slots;
    pressureSense_.assign(slots.size(), 0);
    pressure_ = pressure;
    pressureAxisPoint_ = axisPoint;
    pressureAxisDir_ = axisDir.normalized();
}

void PolyEllipsoidEngine::setCell(const Matrix3r* hSize, const Matrix3r& velGrad, const Matrix3r* prevHSize) {
    const bool had = hasCell_;
    hasCell_ = hSize != nullptr;
    if (hasCell_) {
        cell_ = PeriodicCell(*hSize);
        velGrad_ = velGrad;
        prevHSize_ = prevHSize ? *prevHSize : *hSize;
    }
    if (had != hasCell_) broad_.setPeriodic(hasCell_ ? &cell_ : nullptr);
}

Real PolyEllipsoidEngine::smallestSize() const {
    Real r = std::numeric_limits<Real>::infinity();
    for (int s = 0; s < bodies_.size(); ++s) {
        if (bodies_.kind[s] == BodyKind::PolyEllipsoid)
            r = std::min(r, bodies_.shapes[bodies_.shape[s]].shape.minSemiAxis());
    }
    return r;
}

Pose PolyEllipsoidEngine::poseOf(int s) const {
    const ShapeEntry& e = bodies_.shapes[bodies_.shape[s]];
    const BodyState& st = bodies_.state[s];
    Pose p;
    p.ori = (st.ori * e.mass.principalOrientation.conjugate()).normalized();
    p.centroid = st.pos;
    p.centre = st.pos - p.ori * e.mass.centroid;
    return p;
}

bool PolyEllipsoidEngine::computePosesAndBoxes() {
    const int n = bodies_.size();
    pose_.resize(n);
    boxes_.resize(n);
    facetGlobal_.resize(n);
    // One parallel pass: a few hundred bodies already pay for the workers.
    std::vector<PerThread>& bad = clearedPerThread();
    forChunks(n, 256, [&](int lo, int hi, int t) {
        for (int s = lo; s < hi; ++s) poseAndBox(s, bad[t].count);
    });
    for (const PerThread& b : bad)
        if (b.count) return false;
    return true;
}

void PolyEllipsoidEngine::poseAndBox(int s, long& bad) {
    const BodyState& st = bodies_.state[s];
    if (!isFinite(st)) {
        bad = 1;  // named after the loop: nothing may be thrown out of a worker
        return;
    }
    Aabb& b = boxes_[s];
    switch (bodies_.kind[s]) {
    case BodyKind::PolyEllipsoid:
        pose_[s] = poseOf(s);
        b = Bo1_PolyEllipsoid_Aabb::go(bodies_.shapes[bodies_.shape[s]].shape, pose_[s].centre, pose_[s].ori);
        break;
    case BodyKind::Sphere:
        b.min = st.pos.array() - bodies_.radius[s];
        b.max = st.pos.array() + bodies_.radius[s];
        break;
    case BodyKind::Box: {
        const Vector3r h = st.ori.toRotationMatrix().cwiseAbs() * bodies_.extents[s];
        b.min = st.pos - h;
        b.max = st.pos + h;
        break;
    }
    case BodyKind::Facet: {
        b.min = Vector3r::Constant(std::numeric_limits<Real>::infinity());
        b.max = -b.min;
        Facet& f = facetGlobal_[s];
        f.radius = bodies_.radius[s];
        const std::array<int, 3>& nodes = bodies_.facetNodes[s];
        for (int k = 0; k < 3; ++k) {
            // A PFacet's triangle is where its nodes are now.
            const Vector3r x = nodes[0] >= 0 ? bodies_.state[nodes[k]].pos
                                             : Vector3r(st.pos + st.ori * bodies_.facetVertices[s][k]);
            f.v[k] = x;
            b.min = b.min.cwiseMin(x);
            b.max = b.max.cwiseMax(x);
        }
        b.min.array() -= bodies_.radius[s];
        b.max.array() += bodies_.radius[s];
        break;
    }
    case BodyKind::Wall:
    case BodyKind::Node:
        // Not in the broad phase; a finite stand-in keeps the box array valid.
        b.min = b.max = st.pos;
        break;
    }
}

void PolyEllipsoidEngine::collectPairs() {
    const std::vector<CandidatePair>& cand = broad_.update(boxes_, inBroad_);
    if (broad_.rebuiltLastStep()) ++counters_.broadRebuilds;
    const auto& kind = bodies_.kind;
    // Particles near a wall (box within the Verlet margin of the plane, on an interacting side).
    std::vector<PairIdentity>& wallIds = wallIds_;
    wallIds.clear();
    const Real margin = broad_.params().verletDist;
    for (int w : walls_) {
        const int ax = bodies_.wallAxis[w], sense = bodies_.wallSense[w];
        const Real x = bodies_.state[w].pos[ax];
        for (int p : particles_) {
            const Aabb& b = boxes_[p];
            const bool reachesFromAbove = b.min[ax] - margin <= x && sense >= 0;
            const bool reachesFromBelow = b.max[ax] + margin >= x && sense <= 0;
            if (reachesFromAbove || reachesFromBelow) wallIds.push_back({w, p, Eigen::Vector3i::Zero()});
        }
    }
    std::sort(wallIds.begin(), wallIds.end(),
              [](const PairIdentity& a, const PairIdentity& b) { return a.key() < b.key(); });
    // Between broad-phase rebuilds the candidates are the same list; if the particles near walls are
    // too, the pair records are already right and merging them again would only copy them.
    wallKeys_.clear();
    for (const PairIdentity& c : wallIds) wallKeys_.push_back(c.key());
    if (!broad_.rebuiltLastStep() && pairsValid_ && wallKeys_ == lastWallKeys_) return;
    const bool lawState = params_.hasLawState();
    std::swap(wallKeys_, lastWallKeys_);
    pairsValid_ = true;
    // Merge broad-phase candidates (sorted by (id1, id2), i.e. by key) with the wall pairs: only the
    // identities here, on one thread (20 bytes a pair); the records (400 bytes) are filled below.
    nextIds_.clear();
    std::size_t iw = 0;
    auto pushWallsBefore = [&](long long key) {
        while (iw < wallIds.size() && wallIds[iw].key() < key) nextIds_.push_back(wallIds[iw++]);
    };
    for (const CandidatePair& cp : cand) {
        const bool bd1 = isBoundary(kind[cp.id1]), bd2 = isBoundary(kind[cp.id2]);
        if (bd1 && bd2) continue;
        // Boundary first, as YADE's functors; body 2 is then seen from body 1's image.
        const PairIdentity c = bd2 ? PairIdentity{cp.id2, cp.id1, -cp.cellDist} : PairIdentity{cp.id1, cp.id2, cp.cellDist};
        pushWallsBefore(c.key());
        nextIds_.push_back(c);
    }
    pushWallsBefore(std::numeric_limits<long long>::max());
    // Each record takes over its pair's history from the last step (both lists sorted by key), in
    // chunks on the engine's threads: each chunk finds where it starts in the old list. A record is
    // written once, whole: the old one copied, or a new one. (Resizing keeps the records already
    // there; only a longer list constructs some.)
    const int m = int(nextIds_.size());
    next_.resize(m);
    if (lawState) nextLawState_.resize(m);
    forChunks(m, 512, [&](int lo, int hi, int) {
        if (lo == hi) return;
        const auto byKey = [](const EngineContact& a, long long k) { return a.key() < k; };
        std::size_t io = std::lower_bound(pairs_.begin(), pairs_.end(), nextIds_[lo].key(), byKey) - pairs_.begin();
        for (int i = lo; i < hi; ++i) {
            const PairIdentity& id = nextIds_[i];
            EngineContact& c = next_[i];
            const long long k = id.key();
            while (io < pairs_.size() && pairs_[io].key() < k) ++io;
            const bool old = io < pairs_.size() && pairs_[io].key() == k;
            if (old) {
                // What a pair carries: whether it touched, its normal (warm start), geometry and
                // stiffnesses with the shear history; the rest is this step's.
                c = pairs_[io];
                c.created = false;
                c.feature = FacetFeature();
            } else {
                c = EngineContact();
            }
            if (lawState) nextLawState_[i] = old ? lawState_[io] : ContactLawState();
            c.b1 = id.b1;
            c.b2 = id.b2;
            c.cellDist = id.cellDist;
            const BodyKind k1 = kind[c.b1], k2 = kind[c.b2];
            const bool s1 = k1 != BodyKind::PolyEllipsoid || bodies_.shapes[bodies_.shape[c.b1]].isSphere;
            const bool s2 = k2 != BodyKind::PolyEllipsoid || bodies_.shapes[bodies_.shape[c.b2]].isSphere;
            c.sphereLike = s1 && s2;
        }
    });
    std::swap(pairs_, next_);
    incidenceValid_ = false;
    if (lawState) std::swap(lawState_, nextLawState_);
}

bool PolyEllipsoidEngine::geometry(EngineContact& c) const {
    const BodyKind k1 = bodies_.kind[c.b1];
    Pose p2 = pose_[c.b2];
    if (hasCell_ && c.cellDist != Eigen::Vector3i::Zero()) {
        const Vector3r shift = cell_.intrShiftPos(c.cellDist);
        p2.centre += shift;
        p2.centroid += shift;
    }
    const PolyEllipsoid& s2 = bodies_.shapes[bodies_.shape[c.b2]].shape;
    // A copy: the functor overwrites c.geom while it reads the warm start.
    const Vector3r warmCopy = c.geom.normal;
    const Vector3r* warm = c.hasNormal ? &warmCopy : nullptr;
    const BodyState& st1 = bodies_.state[c.b1];
    bool touching = false;
    switch (k1) {
    case BodyKind::PolyEllipsoid: {
        // The Mindlin law needs the curvature radii when a contact is made (its stiffness is fixed
        // then): asked for only on pairs not yet in contact, where a touching call is a creation.
        const Ig2Params& prm = params_.law == ContactLaw::Mindlin && !c.real ? ig2Radii_ : params_.ig2;
        touching = Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(bodies_.shapes[bodies_.shape[c.b1]].shape,
                                                              pose_[c.b1], s2, p2, warm, prm, c.geom);
        break;
    }
    case BodyKind::Sphere:
        touching = Ig2_Sphere_PolyEllipsoid_ScGeom::go(Sphere{st1.pos, bodies_.radius[c.b1]}, s2, p2, c.geom, warm);
        break;
    case BodyKind::Wall: {
        const int ax = bodies_.wallAxis[c.b1];
        touching = Ig2_Wall_PolyEllipsoid_ScGeom::go(Wall{ax, st1.pos[ax], bodies_.wallSense[c.b1]}, s2, p2, c.geom);
        c.geom.branch1 = c.geom.contactPoint - st1.pos;
        break;
    }
    case BodyKind::Box:
        touching = Ig2_Box_PolyEllipsoid_ScGeom::go(Box{st1.pos, bodies_.extents[c.b1], st1.ori}, s2, p2, c.geom);
        break;
    case BodyKind::Facet:
        // (a separated pair's distance is not used: the first direction that proves it ends the solve,
        // its last one first)
        touching = Ig2_Facet_PolyEllipsoid_ScGeom::go(facetGlobal_[c.b1], st1.pos, s2, p2, c.geom, &c.feature, true, warm);
        break;
    case BodyKind::Node: break;  // never paired: not in the broad phase
    }
    // Functors report touching at depth 0 too; a contact needs overlap, as YADE's Law2 (un < 0 erases).
    return touching && c.geom.converged && c.geom.penetrationDepth >= 0;
}

void PolyEllipsoidEngine::hertzRadii(const EngineContact& c, Real& r1, Real& r2) const {
    const Real inf = std::numeric_limits<Real>::infinity();
    const BodyKind k1 = bodies_.kind[c.b1];
    // Body 2 is a poly-ellipsoid; its touching point is its support point along -normal.
    const ShapeEntry& e2 = bodies_.shapes[bodies_.shape[c.b2]];
    if (e2.isSphere) {
        r2 = bodies_.radius[c.b2];
    } else if (k1 == BodyKind::PolyEllipsoid) {
        r2 = hertzRadius(c.geom.radii2);  // the Ig2 filled them (ig2Radii_)
    } else {
        const Vector3r x = e2.shape.support(pose_[c.b2].ori.conjugate() * (-c.geom.normal));
        const PolyEllipsoid::Curvatures k = e2.shape.curvatures(x);
        r2 = 1 / std::sqrt(k.k1 * k.k2);
    }
    switch (k1) {
    case BodyKind::PolyEllipsoid:
        r1 = bodies_.shapes[bodies_.shape[c.b1]].isSphere ? bodies_.radius[c.b1] : hertzRadius(c.geom.radii1);
        break;
    case BodyKind::Sphere: r1 = bodies_.radius[c.b1]; break;
    case BodyKind::Facet:
        // A PFacet's vertex is a sphere of its radius; its edges (cylinders, radii r and inf: geometric
        // mean inf) and faces are flat. A plain facet's edges and corners are taken as flat too: Hertz
        // has no sharp edge, and the particle's curvature then sets the contact.
        r1 = c.feature.type == FacetFeature::Vertex && bodies_.radius[c.b1] > 0 ? bodies_.radius[c.b1] : inf;
        break;
    case BodyKind::Wall:
    case BodyKind::Box:
    case BodyKind::Node: r1 = inf; break;
    }
}

void PolyEllipsoidEngine::evaluate(EngineContact& c, ContactLawState* ls, Real dt, ContactForces& forces) const {
    c.created = false;
    bool touching = geometry(c);
    // A new contact is solved again from a cold start, so that its geometry does not depend on
    // whether the pair was followed (warm) while apart, which hangs on when the broad phase last
    // rebuilt: that keeps a run resumed from a checkpoint on the very bits of the straight run. Only
    // the PE-PE and sphere functors' contacts depend on the warm normal (a facet's only ends a
    // separated pair sooner; walls and boxes take none): the others are not solved twice, which for
    // a membrane's facet contacts that the mesh rule hands to a neighbour would be every step.
    const BodyKind k1 = bodies_.kind[c.b1];
    if (touching && !c.real && c.hasNormal && (k1 == BodyKind::PolyEllipsoid || k1 == BodyKind::Sphere)) {
        c.hasNormal = false;
        touching = geometry(c);
    }
    c.hasNormal = c.geom.normal.allFinite() && c.geom.normal.squaredNorm() > 0.5;
    if (!touching) {
        if (c.real && params_.neverErase) {
            c.phys.normalForce = c.phys.shearForce = Vector3r::Zero();
            // What each Law2 does with a kept contact that opened (its depth < 0 branch).
            if (params_.law == ContactLaw::Mindlin) {
                MindlinPhys& m = ls->mindlin;
                m.normalForce = m.shearForce = Vector3r::Zero();
                m.kn = m.ks = 0;
            } else if (ls) {
                ls->rolling.momentBend = ls->rolling.momentTwist = Vector3r::Zero();
            }
        }
        c.real = c.real && params_.neverErase;
        forces = ContactForces();
        return;
    }
    const bool isNew = !c.real;
    c.created = isNew;
    const Real r2 = bodies_.radius[c.b2];
    if (isNew) {
        ReferenceRadii rr{};
        switch (k1) {
        case BodyKind::PolyEllipsoid:
        case BodyKind::Sphere: rr = refRadiiSphereSphere(bodies_.radius[c.b1], r2); break;
        case BodyKind::Wall: rr = refRadiiWallSphere(r2); break;
        case BodyKind::Box: rr = refRadiiBoxSphere(r2); break;
        case BodyKind::Facet: rr = refRadiiFacetSphere(r2); break;
        case BodyKind::Node: break;
        }
        const FrictMat &m1 = bodies_.materials[bodies_.material[c.b1]], &m2 = bodies_.materials[bodies_.material[c.b2]];
        if (params_.law == ContactLaw::CundallStrack) {
            c.phys = Ip2_FrictMat_FrictMat_FrictPhys::go(m1, m2, rr.radius1, rr.radius2);
            if (params_.normalDampingRatio > 0 || params_.shearDampingRatio > 0)
                setDampingRatios(c.phys, bodies_.mass[c.b1], bodies_.mass[c.b2], params_.normalDampingRatio,
                                 params_.shearDampingRatio);
        } else {
            // Stiffness from the surfaces' curvature where they touch; the reference radii stay the
            // lever arms of the kinematics (as for CundallStrack; for spheres both are YADE's radii).
            Real h1, h2;
            hertzRadii(c, h1, h2);
            MindlinPhys& m = ls->mindlin;
            m = Ip2_FrictMat_FrictMat_MindlinPhys::go(m1, m2, h1, h2);
            m.radius1 = rr.radius1;
            m.radius2 = rr.radius2;
            if (params_.betan > 0 || params_.betas > 0)
                setMindlinDamping(m, bodies_.mass[c.b1], bodies_.mass[c.b2], params_.betan, params_.betas);
            c.phys = FrictPhys();
            c.phys.tangensOfFrictionAngle = m.tangensOfFrictionAngle;
            c.phys.radius1 = rr.radius1;
            c.phys.radius2 = rr.radius2;
        }
        if (params_.hasRolling())
            ls->rolling = rollingResistance(params_.krot, params_.ktwist, params_.rollingFriction, rr.radius1, rr.radius2);
    }
    const BodyState& st2 = bodies_.state[c.b2];
    const BodyVelocity v1 = velocityOf(c.b1, c.geom.contactPoint), v2{st2.vel, st2.angVel};
    const Vector3r shiftVel = hasCell_ ? Vector3r(velGrad_ * prevHSize_ * c.cellDist.cast<Real>()) : Vector3r::Zero();
    // YADE's sphere kinematics (avoidGranularRatcheting) where YADE uses them: spheres against spheres
    // and walls; true material velocities for boxes, facets and any non-spherical particle.
    const bool radiiKin = c.sphereLike && (k1 == BodyKind::PolyEllipsoid || k1 == BodyKind::Sphere || k1 == BodyKind::Wall);
    const ContactKinematics kin = radiiKin ? ContactKinematics::SphereRadii : ContactKinematics::BranchVectors;
    RollingResistance* rolling = params_.hasRolling() ? &ls->rolling : nullptr;
    if (params_.law == ContactLaw::CundallStrack) {
        const Law2_ScGeom_FrictPhys_CundallStrack& law = c.sphereLike ? lawSpheres_ : lawShapes_;
        c.real = law.go(c.geom, c.phys, v1, v2, shiftVel, dt, isNew, kin, forces, rolling);
    } else {
        Law2_ScGeom_MindlinPhys_Mindlin law;
        law.neverErase = params_.neverErase;
        // YADE's Mindlin takes the branch vectors as lever arms, but the sphere arms in a periodic cell.
        law.sphericalBodies = c.sphereLike && hasCell_;
        MindlinPhys& m = ls->mindlin;
        c.real = law.go(c.geom, m, v1, v2, shiftVel, dt, isNew, kin, forces, rolling);
        // The read-outs (contacts(), stress) read FrictPhys.
        c.phys.normalForce = m.normalForce;
        c.phys.shearForce = m.shearForce;
        c.phys.kn = m.kn;
        c.phys.ks = m.ks;
        c.phys.normal = m.normal;
    }
    if (!c.real) forces = ContactForces();
}

BodyVelocity PolyEllipsoidEngine::velocityOf(int s, const Vector3r& point) const {
    const BodyState& st = bodies_.state[s];
    if (!bodies_.isPFacet(s)) return BodyVelocity{st.vel, st.angVel};
    // A PFacet moves with its nodes: at a point, the velocity interpolated from theirs.
    const std::array<int, 3>& n = bodies_.facetNodes[s];
    const Facet& f = facetGlobal_[s];
    const Vector3r w = triangleWeights(point, {f.v[0], f.v[1], f.v[2]});
    return BodyVelocity{w[0] * bodies_.state[n[0]].vel + w[1] * bodies_.state[n[1]].vel + w[2] * bodies_.state[n[2]].vel,
                        Vector3r::Zero()};
}

void PolyEllipsoidEngine::selectOnMeshes(long& contacts, long& created) {
    // Facet contacts of each particle, grouped: where neighbouring facets of a mesh report the same
    // contact (a shared edge or vertex) only one is kept (geom/FacetContacts.hpp).
    std::vector<int> idx;
    for (int i = 0; i < int(pairs_.size()); ++i)
        if (pairs_[i].real && bodies_.kind[pairs_[i].b1] == BodyKind::Facet) idx.push_back(i);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return pairs_[a].b2 < pairs_[b].b2; });
    std::vector<FacetContactRef> refs;
    std::vector<char> keep;
    for (std::size_t g = 0; g < idx.size();) {
        std::size_t e = g;
        while (e < idx.size() && pairs_[idx[e]].b2 == pairs_[idx[g]].b2) ++e;
        if (e - g > 1) {
            refs.clear();
            for (std::size_t k = g; k < e; ++k) {
                const EngineContact& c = pairs_[idx[k]];
                refs.push_back({&facetGlobal_[c.b1], c.feature, c.geom.normal, c.geom.penetrationDepth});
            }
            static_assert(sizeof(bool) == sizeof(char), "keep is passed as bool*");
            keep.assign(refs.size(), 1);
            const Real tol = 1e-9 * bodies_.shapes[bodies_.shape[pairs_[idx[g]].b2]].shape.maxSemiAxis();
            selectFacetContacts(refs.data(), int(refs.size()), reinterpret_cast<bool*>(keep.data()), tol);
            for (std::size_t k = g; k < e; ++k) {
                if (keep[k - g]) continue;
                EngineContact& c = pairs_[idx[k]];
                --contacts;
                created -= c.created;
                c.real = false;
                c.created = false;
                pairSum_[idx[k]] = ContactForces();
                pairReal_[idx[k]] = 0;
            }
        }
        g = e;
    }
}

void PolyEllipsoidEngine::buildIncidence() {
    // Per body, its pairs in pair order (a counting sort): entry 2 i + side, side 0 for body 1 (which
    // takes -force2 and torque1), 1 for body 2. A PFacet's side goes to its nodes instead (facetPairs_).
    // The pairs come in B contiguous blocks, counted and placed on the engine's threads: block b's
    // entries go after those of blocks 0 .. b-1 in every body's list, so each list is in pair order
    // for any B (the same incidence on any thread count).
    const int n = bodies_.size();
    const int m = int(pairs_.size());
    const int B = pool_ && m >= 4096 ? pool_->size() : 1;
    facetPairs_.clear();
    if (hasFacets_)
        for (int i = 0; i < m; ++i)
            if (bodies_.isPFacet(pairs_[i].b1)) facetPairs_.push_back(i);
    // blockAt_[b * n + s]: first the count of block b's entries of body s, then where the next goes.
    blockAt_.assign(std::size_t(B) * n, 0);
    const auto blocks = [&](auto&& perPair) {
        auto run = [&](int lo, int hi, int) {
            for (int b = lo; b < hi; ++b) {
                int* at = blockAt_.data() + std::size_t(b) * n;
                const std::pair<int, int> r = WorkerPool::block(m, b, B);
                for (int i = r.first; i < r.second; ++i) perPair(at, i, pairs_[i]);
            }
        };
        forChunks(B, 2, run);  // (B is the pool's size: each thread starts on a block of its own)
    };
    blocks([&](int* at, int, const EngineContact& c) {
        if (!bodies_.isPFacet(c.b1)) ++at[c.b1];
        ++at[c.b2];
    });
    incStart_.resize(n + 1);
    int next = 0;
    for (int s = 0; s < n; ++s) {
        incStart_[s] = next;
        for (int b = 0; b < B; ++b) {
            int& at = blockAt_[std::size_t(b) * n + s];
            const int count = at;
            at = next;
            next += count;
        }
    }
    incStart_[n] = next;
    incEntry_.resize(next);
    blocks([&](int* at, int i, const EngineContact& c) {
        if (!bodies_.isPFacet(c.b1)) incEntry_[at[c.b1]++] = 2 * i;
        incEntry_[at[c.b2]++] = 2 * i + 1;
    });
    incidenceValid_ = true;
}

void PolyEllipsoidEngine::accumulate() {
    // Each body sums its own pairs' forces in pair order: the same additions in the same order as a
    // serial sweep over the pairs, so the bits do not depend on the thread count, and the bodies are
    // shared out between threads with nothing written twice. A pair that is not a contact (about
    // half the candidates) is skipped without reading its forces: they are zeros, which would change
    // no sum (a sum that starts at +0 never becomes -0), so skipping them gives the same bits.
    if (!incidenceValid_) buildIncidence();
    const int n = bodies_.size();
    force_.resize(n);
    torque_.resize(n);
    hit_.resize(n);
    forChunks(n, 256, [&](int lo, int hi, int) {
        for (int s = lo; s < hi; ++s) {
            Vector3r f = Vector3r::Zero(), t = Vector3r::Zero();
            char any = 0;
            for (int k = incStart_[s]; k < incStart_[s + 1]; ++k) {
                const int e = incEntry_[k];
                if (!pairReal_[e >> 1]) continue;
                const ContactForces& c = pairSum_[e >> 1];
                any = 1;
                if (e & 1) {
                    f += c.force2;
                    t += c.torque2;
                } else {
                    f -= c.force2;
                    t += c.torque1;
                }
            }
            force_[s] = f;
            torque_[s] = t;
            hit_[s] = any;
        }
    });
    for (int i : facetPairs_) {
        const EngineContact& c = pairs_[i];
        if (c.real) addOnNodes(c.b1, c.geom.contactPoint, -pairSum_[i].force2, hit_);
    }
    if (!pressureFacets_.empty()) applyPressure(hit_);
    loaded_.clear();
    for (int s = 0; s < n; ++s)
        if (hit_[s]) loaded_.push_back(s);
}

void PolyEllipsoidEngine::addOnNodes(int s, const Vector3r& point, const Vector3r& force, std::vector<char>& hit) {
    const Facet& f = facetGlobal_[s];
    const NodeLoads l = splitOnNodes({f.v[0], f.v[1], f.v[2]}, point, force);
    for (int k = 0; k < 3; ++k) {
        const int n = bodies_.facetNodes[s][k];
        force_[n] += l.force[k];
        torque_[n] += l.torque[k];
        hit[n] = 1;
    }
}

void PolyEllipsoidEngine::applyPressure(std::vector<char>& hit) {
    for (std::size_t i = 0; i < pressureFacets_.size(); ++i) {
        const int s = pressureFacets_[i];
        const Facet& f = facetGlobal_[s];
        const std::array<Vector3r, 3> v{f.v[0], f.v[1], f.v[2]};
        if (pressureSense_[i] == 0) pressureSense_[i] = outwardSense(v, pressureAxisPoint_, pressureAxisDir_);
        // Inward: against the outward area vector; a third on each node (the pressure is uniform).
        const Vector3r f3 = (-pressure_ * pressureSense_[i] / 3.0) * areaVector(v);
        for (int k = 0; k < 3; ++k) {
            const int n = bodies_.facetNodes[s][k];
            force_[n] += f3;
            hit[n] = 1;
        }
    }
}

void PolyEllipsoidEngine::setThreads(int threads) {
    checkThreads(threads);
    params_.threads = threads;
}

void PolyEllipsoidEngine::step(Real dt) {
    const auto t0 = WallClock::now();
    if (!(std::isfinite(dt) && dt > 0)) throw std::invalid_argument("dt = " + std::to_string(dt) + " must be > 0");
    const int n = bodies_.size();
    if (counters_.steps == 0 || int(inBroad_.size()) != n) {
        particles_.clear();
        walls_.clear();
        inBroad_.assign(n, 1);
        for (int s = 0; s < n; ++s) {
            if (bodies_.kind[s] == BodyKind::PolyEllipsoid) particles_.push_back(s);
            if (bodies_.kind[s] == BodyKind::Facet) hasFacets_ = true;
            if (bodies_.kind[s] == BodyKind::Wall) walls_.push_back(s);
            // Boundaries are passive: their mutual pairs are YADE's business, not even listed.
            inBroad_[s] = !inBroadPhase(bodies_.kind[s]) ? 0 : isBoundary(bodies_.kind[s]) ? 2 : 1;
        }
        const Real size = smallestSize();
        BroadPhase::Params bp;
        bp.verletDist = std::isfinite(size) ? params_.verletFraction * size : 0;
        broad_ = BroadPhase(bp);
        broad_.setPeriodic(hasCell_ ? &cell_ : nullptr);
        pairsValid_ = false;
        incidenceValid_ = false;
    }
    const int threads = params_.threads > 0 ? params_.threads : omp_get_max_threads();
    // A pool made before a fork has no workers in the child, and cannot even be destroyed there:
    // let it go (a few bytes) and make a new one.
    if (pool_ && !pool_->inThisProcess()) (void)pool_.release();
    if (threads == 1) pool_.reset();
    else if (!pool_ || pool_->size() != threads) pool_ = std::make_unique<WorkerPool>(threads);
    broad_.setPool(pool_.get());
    if (!computePosesAndBoxes()) {
        for (int s = 0; s < n; ++s) {
            if (!isFinite(bodies_.state[s]))
                throw std::invalid_argument("body " + std::to_string(bodies_.yadeId[s]) + ": state is not finite (NaN or inf)");
        }
    }
    const auto t1 = WallClock::now();
    collectPairs();
    const auto t2 = WallClock::now();
    const int m = int(pairs_.size());
    if (params_.hasLawState() && lawState_.size() != pairs_.size())
        throw std::logic_error("engine: " + std::to_string(lawState_.size()) + " law states for " + std::to_string(m) + " pairs");
    // Below a few hundred pairs the workers cost more than they save (and far more on a loaded
    // machine, where a worker's turn waits for the scheduler).
    // Each pair's forces also go to a compact array (pairSum_), which the per-body sums read: far
    // fewer cache lines than the pair records. Each thread starts on its own contiguous block (pairs
    // are sorted by their lower body, so it then sums mostly the forces it wrote itself, in its own
    // cache; with OpenMP's interleaved dynamic chunks the sums did not speed up at all on 2 threads)
    // and takes the others' leftovers only once its block is done.
    pairSum_.resize(m);
    pairReal_.resize(m);
    std::vector<PerThread>& count = clearedPerThread();
    forChunks(m, 512, [&](int lo, int hi, int t) {
        long nonConverged = 0, contacts = 0, created = 0;
        for (int i = lo; i < hi; ++i) {
            EngineContact& c = pairs_[i];
            evaluate(c, lawState_.empty() ? nullptr : &lawState_[i], dt, pairSum_[i]);  // zero unless real
            pairReal_[i] = c.real;
            nonConverged += !c.geom.converged;
            contacts += c.real;
            created += c.real && c.created;
        }
        count[t].count += nonConverged;
        count[t].contacts += contacts;
        count[t].created += created;
    });
    long nonConverged = 0, contacts = 0, created = 0;
    for (const PerThread& c : count) {
        nonConverged += c.count;
        contacts += c.contacts;
        created += c.created;
    }
    if (hasFacets_) selectOnMeshes(contacts, created);
    counters_.pairsTested += m;
    counters_.nonConverged += nonConverged;
    counters_.contacts = contacts;
    counters_.newContacts += created;
    const auto t3 = WallClock::now();
    accumulate();
    ++counters_.steps;
    const auto t4 = WallClock::now();
    counters_.posesSeconds += seconds(t0, t1);
    counters_.broadSeconds += seconds(t1, t2);
    counters_.pairsSeconds += seconds(t2, t3);
    counters_.sumsSeconds += seconds(t3, t4);
}

} // namespace pe
