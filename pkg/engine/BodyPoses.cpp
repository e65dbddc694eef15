#include "engine/BodyPoses.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace pe {

Pose poseOf(const EngineBodies& bodies, int s) {
    const MassProperties& m = bodies.massOf(s);
    const BodyState& st = bodies.state[s];
    Pose p;
    p.ori = (st.ori * m.principalOrientation.conjugate()).normalized();
    p.centroid = st.pos;
    p.centre = st.pos - p.ori * m.centroid;
    return p;
}

bool isFinite(const BodyState& st) {
    return st.pos.allFinite() && st.vel.allFinite() && st.angVel.allFinite() && st.ori.coeffs().allFinite();
}

namespace {
// The farthest a point of slot s lies from its state's position [length] (0: its turns move none).
Real reachOf(const EngineBodies& bodies, int s) {
    switch (bodies.kind[s]) {
    case BodyKind::PolyEllipsoid: {
        const ShapeEntry& e = bodies.shapes[bodies.shape[s]];
        return e.isSphere ? 0 : e.mass.centroid.norm() + e.shape.maxSemiAxis();
    }
    case BodyKind::AngularPolyEllipsoid: {
        const AngularShapeEntry& e = bodies.angularShapes[bodies.shape[s]];
        return e.mass.centroid.norm() + e.maxSemiAxis;
    }
    case BodyKind::Box:
        return bodies.extents[s].norm();
    case BodyKind::Facet: {
        if (bodies.isPFacet(s)) return 0;
        Real r = 0;
        for (const Vector3r& v : bodies.facetVertices[s])
            r = std::max(r, v.norm());
        return r + bodies.radius[s];
    }
    case BodyKind::Sphere:
    case BodyKind::Wall:
    case BodyKind::Node:
        return 0;
    }
    return 0;
}
} // namespace

bool BodyPoses::update(const EngineBodies& bodies, WorkerPool* pool) {
    const int n = bodies.size();
    pose_.resize(n);
    boxes_.resize(n);
    facet_.resize(n);
    const int known = int(lastPos_.size()); // slots that had an update before (none first)
    lastPos_.resize(n);
    lastOri_.resize(n);
    step_.resize(n);
    travel_.resize(n, 0);
    // One parallel pass: a few hundred bodies already pay for the workers.
    clearCounts(bad_, pool);
    forChunks(pool, n, 256, [&](int lo, int hi, int t) {
        for (int s = lo; s < hi; ++s) {
            place(bodies, s, bad_[t].count);
            step_[s] = s < known ? stepOf(bodies, s) : 0;
            lastPos_[s] = bodies.state[s].pos;
            lastOri_[s] = bodies.state[s].ori;
        }
    });
    for (const ThreadCounts& b : bad_)
        if (b.count) return false;
    for (int s = 0; s < n; ++s) {
        if (bodies.kind[s] == BodyKind::Facet && bodies.isPFacet(s)) {
            const std::array<int, 3>& k = bodies.facetNodes[s];
            step_[s] = std::max({step_[k[0]], step_[k[1]], step_[k[2]]});
        }
        travel_[s] += step_[s];
    }
    return true;
}

Real BodyPoses::stepOf(const EngineBodies& bodies, int s) {
    const BodyState& st = bodies.state[s];
    const Real moved = (st.pos - lastPos_[s]).norm();
    const Real reach = reachOf(bodies, s);
    if (reach == 0) return moved;
    // |vec(q_last^-1 q)| / |q| = sin(turn / 2), whichever of the pair q, -q
    const Eigen::Quaterniond turn = lastOri_[s].conjugate() * st.ori;
    return moved + 2 * reach * turn.vec().norm() / turn.norm();
}

void BodyPoses::place(const EngineBodies& bodies, int s, long& bad) {
    const BodyState& st = bodies.state[s];
    if (!isFinite(st)) {
        bad = 1; // named after the loop: nothing may be thrown out of a worker
        return;
    }
    Aabb& b = boxes_[s];
    switch (bodies.kind[s]) {
    case BodyKind::PolyEllipsoid: {
        pose_[s] = poseOf(bodies, s);
        const ShapeEntry& e = bodies.shapes[bodies.shape[s]];
        if (e.isSphere) { // (its box turns with it unchanged: six support functions saved)
            const Real r = e.shape.maxSemiAxis();
            b.min = pose_[s].centre.array() - r;
            b.max = pose_[s].centre.array() + r;
        } else {
            b = Bo1_PolyEllipsoid_Aabb::go(e.shape, pose_[s].centre, pose_[s].ori);
        }
        break;
    }
    case BodyKind::AngularPolyEllipsoid: {
        pose_[s] = poseOf(bodies, s);
        // Exact: the extremes of the turned vertices.
        const Eigen::AlignedBox3d a = bodies.angularShapes[bodies.shape[s]].shape.aabb(pose_[s].ori);
        b.min = pose_[s].centre + a.min();
        b.max = pose_[s].centre + a.max();
        break;
    }
    case BodyKind::Sphere:
        b.min = st.pos.array() - bodies.radius[s];
        b.max = st.pos.array() + bodies.radius[s];
        break;
    case BodyKind::Box: {
        const Vector3r h = st.ori.toRotationMatrix().cwiseAbs() * bodies.extents[s];
        b.min = st.pos - h;
        b.max = st.pos + h;
        break;
    }
    case BodyKind::Facet: {
        b.min = Vector3r::Constant(std::numeric_limits<Real>::infinity());
        b.max = -b.min;
        Facet& f = facet_[s];
        f.radius = bodies.radius[s];
        const std::array<int, 3>& nodes = bodies.facetNodes[s];
        for (int k = 0; k < 3; ++k) {
            // A PFacet's triangle is where its nodes are now.
            const Vector3r x = nodes[0] >= 0 ? bodies.state[nodes[k]].pos
                                             : Vector3r(st.pos + st.ori * bodies.facetVertices[s][k]);
            f.v[k] = x;
            b.min = b.min.cwiseMin(x);
            b.max = b.max.cwiseMax(x);
        }
        b.min.array() -= bodies.radius[s];
        b.max.array() += bodies.radius[s];
        break;
    }
    case BodyKind::Wall:
    case BodyKind::Node:
        // Not in the broad phase; a finite stand-in keeps the box array valid.
        b.min = b.max = st.pos;
        break;
    }
}

} // namespace pe
