#include "law/Law2_ScGeom_MindlinPhys_Mindlin.hpp"

#include <cmath>

namespace pe {

bool Law2_ScGeom_MindlinPhys_Mindlin::go(const ScGeom& geom, MindlinPhys& phys, const BodyVelocity& b1,
                                         const BodyVelocity& b2, const Vector3r& shiftVel, Real dt,
                                         bool isNew, ContactKinematics kin, ContactForces& out,
                                         RollingResistance* rolling) const {
    // ScGeom::precompute (run by YADE's Ig2 before the law, whatever the law then does).
    const ShearRotation rot = shearRotation(phys.normal, geom.normal, b1, b2, dt, isNew);
    phys.normal = geom.normal;
    if (isNew) phys.shearElastic = Vector3r::Zero();

    const Real uN = geom.penetrationDepth;
    if (uN < 0) {
        if (!neverErase) return false;
        phys.shearForce = phys.normalForce = Vector3r::Zero();
        phys.kn = phys.ks = 0;
        out = ContactForces{};
        return true;
    }
    const Real Fn = phys.kno * std::pow(uN, 1.5);
    phys.normalForce = Fn * geom.normal;
    phys.kn = 3. / 2. * phys.kno * std::pow(uN, 0.5);
    phys.ks = phys.kso * std::pow(uN, 0.5);
    const bool useDamping = phys.betan != 0. || phys.betas != 0.;
    Real cn = 0, cs = 0;
    if (useDamping) {
        cn = 2. * std::sqrt(phys.mbar * phys.kn) * phys.betan;
        cs = 2. * std::sqrt(phys.mbar * phys.ks) * phys.betas;
    }

    // YADE takes the shear velocity from the Ig2's shear increment (its kinematics, kin) and the normal
    // velocity from the branch-vector form; shearInc / dt * dt is kept as YADE writes it.
    const Vector3r shearInc = shearIncrement(geom, phys.radius1, phys.radius2, b1, b2, dt, shiftVel, kin);
    const Vector3r incidentV = incidentVelocity(geom, phys.radius1, phys.radius2, b1, b2, shiftVel,
                                                ContactKinematics::BranchVectors);
    const Vector3r incidentVn = geom.normal.dot(incidentV) * geom.normal;
    const Vector3r incidentVs = shearInc / dt;
    Vector3r& shearElastic = phys.shearElastic;
    rot.rotate(shearElastic);
    shearElastic = shearElastic - phys.ks * (incidentVs * dt);

    if (useDamping) {
        const Vector3r normalViscous = cn * incidentVn;
        const Vector3r normTemp = phys.normalForce - normalViscous;
        if (normTemp.dot(geom.normal) < 0.0)
            phys.normalForce = Vector3r::Zero();
        else
            phys.normalForce -= normalViscous;
    }

    const Real maxFs = phys.normalForce.norm() * phys.tangensOfFrictionAngle;
    if (shearElastic.squaredNorm() > maxFs * maxFs) {
        const Real ratio = maxFs / shearElastic.norm();
        shearElastic *= ratio;
        phys.shearForce = shearElastic;
    } else if (useDamping) {
        phys.shearForce = shearElastic - cs * incidentVs;
    } else {
        phys.shearForce = shearElastic;
    }

    const Vector3r force = -phys.normalForce - phys.shearForce; // on body 1
    applyForceAtContactPoint(geom, force, phys.radius1, phys.radius2, uN, sphericalBodies, out);
    if (rolling)
        applyRollingResistance(*rolling, rot, isNew, geom.normal, b1, b2, dt, phys.normalForce.norm(), out);
    return true;
}

} // namespace pe
