#include "law/Ip2_FrictMat_FrictMat_FrictPhys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pe {

FrictPhys Ip2_FrictMat_FrictMat_FrictPhys::go(const FrictMat& m1, const FrictMat& m2, Real radius1,
                                              Real radius2) {
    const Real Ra = radius1 > 0 ? radius1 : radius2;
    const Real Rb = radius2 > 0 ? radius2 : radius1;
    const Real kna = m1.young * Ra, knb = m2.young * Rb;
    const Real ksa = kna * m1.poisson, ksb = knb * m2.poisson;
    FrictPhys p;
    p.kn = 2 * kna * knb / (kna + knb);
    p.ks = ksa + ksb > 0 ? 2 * ksa * ksb / (ksa + ksb) : 0;
    p.tangensOfFrictionAngle = frictionTangent(m1, m2);
    p.radius1 = radius1;
    p.radius2 = radius2;
    return p;
}

void setDampingRatios(FrictPhys& phys, Real mass1, Real mass2, Real normalRatio, Real shearRatio) {
    if (!std::isfinite(normalRatio) || normalRatio < 0)
        throwInvalid("setDampingRatios", "normalRatio", normalRatio, "must be finite and >= 0");
    if (!std::isfinite(shearRatio) || shearRatio < 0)
        throwInvalid("setDampingRatios", "shearRatio", shearRatio, "must be finite and >= 0");
    const bool free1 = std::isfinite(mass1) && mass1 > 0, free2 = std::isfinite(mass2) && mass2 > 0;
    if (!free1 && !free2)
        throwInvalid("setDampingRatios", "mass1", mass1, "and mass2: one must be finite and > 0");
    const Real m = free1 && free2 ? mass1 * mass2 / (mass1 + mass2) : (free1 ? mass1 : mass2);
    phys.cn = 2 * normalRatio * std::sqrt(phys.kn * m);
    phys.cs = 2 * shearRatio * std::sqrt(phys.ks * m);
}

} // namespace pe
