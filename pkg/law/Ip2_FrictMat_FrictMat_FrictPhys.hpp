#pragma once
// Ip2_FrictMat_FrictMat_FrictPhys: contact stiffness and friction from two materials and the reference
// radii, with YADE 2023.02a's numbers (pkg/dem/FrictPhys.cpp, no MatchMakers):
//   Ra = r1 > 0 ? r1 : r2,  Rb = r2 > 0 ? r2 : r1          (a zero radius borrows the other one)
//   kn = 2 Ea Ra Eb Rb / (Ea Ra + Eb Rb)                    (harmonic mean of kn_i = E_i R_i)
//   ks = 2 ksa ksb / (ksa + ksb),  ksa = Ea Ra nu_a          (FrictMat.poisson is the ratio ks/kn)
//   tan(phi) with phi = min(frictionAngle_1, frictionAngle_2)
// Evaluated in YADE's operation order, so the doubles agree bit for bit. One deliberate difference:
// with both poisson = 0 YADE divides 0 by 0 and its shear force becomes NaN (seen on the installed
// YADE); here ks = 0.
#include "law/FrictMat.hpp"
#include "law/FrictPhys.hpp"

namespace pe {

struct Ip2_FrictMat_FrictMat_FrictPhys {
    // radius1, radius2: YADE's ScGeom.radius1/radius2 (ReferenceRadii.hpp) [length]; at least one
    // must be > 0. Materials are assumed checked (checkFrictMat) where they entered. The result has
    // zero forces and normal, to be filled by Law2 on the contact's first step.
    static FrictPhys go(const FrictMat& m1, const FrictMat& m2, Real radius1, Real radius2);
};

// Optional viscous damping as fractions of critical damping of the pair's relative motion:
// c = 2 ratio sqrt(k m*), m* = m1 m2 / (m1 + m2) [mass]; a body of mass 0 or inf (fixed) counts as
// infinitely heavy, so m* is the other mass. Sets phys.cn, phys.cs. Throws std::invalid_argument for a
// negative or non-finite ratio or when neither mass is finite and > 0.
void setDampingRatios(FrictPhys& phys, Real mass1, Real mass2, Real normalRatio, Real shearRatio);

} // namespace pe
