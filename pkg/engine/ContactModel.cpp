#include "engine/ContactModel.hpp"

#include "engine/Membrane.hpp"
#include "geom/Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Box_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Box_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Facet_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Facet_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Sphere_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Sphere_PolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Wall_AngularPolyEllipsoid_ScGeom.hpp"
#include "geom/Ig2_Wall_PolyEllipsoid_ScGeom.hpp"
#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"
#include "law/ReferenceRadii.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pe {

namespace {
// The read-outs (contacts(), stress) read FrictPhys, whichever the law.
void mirrorForces(const MindlinPhys& m, FrictPhys& p) {
    p.normalForce = m.normalForce;
    p.shearForce = m.shearForce;
    p.kn = m.kn;
    p.ks = m.ks;
    p.normal = m.normal;
}

// The travel at which a pair just evaluated must be looked at again (-1: next step). Only a pair
// that is not a contact and whose functor proved a gap: then -depth is a lower bound of the distance
// between the bodies (a bounding sphere's distance, or the gap along a separating direction), and
// they cannot touch before their points have moved that far between them. Only PE-PE and facet
// pairs: their separated results leave nothing that a contact's bits depend on (a new PE-PE contact
// is solved from a cold start, a facet's warm normal only ends a separated call sooner; an angular
// particle's new contacts are all solved cold); walls, boxes and spheres are cheap already. The
// angular functors' gaps are such bounds too: bounding spheres, the circumscribing smooth particles
// along a direction, GJK's distance, or (smooth-angular) the overlap g < 0 along a direction. The
// margin covers the rounding of the sums of travel.
Real sleepUntil(const EnginePair& c, const ScGeom& geom, const EngineBodies& bodies, Real moved) {
    const BodyKind k1 = bodies.kind[c.b1];
    if (c.real || !geom.converged || !(geom.penetrationDepth < 0) ||
        !(isParticle(k1) || k1 == BodyKind::Facet))
        return -1;
    const Real gap = -geom.penetrationDepth;
    return moved + gap * (1 - 1e-6) - 1e-9 * moved;
}
} // namespace

ContactModel::ContactModel(const EngineParams& p) : params_(p) {
    ig2Radii_ = p.ig2;
    ig2Radii_.wantRadii = true;
    lawSpheres_.sphericalBodies = true;
    lawShapes_.sphericalBodies = false;
    lawSpheres_.neverErase = lawShapes_.neverErase = p.neverErase;
}

ContactCounts ContactModel::evaluate(PairList& list, const ContactScene& scene, Real dt,
                                     std::vector<ContactForces>& forces, std::vector<int>& live,
                                     WorkerPool* pool) {
    std::vector<EnginePair>& pairs = list.pairs();
    std::vector<EngineContact>& contacts = list.contacts();
    const int m = int(pairs.size());
    const bool withLaw = params_.hasLawState();
    // Below a few hundred pairs the workers cost more than they save (and far more on a loaded
    // machine, where a worker's turn waits for the scheduler).
    // Each contact's forces also go to a compact array (forces), which the per-body sums read: far
    // fewer cache lines than the records. Each thread starts on its own contiguous block (pairs
    // are sorted by their lower body, so it then sums mostly the forces it wrote itself, in its own
    // cache; with OpenMP's interleaved dynamic chunks the sums did not speed up at all on 2 threads)
    // and takes the others' leftovers only once its block is done.
    if (live.capacity() < pairs.capacity()) live.reserve(pairs.capacity()); // no doubling beyond the pairs'
    live.resize(m);
    if (forces.capacity() < contacts.capacity()) forces.reserve(contacts.capacity());
    forces.resize(contacts.size());
    clearCounts(counts_, pool);
    const std::vector<Real>& travel = scene.poses.travel();
    // Sleeping pairs (EnginePair::skipUntil) in open space only: in a deforming periodic cell an
    // image also moves with the cell, which travel does not count.
    const bool sleep = params_.sleepingPairs && scene.cell == nullptr;
    forChunks(pool, m, 512, [&](int lo, int hi, int t) {
        long nonConverged = 0, inContact = 0, created = 0, asleep = 0;
        for (int i = lo; i < hi; ++i) {
            EnginePair& p = pairs[i];
            const Real moved = travel[p.b1] + travel[p.b2];
            if (p.skipUntil > moved) { // still apart: the same as a narrow phase that found it so
                live[i] = p.contact >= 0 ? PairList::kRelease : -1;
                ++asleep;
                continue;
            }
            if (p.contact >= 0) {
                EngineContact& c = contacts[p.contact];
                ContactLawState* ls = withLaw ? &list.lawStates()[p.contact] : nullptr;
                evaluate(p, c, ls, scene, dt, forces[p.contact]); // zero unless real
                p.skipUntil = sleep ? sleepUntil(p, c.geom, scene.bodies, moved) : -1;
                live[i] = p.real ? p.contact : PairList::kRelease;
                nonConverged += !c.geom.converged;
                inContact += p.real;
                created += p.real && p.created;
                continue;
            }
            // No record: not in contact last step. Apart, all it keeps is the normal; touching, it is
            // evaluated in full below, once it has a record.
            p.created = false;
            ScGeom geom;
            geom.normal = p.normal;
            FacetFeature feature;
            std::array<std::int16_t, 2> warmVertex;
            if (geometry(p, geom, feature, warmVertex, scene)) {
                live[i] = PairList::kNeedsContact;
                continue;
            }
            p.normal = geom.normal;
            p.warmVertex = warmVertex;
            p.hasNormal = geom.normal.allFinite() && geom.normal.squaredNorm() > 0.5;
            p.skipUntil = sleep ? sleepUntil(p, geom, scene.bodies, moved) : -1;
            live[i] = -1;
            nonConverged += !geom.converged;
        }
        counts_[t].count += nonConverged;
        counts_[t].contacts += inContact;
        counts_[t].created += created;
        counts_[t].asleep += asleep;
    });
    list.assignContacts(live, pending_, withLaw);
    if (forces.capacity() < contacts.capacity()) forces.reserve(contacts.capacity());
    forces.resize(contacts.size());
    forChunks(pool, int(pending_.size()), 64, [&](int lo, int hi, int t) {
        long nonConverged = 0, inContact = 0, created = 0;
        for (int k = lo; k < hi; ++k) {
            const int i = pending_[k];
            EnginePair& p = pairs[i];
            EngineContact& c = contacts[p.contact];
            ContactLawState* ls = withLaw ? &list.lawStates()[p.contact] : nullptr;
            evaluate(p, c, ls, scene, dt, forces[p.contact], true);
            p.skipUntil = sleep ? sleepUntil(p, c.geom, scene.bodies, travel[p.b1] + travel[p.b2]) : -1;
            live[i] = p.real ? p.contact : -1; // (a record not in contact is given back next step)
            nonConverged += !c.geom.converged;
            inContact += p.real;
            created += p.real && p.created;
        }
        counts_[t].count += nonConverged;
        counts_[t].contacts += inContact;
        counts_[t].created += created;
    });
    ContactCounts n;
    for (const ThreadCounts& c : counts_) {
        n.nonConverged += c.count;
        n.contacts += c.contacts;
        n.created += c.created;
        n.asleep += c.asleep;
    }
    return n;
}

bool ContactModel::geometry(const EnginePair& p, ScGeom& geom, FacetFeature& feature,
                            std::array<std::int16_t, 2>& warmVertex, const ContactScene& scene) const {
    const EngineBodies& bodies = scene.bodies;
    const std::vector<Pose>& pose = scene.poses.poses();
    const BodyKind k1 = bodies.kind[p.b1];
    Pose p2 = pose[p.b2];
    if (scene.cell && p.cellDist != Eigen::Vector3i::Zero()) {
        const Vector3r shift = scene.cell->intrShiftPos(p.cellDist);
        p2.centre += shift;
        p2.centroid += shift;
    }
    warmVertex = {-1, -1};
    if (bodies.kind[p.b2] == BodyKind::AngularPolyEllipsoid)
        return angularGeometry(p, p2, geom, feature, warmVertex, scene);
    const PolyEllipsoid& s2 = bodies.shapes[bodies.shape[p.b2]].shape;
    // A copy: the functor overwrites geom while it reads the warm start.
    const Vector3r warmCopy = geom.normal;
    const Vector3r* warm = p.hasNormal ? &warmCopy : nullptr;
    const BodyState& st1 = bodies.state[p.b1];
    bool touching = false;
    switch (k1) {
    case BodyKind::PolyEllipsoid: {
        // The Mindlin law needs the curvature radii when a contact is made (its stiffness is fixed
        // then): asked for only on pairs not yet in contact, where a touching call is a creation.
        const Ig2Params& prm = params_.law == ContactLaw::Mindlin && !p.real ? ig2Radii_ : params_.ig2;
        const PolyEllipsoid& s1 = bodies.shapes[bodies.shape[p.b1]].shape;
        touching = Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(s1, pose[p.b1], s2, p2, warm, prm, geom);
        break;
    }
    case BodyKind::Sphere:
        touching =
            Ig2_Sphere_PolyEllipsoid_ScGeom::go(Sphere{st1.pos, bodies.radius[p.b1]}, s2, p2, geom, warm);
        break;
    case BodyKind::Wall: {
        const int ax = bodies.wallAxis[p.b1];
        const Wall wall{ax, st1.pos[ax], bodies.wallSense[p.b1]};
        touching = Ig2_Wall_PolyEllipsoid_ScGeom::go(wall, s2, p2, geom);
        geom.branch1 = geom.contactPoint - st1.pos;
        break;
    }
    case BodyKind::Box:
        touching =
            Ig2_Box_PolyEllipsoid_ScGeom::go(Box{st1.pos, bodies.extents[p.b1], st1.ori}, s2, p2, geom);
        break;
    case BodyKind::Facet:
        // (a separated pair's distance is not used: the first direction that proves it ends the solve,
        // its last one first)
        touching = Ig2_Facet_PolyEllipsoid_ScGeom::go(scene.poses.facets()[p.b1], st1.pos, s2, p2, geom,
                                                      &feature, true, warm);
        break;
    case BodyKind::AngularPolyEllipsoid: {
        // The angular particle first: the smooth-angular functor with the bodies exchanged. Its warm
        // start is the pair's normal and the angular particle's support vertex.
        AngularContactWarm aw;
        aw.valid = p.hasNormal;
        if (p.hasNormal) {
            aw.normal = p.normal;
            aw.vertex = {p.warmVertex[0], -1};
        }
        touching = Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::goSwapped(
            bodies.angularShapes[bodies.shape[p.b1]].shape, pose[p.b1], s2, p2, &aw, AngularSmoothParams{},
            geom);
        if (aw.valid) warmVertex = {std::int16_t(aw.vertex[0]), -1};
        break;
    }
    case BodyKind::Node:
        break; // never paired: not in the broad phase
    }
    // Functors report touching at depth 0 too; a contact needs overlap, as YADE's Law2 (un < 0 erases).
    return touching && geom.converged && geom.penetrationDepth >= 0;
}

namespace {
// The triangle's feature that an angular particle's contact touches: the triangle's support set
// along the normal (its vertices deepest into the particle, to tol [length]): all three the face,
// two an edge, one a vertex. That is the smooth functor's meaning (the feature whose normal cone holds
// the normal), which the mesh rule (MeshContacts) reads.
FacetFeature touchedFeature(const Facet& f, const Vector3r& n) {
    const Real d[3] = {n.dot(f.v[0]), n.dot(f.v[1]), n.dot(f.v[2])};
    const Real size =
        std::max({(f.v[1] - f.v[0]).norm(), (f.v[2] - f.v[1]).norm(), (f.v[0] - f.v[2]).norm()});
    const Real top = std::max({d[0], d[1], d[2]}), tol = 1e-9 * size;
    const bool at[3] = {d[0] >= top - tol, d[1] >= top - tol, d[2] >= top - tol};
    FacetFeature out;
    const int count = at[0] + at[1] + at[2];
    if (count == 3) return out;
    if (count == 2) {
        out.type = FacetFeature::Edge;
        out.index = !at[0] ? 1 : !at[1] ? 2 : 0; // edge k: v[k] to v[(k + 1) % 3]
        return out;
    }
    out.type = FacetFeature::Vertex;
    out.index = at[0] ? 0 : at[1] ? 1 : 2;
    return out;
}
} // namespace

bool ContactModel::angularGeometry(const EnginePair& p, const Pose& p2, ScGeom& geom, FacetFeature& feature,
                                   std::array<std::int16_t, 2>& warmVertex, const ContactScene& scene) const {
    const EngineBodies& bodies = scene.bodies;
    const BodyKind k1 = bodies.kind[p.b1];
    const AngularPolyEllipsoid& s2 = bodies.angularShapes[bodies.shape[p.b2]].shape;
    const BodyState& st1 = bodies.state[p.b1];
    // The pair's warm start: its last normal and support vertices (none: a cold start).
    AngularContactWarm warm;
    warm.valid = p.hasNormal;
    if (p.hasNormal) {
        warm.normal = p.normal;
        warm.vertex = {p.warmVertex[0], p.warmVertex[1]};
    }
    PolytopeMtdParams prm;
    prm.contactPoint = params_.angularContactPoint;
    bool touching = false;
    switch (k1) {
    case BodyKind::AngularPolyEllipsoid: {
        const AngularPolyEllipsoid& s1 = bodies.angularShapes[bodies.shape[p.b1]].shape;
        touching = Ig2_AngularPolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(s1, scene.poses.poses()[p.b1], s2,
                                                                            p2, &warm, prm, geom);
        break;
    }
    case BodyKind::Sphere:
        touching = Ig2_Sphere_AngularPolyEllipsoid_ScGeom::go(Sphere{st1.pos, bodies.radius[p.b1]}, s2, p2,
                                                              &warm, geom);
        break;
    case BodyKind::Wall: {
        const int ax = bodies.wallAxis[p.b1];
        const Wall wall{ax, st1.pos[ax], bodies.wallSense[p.b1]};
        int lowest = p.hasNormal ? p.warmVertex[0] : -1;
        touching = Ig2_Wall_AngularPolyEllipsoid_ScGeom::go(wall, s2, p2, geom, &lowest, prm.contactPoint);
        geom.branch1 = geom.contactPoint - st1.pos;
        warm.valid = false;
        warmVertex = {std::int16_t(lowest), -1};
        break;
    }
    case BodyKind::Box:
        touching = Ig2_Box_AngularPolyEllipsoid_ScGeom::go(Box{st1.pos, bodies.extents[p.b1], st1.ori}, s2,
                                                           p2, &warm, prm, geom);
        break;
    case BodyKind::Facet: {
        const Facet& f = scene.poses.facets()[p.b1];
        touching = Ig2_Facet_AngularPolyEllipsoid_ScGeom::go(f, st1.pos, s2, p2, &warm, prm, geom);
        if (touching) feature = touchedFeature(f, geom.normal);
        break;
    }
    case BodyKind::PolyEllipsoid: {
        // (its contact point is the touching points' midpoint whatever angularContactPoint says: a
        // smooth particle has no face for a patch)
        touching = Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom::go(bodies.shapes[bodies.shape[p.b1]].shape,
                                                                     scene.poses.poses()[p.b1], s2, p2, &warm,
                                                                     AngularSmoothParams{}, geom);
        break;
    }
    case BodyKind::Node:
        break;
    }
    if (warm.valid) warmVertex = {std::int16_t(warm.vertex[0]), std::int16_t(warm.vertex[1])};
    return touching && geom.converged && geom.penetrationDepth >= 0;
}

void ContactModel::hertzRadii(const EnginePair& p, const EngineContact& c, const ContactScene& scene,
                              Real& r1, Real& r2) const {
    const EngineBodies& bodies = scene.bodies;
    const Real inf = std::numeric_limits<Real>::infinity();
    const BodyKind k1 = bodies.kind[p.b1];
    // Body 2 is a poly-ellipsoid; its touching point is its support point along -normal.
    const ShapeEntry& e2 = bodies.shapes[bodies.shape[p.b2]];
    if (e2.isSphere) {
        r2 = bodies.radius[p.b2];
    } else if (k1 == BodyKind::PolyEllipsoid) {
        r2 = hertzRadius(c.geom.radii2); // the Ig2 filled them (ig2Radii_)
    } else {
        const Vector3r x = e2.shape.support(scene.poses.poses()[p.b2].ori.conjugate() * (-c.geom.normal));
        const PolyEllipsoid::Curvatures k = e2.shape.curvatures(x);
        r2 = 1 / std::sqrt(k.k1 * k.k2);
    }
    switch (k1) {
    case BodyKind::PolyEllipsoid:
        r1 = bodies.shapes[bodies.shape[p.b1]].isSphere ? bodies.radius[p.b1] : hertzRadius(c.geom.radii1);
        break;
    case BodyKind::Sphere:
        r1 = bodies.radius[p.b1];
        break;
    case BodyKind::Facet:
        // A PFacet's vertex is a sphere of its radius; its edges (cylinders, radii r and inf: geometric
        // mean inf) and faces are flat. A plain facet's edges and corners are taken as flat too: Hertz
        // has no sharp edge, and the particle's curvature then sets the contact.
        r1 = c.feature.type == FacetFeature::Vertex && bodies.radius[p.b1] > 0 ? bodies.radius[p.b1] : inf;
        break;
    case BodyKind::Wall:
    case BodyKind::Box:
    case BodyKind::Node:
    case BodyKind::AngularPolyEllipsoid: // (no Mindlin contact with an angular particle)
        r1 = inf;
        break;
    }
}

void ContactModel::makePhysics(const EnginePair& p, EngineContact& c, ContactLawState* ls,
                               const ContactScene& scene) const {
    const EngineBodies& bodies = scene.bodies;
    const Real r2 = bodies.radius[p.b2];
    ReferenceRadii rr{};
    switch (bodies.kind[p.b1]) {
    case BodyKind::PolyEllipsoid:
    case BodyKind::AngularPolyEllipsoid:
    case BodyKind::Sphere:
        rr = refRadiiSphereSphere(bodies.radius[p.b1], r2);
        break;
    case BodyKind::Wall:
        rr = refRadiiWallSphere(r2);
        break;
    case BodyKind::Box:
        rr = refRadiiBoxSphere(r2);
        break;
    case BodyKind::Facet:
        rr = refRadiiFacetSphere(r2);
        break;
    case BodyKind::Node:
        break;
    }
    const FrictMat& m1 = bodies.materials[bodies.material[p.b1]];
    const FrictMat& m2 = bodies.materials[bodies.material[p.b2]];
    if (params_.law == ContactLaw::CundallStrack) {
        c.phys = Ip2_FrictMat_FrictMat_FrictPhys::go(m1, m2, rr.radius1, rr.radius2);
        if (params_.normalDampingRatio > 0 || params_.shearDampingRatio > 0)
            setDampingRatios(c.phys, bodies.mass[p.b1], bodies.mass[p.b2], params_.normalDampingRatio,
                             params_.shearDampingRatio);
    } else {
        // Stiffness from the surfaces' curvature where they touch; the reference radii stay the
        // lever arms of the kinematics (as for CundallStrack; for spheres both are YADE's radii).
        Real h1, h2;
        hertzRadii(p, c, scene, h1, h2);
        MindlinPhys& m = ls->mindlin;
        m = Ip2_FrictMat_FrictMat_MindlinPhys::go(m1, m2, h1, h2);
        m.radius1 = rr.radius1;
        m.radius2 = rr.radius2;
        if (params_.betan > 0 || params_.betas > 0)
            setMindlinDamping(m, bodies.mass[p.b1], bodies.mass[p.b2], params_.betan, params_.betas);
        c.phys = FrictPhys();
        c.phys.tangensOfFrictionAngle = m.tangensOfFrictionAngle;
        c.phys.radius1 = rr.radius1;
        c.phys.radius2 = rr.radius2;
    }
    if (params_.hasRolling())
        ls->rolling =
            rollingResistance(params_.krot, params_.ktwist, params_.rollingFriction, rr.radius1, rr.radius2);
}

void ContactModel::evaluate(EnginePair& p, EngineContact& c, ContactLawState* ls, const ContactScene& scene,
                            Real dt, ContactForces& forces, bool warmTouching) const {
    const EngineBodies& bodies = scene.bodies;
    p.created = false;
    const BodyKind k1 = bodies.kind[p.b1];
    // (an angular particle's functors all start from the warm normal or vertices)
    const bool solvedCold =
        !p.real && p.hasNormal &&
        (k1 == BodyKind::PolyEllipsoid || k1 == BodyKind::Sphere || k1 == BodyKind::AngularPolyEllipsoid ||
         bodies.kind[p.b2] == BodyKind::AngularPolyEllipsoid);
    std::array<std::int16_t, 2> warmVertex = {-1, -1};
    // (a warm result that is solved again cold is read for nothing but whether it touched)
    bool touching = warmTouching && solvedCold ? true : geometry(p, c.geom, c.feature, warmVertex, scene);
    // A new contact is solved again from a cold start, so that its geometry does not depend on
    // whether the pair was followed (warm) while apart, which hangs on when the broad phase last
    // rebuilt: that keeps a run resumed from a checkpoint on the very bits of the straight run. Only
    // the PE-PE and sphere functors' contacts depend on the warm normal (a facet's only ends a
    // separated pair sooner; walls and boxes take none): the others are not solved twice, which for
    // a membrane's facet contacts that the mesh rule hands to a neighbour would be every step.
    if (touching && solvedCold) {
        p.hasNormal = false;
        touching = geometry(p, c.geom, c.feature, warmVertex, scene);
    }
    p.hasNormal = c.geom.normal.allFinite() && c.geom.normal.squaredNorm() > 0.5;
    p.normal = c.geom.normal;
    p.warmVertex = warmVertex;
    if (!touching) {
        if (p.real && params_.neverErase) {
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
        p.real = p.real && params_.neverErase;
        forces = ContactForces();
        return;
    }
    const bool isNew = !p.real;
    p.created = isNew;
    if (isNew) makePhysics(p, c, ls, scene);
    const BodyState& st2 = bodies.state[p.b2];
    const BodyVelocity v1 = velocityOf(p.b1, c.geom.contactPoint, scene), v2{st2.vel, st2.angVel};
    const Vector3r shiftVel =
        scene.cell ? Vector3r(scene.velGrad * scene.prevHSize * p.cellDist.cast<Real>()) : Vector3r::Zero();
    // YADE's sphere kinematics (avoidGranularRatcheting) where YADE uses them: spheres against spheres
    // and walls; true material velocities for boxes, facets and any non-spherical particle.
    const bool radiiKin =
        p.sphereLike && (k1 == BodyKind::PolyEllipsoid || k1 == BodyKind::Sphere || k1 == BodyKind::Wall);
    const ContactKinematics kin =
        radiiKin ? ContactKinematics::SphereRadii : ContactKinematics::BranchVectors;
    RollingResistance* rolling = params_.hasRolling() ? &ls->rolling : nullptr;
    if (params_.law == ContactLaw::CundallStrack) {
        const Law2_ScGeom_FrictPhys_CundallStrack& law = p.sphereLike ? lawSpheres_ : lawShapes_;
        p.real = law.go(c.geom, c.phys, v1, v2, shiftVel, dt, isNew, kin, forces, rolling);
    } else {
        Law2_ScGeom_MindlinPhys_Mindlin law;
        law.neverErase = params_.neverErase;
        // YADE's Mindlin takes the branch vectors as lever arms, but the sphere arms in a periodic cell.
        law.sphericalBodies = p.sphereLike && scene.cell;
        MindlinPhys& m = ls->mindlin;
        p.real = law.go(c.geom, m, v1, v2, shiftVel, dt, isNew, kin, forces, rolling);
        mirrorForces(m, c.phys);
    }
    if (!p.real) forces = ContactForces();
}

BodyVelocity ContactModel::velocityOf(int s, const Vector3r& point, const ContactScene& scene) const {
    const EngineBodies& bodies = scene.bodies;
    const BodyState& st = bodies.state[s];
    if (!bodies.isPFacet(s)) return BodyVelocity{st.vel, st.angVel};
    // A PFacet moves with its nodes: at a point, the velocity interpolated from theirs.
    const std::array<int, 3>& n = bodies.facetNodes[s];
    const Facet& f = scene.poses.facets()[s];
    const Vector3r w = triangleWeights(point, {f.v[0], f.v[1], f.v[2]});
    const std::vector<BodyState>& sn = bodies.state;
    return BodyVelocity{w[0] * sn[n[0]].vel + w[1] * sn[n[1]].vel + w[2] * sn[n[2]].vel, Vector3r::Zero()};
}

} // namespace pe
