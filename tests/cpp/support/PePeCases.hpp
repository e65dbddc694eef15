#pragma once
// Shorthands the PE-PE contact tests share over scenario::Config (verification/ContactScenarios.hpp).
#include "geom/Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom.hpp"
#include "verification/ContactScenarios.hpp"

namespace pe::test {

inline bool solve(const scenario::Config& c, const Vector3r* warm, ScGeom& out, const Ig2Params& prm = {}) {
    return Ig2_PolyEllipsoid_PolyEllipsoid_ScGeom::go(c.s1, c.p1, c.s2, c.p2, warm, prm, out);
}

// The configuration with body 2 moved by `by` [length].
inline scenario::Config shifted(scenario::Config c, const Vector3r& by) {
    c.p2.centre += by;
    c.p2.centroid += by;
    return c;
}

} // namespace pe::test
