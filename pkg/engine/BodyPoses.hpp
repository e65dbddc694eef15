#pragma once
// BodyPoses: where every body is this step, in the forms the later phases read: a poly-ellipsoid's
// shape-frame pose (YADE integrates its principal frame and centroid; the geometry works from the
// geometric centre and the octant axes), every body's tight box for the broad phase, and each
// facet's triangle in global coordinates (a PFacet's where its nodes are now).
#include "base/Types.hpp"
#include "bound/Bo1_PolyEllipsoid_Aabb.hpp"
#include "engine/EngineBodies.hpp"
#include "engine/EngineThreads.hpp"
#include "engine/MemoryUse.hpp"
#include "geom/ScGeom.hpp"
#include "shape/Boundaries.hpp"

#include <vector>

namespace pe {

// Shape-frame pose of poly-ellipsoid slot s (geometric centre, shape -> global, centroid).
Pose poseOf(const EngineBodies& bodies, int s);
// All of pos, ori, vel, angVel finite.
bool isFinite(const BodyState& st);

class BodyPoses {
  public:
    // Poses, boxes and triangles of the bodies' current states, in one pass on the pool's threads;
    // false if some state is not finite (which one is for the caller to name).
    bool update(const EngineBodies& bodies, WorkerPool* pool);

    // Per slot: the pose (poly-ellipsoids only), the tight box, the triangle (facets only).
    const std::vector<Pose>& poses() const { return pose_; }
    // Per slot: the path length no point of the body can have exceeded since the first update
    // [length], summed over the updates: |step of its position| + 2 reach sin(turn / 2) (the chord
    // of a point at the body's reach from its position; reach 0 for a sphere), a PFacet the largest
    // of its nodes' steps (a point of the triangle moves by a convex combination of theirs). A walls'
    // turn is not counted: a wall is a plane through its position, normal to its axis.
    const std::vector<Real>& travel() const { return travel_; }
    const std::vector<Aabb>& boxes() const { return boxes_; }
    const std::vector<Facet>& facets() const { return facet_; }

    // Bytes of the poses, boxes and triangles.
    void addMemoryUse(MemoryUse& out) const {
        out.emplace_back("poses and boxes", bytesOf(pose_) + bytesOf(boxes_) + bytesOf(facet_));
        out.emplace_back("travel (sleeping pairs)",
                         bytesOf(lastPos_) + bytesOf(lastOri_) + bytesOf(step_) + bytesOf(travel_));
    }

  private:
    void place(const EngineBodies& bodies, int s, long& bad);
    // This update's step of slot s (its own state; PFacets are done after, from their nodes').
    Real stepOf(const EngineBodies& bodies, int s);

    std::vector<Pose> pose_;
    std::vector<Vector3r> lastPos_; // the state's position and orientation at the last update
    std::vector<Eigen::Quaterniond> lastOri_;
    std::vector<Real> step_, travel_;
    std::vector<Aabb> boxes_;
    std::vector<Facet> facet_;
    std::vector<ThreadCounts> bad_; // per thread: a state that is not finite was met
};

} // namespace pe
