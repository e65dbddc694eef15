#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"

#include <algorithm>
#include <cmath>

namespace pe {

bool Law2_ScGeom_FrictPhys_CundallStrack::go(const ScGeom& geom, FrictPhys& phys, const BodyVelocity& b1,
                                             const BodyVelocity& b2, const Vector3r& shiftVel, Real dt,
                                             bool isNew, ContactKinematics kin, ContactForces& out,
                                             RollingResistance* rolling) const {
    // ScGeom::precompute
    const ShearRotation rot = shearRotation(phys.normal, geom.normal, b1, b2, dt, isNew);
    phys.normal = geom.normal;
    const Vector3r v = incidentVelocity(geom, phys.radius1, phys.radius2, b1, b2, shiftVel, kin);
    const Real vn = geom.normal.dot(v);
    const Vector3r vt = v - vn * geom.normal;
    phys.shearInc = vt * dt;
    if (isNew) phys.shearForce = Vector3r::Zero();

    const Real un = geom.penetrationDepth;
    if (un < 0) {
        if (!neverErase) return false;
        phys.shearForce = Vector3r::Zero();
        phys.normalForce = Vector3r::Zero();
    }
    const bool damped = phys.cn != 0 || phys.cs != 0;
    if (!damped) {
        phys.normalForce = phys.kn * std::max(un, Real(0)) * geom.normal;
    } else {
        // un < 0 only with neverErase: no elastic force, and damping must not pull either.
        const Real fn = phys.kn * std::max(un, Real(0)) - phys.cn * vn;
        phys.normalForce = (un >= 0 && fn > 0 ? fn : 0) * geom.normal;
    }

    Vector3r& shearForce = phys.shearForce;
    rot.rotate(shearForce);
    shearForce -= phys.ks * phys.shearInc;
    const Real maxFs = phys.normalForce.squaredNorm() * std::pow(phys.tangensOfFrictionAngle, 2);
    bool slipped = false;
    if (shearForce.squaredNorm() > maxFs) {
        const Real ratio = std::sqrt(maxFs) / shearForce.norm();
        shearForce *= ratio;
        slipped = true;
    }

    Vector3r force = -phys.normalForce - shearForce; // on body 1
    if (damped && !slipped) force += phys.cs * vt;
    applyForceAtContactPoint(geom, force, phys.radius1, phys.radius2, un, sphericalBodies, out);
    if (rolling) {
        if (un >= 0)
            applyRollingResistance(*rolling, rot, isNew, geom.normal, b1, b2, dt, phys.normalForce.norm(),
                                   out);
        else // kept by neverErase without touching: no moment either
            rolling->momentBend = rolling->momentTwist = Vector3r::Zero();
    }
    return true;
}

} // namespace pe
