#pragma once
// Seeded random shapes and rotations shared by the C++ tests.
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>
#include <random>

namespace pe::test {

inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}

// Semi-axes drawn log-uniformly in [lo, hi].
inline PolyEllipsoid randomShape(std::mt19937_64& rng, double lo = 0.1, double hi = 1.0) {
    std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
    std::array<double, 6> a;
    for (auto& x : a)
        x = std::exp(u(rng));
    return PolyEllipsoid(a);
}

} // namespace pe::test
