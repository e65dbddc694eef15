#include "law/Ip2_FrictMat_FrictMat_MindlinPhys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pe {

MindlinPhys Ip2_FrictMat_FrictMat_MindlinPhys::go(const FrictMat& m1, const FrictMat& m2, Real radius1,
                                                  Real radius2) {
    const Real Ea = m1.young, Eb = m2.young, Va = m1.poisson, Vb = m2.poisson;
    const Real Da = radius1 > 0 ? radius1 : radius2, Db = radius2 > 0 ? radius2 : radius1;
    const Real Ga = Ea / (2 * (1 + Va)), Gb = Eb / (2 * (1 + Vb));
    const Real G = 1.0 / ((2 - Va) / Ga + (2 - Vb) / Gb);
    const Real E = Ea * Eb / ((1. - std::pow(Va, 2)) * Eb + (1. - std::pow(Vb, 2)) * Ea);
    // A flat face (radius +inf) leaves the other surface's radius (the quotient would be inf / inf).
    const Real R = std::isinf(Da) ? Db : std::isinf(Db) ? Da : Da * Db / (Da + Db);
    MindlinPhys p;
    p.kno = 4. / 3. * E * std::sqrt(R);
    p.kso = 8 * std::sqrt(R) * G;
    p.tangensOfFrictionAngle = frictionTangent(m1, m2);
    p.radius1 = radius1;
    p.radius2 = radius2;
    return p;
}

void setMindlinDamping(MindlinPhys& phys, Real mass1, Real mass2, Real betan, Real betas) {
    auto bad = [](const char* what, Real v) {
        std::ostringstream s;
        s.precision(17);
        s << "setMindlinDamping: " << what << " = " << v << " must be finite and >= 0";
        throw std::invalid_argument(s.str());
    };
    if (!std::isfinite(betan) || betan < 0) bad("betan", betan);
    if (!std::isfinite(betas) || betas < 0) bad("betas", betas);
    const bool dyn1 = std::isfinite(mass1) && mass1 > 0, dyn2 = std::isfinite(mass2) && mass2 > 0;
    if (!dyn1 && !dyn2)
        throw std::invalid_argument("setMindlinDamping: neither mass1 nor mass2 is finite and > 0");
    phys.mbar = dyn1 && dyn2 ? mass1 * mass2 / (mass1 + mass2) : (dyn1 ? mass1 : mass2);
    phys.betan = betan;
    phys.betas = betas;
}

} // namespace pe
