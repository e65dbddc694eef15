#pragma once
// The FrictMat most engine tests give their pebbles: stiff enough for small overlaps at their
// unit size, frictional enough that sliding and sticking both occur.
#include "law/FrictMat.hpp"

namespace pe::test {

inline FrictMat pebbleMaterial() {
    FrictMat m;
    m.young = 1e7;
    m.poisson = 0.3;
    m.frictionAngle = 0.5;
    return m;
}

} // namespace pe::test
