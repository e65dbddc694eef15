#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"
#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"
#include "law/Law2_ScGeom_FrictPhys_CundallStrack.hpp"
#include "python/Checks.hpp"
#include "python/Exports.hpp"

#include <boost/python.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace bp = boost::python;

namespace pe::py {

namespace {

void checkRadii(Real r1, Real r2) {
    checkFinite(r1, "radius1");
    checkFinite(r2, "radius2");
    if (r1 < 0 || r2 < 0 || (r1 == 0 && r2 == 0)) {
        std::ostringstream s;
        s.precision(17);
        s << "radius1 = " << r1 << ", radius2 = " << r2 << ": both must be >= 0 and one > 0 [m]";
        throw std::invalid_argument(s.str());
    }
}

FrictPhys makePhys(Real young1, Real poisson1, Real frictionAngle1, Real young2, Real poisson2,
                   Real frictionAngle2, Real radius1, Real radius2) {
    const FrictMat m1{young1, poisson1, frictionAngle1}, m2{young2, poisson2, frictionAngle2};
    checkFrictMat(m1, "material1");
    checkFrictMat(m2, "material2");
    checkRadii(radius1, radius2);
    return Ip2_FrictMat_FrictMat_FrictPhys::go(m1, m2, radius1, radius2);
}

bp::tuple ip2FrictPhys(Real young1, Real poisson1, Real frictionAngle1, Real young2, Real poisson2,
                       Real frictionAngle2, Real radius1, Real radius2) {
    const FrictPhys p =
        makePhys(young1, poisson1, frictionAngle1, young2, poisson2, frictionAngle2, radius1, radius2);
    return bp::make_tuple(p.kn, p.ks, p.tangensOfFrictionAngle);
}

bp::tuple ip2MindlinPhys(Real young1, Real poisson1, Real frictionAngle1, Real young2, Real poisson2,
                         Real frictionAngle2, Real radius1, Real radius2) {
    const FrictMat m1{young1, poisson1, frictionAngle1}, m2{young2, poisson2, frictionAngle2};
    checkFrictMat(m1, "material1");
    checkFrictMat(m2, "material2");
    if (poisson1 >= 1) throw std::invalid_argument("material1.poisson must be < 1 for Hertz-Mindlin");
    if (poisson2 >= 1) throw std::invalid_argument("material2.poisson must be < 1 for Hertz-Mindlin");
    checkRadii(radius1, radius2);
    const MindlinPhys p = Ip2_FrictMat_FrictMat_MindlinPhys::go(m1, m2, radius1, radius2);
    return bp::make_tuple(p.kno, p.kso, p.tangensOfFrictionAngle);
}

// One contact under Law2_ScGeom_FrictPhys_CundallStrack, stepped from Python (tests, small checks).
struct PyFrictContact {
    FrictPhys phys;
    Law2_ScGeom_FrictPhys_CundallStrack law;
    bool real = false;
};

std::shared_ptr<PyFrictContact> makeContact(Real young1, Real poisson1, Real frictionAngle1, Real young2,
                                            Real poisson2, Real frictionAngle2, Real radius1, Real radius2) {
    auto c = std::make_shared<PyFrictContact>();
    c->phys = makePhys(young1, poisson1, frictionAngle1, young2, poisson2, frictionAngle2, radius1, radius2);
    return c;
}

void setDamping(PyFrictContact& c, Real mass1, Real mass2, Real normalRatio, Real shearRatio) {
    setDampingRatios(c.phys, mass1, mass2, normalRatio, shearRatio);
}

bp::object step(PyFrictContact& c, const Vector3r& contactPoint, const Vector3r& normal,
                Real penetrationDepth, const Vector3r& branch1, const Vector3r& branch2, const Vector3r& vel1,
                const Vector3r& angVel1, const Vector3r& vel2, const Vector3r& angVel2, Real dt,
                const Vector3r& shiftVel, bool sphereKinematics) {
    checkFinite(contactPoint, "contactPoint");
    checkDirection(normal, "normal");
    if (std::abs(normal.norm() - 1) > 1e-9) throw std::invalid_argument("normal must be a unit vector");
    checkFinite(penetrationDepth, "penetrationDepth");
    checkFinite(branch1, "branch1");
    checkFinite(branch2, "branch2");
    checkFinite(vel1, "vel1");
    checkFinite(angVel1, "angVel1");
    checkFinite(vel2, "vel2");
    checkFinite(angVel2, "angVel2");
    checkFinite(shiftVel, "shiftVel");
    if (!std::isfinite(dt) || !(dt > 0)) throw std::invalid_argument("dt must be finite and > 0 [s]");
    ScGeom g;
    g.contactPoint = contactPoint;
    g.normal = normal;
    g.penetrationDepth = penetrationDepth;
    g.branch1 = branch1;
    g.branch2 = branch2;
    ContactForces out;
    const bool isNew = !c.real;
    c.real =
        c.law.go(g, c.phys, {vel1, angVel1}, {vel2, angVel2}, shiftVel, dt, isNew,
                 sphereKinematics ? ContactKinematics::SphereRadii : ContactKinematics::BranchVectors, out);
    if (!c.real) return bp::object();
    return bp::make_tuple(out.force2, out.torque1, out.torque2);
}

Real kn(const PyFrictContact& c) {
    return c.phys.kn;
}
Real ks(const PyFrictContact& c) {
    return c.phys.ks;
}
Real tanPhi(const PyFrictContact& c) {
    return c.phys.tangensOfFrictionAngle;
}
Real cn(const PyFrictContact& c) {
    return c.phys.cn;
}
Real cs(const PyFrictContact& c) {
    return c.phys.cs;
}
Real radius1(const PyFrictContact& c) {
    return c.phys.radius1;
}
Real radius2(const PyFrictContact& c) {
    return c.phys.radius2;
}
Vector3r normalForce(const PyFrictContact& c) {
    return c.phys.normalForce;
}
Vector3r shearForce(const PyFrictContact& c) {
    return c.phys.shearForce;
}
Vector3r shearInc(const PyFrictContact& c) {
    return c.phys.shearInc;
}
bool isReal(const PyFrictContact& c) {
    return c.real;
}
bool getNeverErase(const PyFrictContact& c) {
    return c.law.neverErase;
}
void setNeverErase(PyFrictContact& c, bool v) {
    c.law.neverErase = v;
}
bool getSpherical(const PyFrictContact& c) {
    return c.law.sphericalBodies;
}
void setSpherical(PyFrictContact& c, bool v) {
    c.law.sphericalBodies = v;
}

} // namespace

void exportLaw() {
    const auto matArgs =
        (bp::arg("young1"), bp::arg("poisson1"), bp::arg("frictionAngle1"), bp::arg("young2"),
         bp::arg("poisson2"), bp::arg("frictionAngle2"), bp::arg("radius1"), bp::arg("radius2"));
    bp::def("ip2FrictPhys", &ip2FrictPhys, matArgs,
            "(kn, ks, tanPhi) of YADE's Ip2_FrictMat_FrictMat_FrictPhys for two FrictMats (young [Pa], "
            "poisson [-] = ks/kn ratio, frictionAngle [rad]) and the contact's reference radii "
            "(YADE's ScGeom.refR1, refR2 [m]; a zero radius borrows the other): kn = 2 E1 R1 E2 R2 / "
            "(E1 R1 + E2 R2) [N/m], ks the same with E_i nu_i, tanPhi = tan(min(frictionAngle1, "
            "frictionAngle2)). Both poisson 0 gives ks = 0 (YADE: NaN). ValueError names a bad argument.");
    bp::def("ip2MindlinPhys", &ip2MindlinPhys, matArgs,
            "(kno, kso, tanPhi) of YADE's Ip2_FrictMat_FrictMat_MindlinPhys: Fn = kno depth^1.5 [N/m^1.5], "
            "ks = kso depth^0.5, kno = 4/3 E* sqrt(R), kso = 8 sqrt(R) G*, with 1/E* = (1 - nu1^2)/E1 + "
            "(1 - nu2^2)/E2, 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2, R = R1 R2 / (R1 + R2); poisson is a true "
            "Poisson ratio here (< 1).");
    bp::class_<PyFrictContact, std::shared_ptr<PyFrictContact>>(
        "FrictContact",
        "One contact under YADE's Law2_ScGeom_FrictPhys_CundallStrack, stepped by hand: made by "
        "Ip2_FrictMat_FrictMat_FrictPhys from two materials and the reference radii, then step() once "
        "per time step with that step's contact geometry and body velocities.",
        bp::no_init)
        .def("__init__", bp::make_constructor(&makeContact, bp::default_call_policies(), matArgs),
             "FrictContact(young1, poisson1, frictionAngle1, young2, poisson2, frictionAngle2, radius1, "
             "radius2); see ip2FrictPhys.")
        .def("setDampingRatios", &setDamping,
             (bp::arg("mass1"), bp::arg("mass2"), bp::arg("normalRatio"), bp::arg("shearRatio")),
             "Viscous damping as fractions of critical, c = 2 ratio sqrt(k m1 m2 / (m1 + m2)) (a mass of "
             "0 or inf counts as fixed). Off (0) by default.")
        .def("step", &step,
             (bp::arg("contactPoint"), bp::arg("normal"), bp::arg("penetrationDepth"), bp::arg("branch1"),
              bp::arg("branch2"), bp::arg("vel1"), bp::arg("angVel1"), bp::arg("vel2"), bp::arg("angVel2"),
              bp::arg("dt"), bp::arg("shiftVel") = Vector3r::Zero().eval(),
              bp::arg("sphereKinematics") = true),
             "One law step. Geometry with ScGeom's meaning (normal 1 -> 2, depth > 0 overlapping, branch_i = "
             "contactPoint - centroid_i) [m]; velocities [m/s], [rad/s]; dt [s]; shiftVel: velocity of body "
             "2's periodic image relative to it [m/s]; sphereKinematics: YADE's avoidGranularRatcheting "
             "(contact velocity from the reference radii) or true branch vectors. Returns (force on body 2, "
             "torque on body 1, torque on body 2) [N], [N m], or None when the contact is lost (depth < 0, "
             "unless neverErase); the next step() after that starts a new contact.")
        .add_property("kn", &kn, "Normal stiffness [N/m].")
        .add_property("ks", &ks, "Shear stiffness [N/m].")
        .add_property("tangensOfFrictionAngle", &tanPhi, "tan of the friction angle [-].")
        .add_property("cn", &cn, "Normal damping coefficient [N s/m].")
        .add_property("cs", &cs, "Shear damping coefficient [N s/m].")
        .add_property("radius1", &radius1, "Reference radius of body 1 [m].")
        .add_property("radius2", &radius2, "Reference radius of body 2 [m].")
        .add_property("normalForce", &normalForce, "Normal force on body 2 [N].")
        .add_property("shearForce", &shearForce, "Elastic shear force on body 2 [N].")
        .add_property("shearInc", &shearInc, "Shear displacement increment of the last step [m].")
        .add_property("isReal", &isReal, "False before the first step and after the contact was lost.")
        .add_property("neverErase", &getNeverErase, &setNeverErase,
                      "Keep the contact with zero forces when depth < 0 (YADE's Law2 neverErase).")
        .add_property("sphericalBodies", &getSpherical, &setSpherical,
                      "Torque lever arms (radius_i - depth/2) n as YADE's default (True), else the branch "
                      "vectors.");
}

} // namespace pe::py
