#pragma once
// Ip2_FrictMat_FrictMat_MindlinPhys: Hertz-Mindlin coefficients with YADE 2023.02a's numbers
// (pkg/dem/HertzMindlin.cpp, no adhesion, no moments, no MatchMakers; older YADEs had another kso,
// the installed one was checked step by step, tests/cpp/law/test_Law2_yade_reference.cpp):
//   Da = r1 > 0 ? r1 : r2,  Db = r2 > 0 ? r2 : r1
//   G_i = E_i / (2 (1 + nu_i)),  G* = 1 / ((2 - nu_a) / Ga + (2 - nu_b) / Gb)
//   E* = Ea Eb / ((1 - nu_a^2) Eb + (1 - nu_b^2) Ea),  R = Da Db / (Da + Db)  (the other one if one is +inf)
//   kno = 4/3 E* sqrt(R),  kso = 8 sqrt(R) G*,  tan(min(phi_a, phi_b))
// Here FrictMat.poisson is a true Poisson ratio (it enters G and E*), unlike in the linear law.
// For a poly-ellipsoid, r_i should be the local radius of curvature at the contact: hertzRadius() of
// the two principal radii of ScGeom.radii1 / radii2 (exact for spheres and for equal principal radii;
// the general Hertz ellipse is not modelled).
#include "law/FrictMat.hpp"
#include "law/MindlinPhys.hpp"

#include <cmath>

namespace pe {

struct Ip2_FrictMat_FrictMat_MindlinPhys {
    // radius1, radius2 [length]: one > 0 (a zero one borrows the other), at most one +inf (flat). Materials
    // checked where they entered (checkFrictMat, and poisson < 1 for this law).
    static MindlinPhys go(const FrictMat& m1, const FrictMat& m2, Real radius1, Real radius2);
};

// Geometric mean of a surface's two principal curvature radii [length] (+inf for a flat face stays inf).
inline Real hertzRadius(const Real radii[2]) {
    return std::sqrt(radii[0] * radii[1]);
}

// Damping as in YADE's Law2_ScGeom_MindlinPhys_Mindlin with Ip2 betan/betas: c = 2 beta sqrt(mbar k) with
// this step's tangent stiffness; mbar the reduced mass, or the mass of the only dynamic body (pass 0 or
// inf for a fixed one). Throws std::invalid_argument for negative ratios or no dynamic body.
void setMindlinDamping(MindlinPhys& phys, Real mass1, Real mass2, Real betan, Real betas);

} // namespace pe
