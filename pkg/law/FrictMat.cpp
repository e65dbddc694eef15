#include "law/FrictMat.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pe {

void throwInvalid(const char* name, const char* what, Real v, const char* rule) {
    std::ostringstream s;
    s.precision(17);
    s << name << "." << what << " = " << v << " " << rule;
    throw std::invalid_argument(s.str());
}

void checkFrictMat(const FrictMat& m, const char* name) {
    if (!std::isfinite(m.young) || !(m.young > 0))
        throwInvalid(name, "young", m.young, "must be finite and > 0 [Pa]");
    if (!std::isfinite(m.poisson) || m.poisson < 0)
        throwInvalid(name, "poisson", m.poisson, "must be finite and >= 0");
    if (!std::isfinite(m.frictionAngle) || m.frictionAngle < 0 || m.frictionAngle >= M_PI / 2)
        throwInvalid(name, "frictionAngle", m.frictionAngle, "must be in [0, pi/2) [rad]");
}

} // namespace pe
