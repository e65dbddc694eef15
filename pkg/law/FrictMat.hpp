#pragma once
// FrictMat: the material numbers YADE's Ip2_FrictMat_FrictMat_FrictPhys reads (pkg/dem/FrictPhys.cpp).
#include "base/Types.hpp"

#include <algorithm>
#include <cmath>

namespace pe {

struct FrictMat {
    Real young = 1e9;         // [Pa] YADE's ElastMat.young default
    Real poisson = 0.25;      // [-] in YADE the shear/normal stiffness ratio ks/kn, not a true Poisson ratio
    Real frictionAngle = 0.5; // [rad] YADE's FrictMat.frictionAngle default
};

// A contact's tan(phi) from its two materials, phi = min(phi1, phi2), as both of YADE's Ip2 for FrictMat
// make it: one function, so that a contact made anew and one whose friction is refreshed agree.
inline Real frictionTangent(const FrictMat& m1, const FrictMat& m2) {
    return std::tan(std::min(m1.frictionAngle, m2.frictionAngle));
}

// Throws std::invalid_argument naming `name` and the value if young is not finite and > 0, poisson not
// finite and >= 0, or frictionAngle not in [0, pi/2).
void checkFrictMat(const FrictMat& m, const char* name);

// Throws std::invalid_argument "name.what = v rule" (v printed exactly): the refusal of every law input.
[[noreturn]] void throwInvalid(const char* name, const char* what, Real v, const char* rule);

} // namespace pe
