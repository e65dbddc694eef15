#pragma once
// The paper's baseline (Cleary et al. 1997 style): Newton-Raphson on the implicit functions for the
// point pair x1 on surface 1, x2 on surface 2 with grad F1(x1) + nu grad F2(x2) = 0 and
// x2 - x1 = mu grad F1(x1); started from the support points along warmNormal (or the centre line).
// For the benchmark only: no globalisation, so it can fail where the paper says it does (sharp edges).
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "geom/ScGeom.hpp"
#include "shape/PolyEllipsoid.hpp"

namespace pe {

// Returns like Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(); separated pairs are found only by
// converging (no early exit).
bool contactNewtonRaphson(const PolyEllipsoid& s1, const Pose& p1, const PolyEllipsoid& s2, const Pose& p2,
                          const Vector3r* warmNormal, const Ig2Params& prm, ScGeom& out);

} // namespace pe
