#pragma once
// Seeded random PE-PE contact configurations by shape class, for the contact tests and benchmark
// (verification only, never on a hot path).
//
// Construction with a known answer: pick unit n, place body 2 so that its support point along -n sits
// on body 1's support point along n, then move it by -delta n. For delta <= 0 the signed distance is
// exactly delta and n the normal (the two points are the closest pair); for delta > 0 the bodies surely
// overlap and delta bounds the depth from above (n is a stationary direction of g with g(n) = delta,
// the global minimum for shallow overlaps, not necessarily for deep ones at sharp points).
#include "geom/ScGeom.hpp"

#include <array>
#include <cmath>
#include <iterator>
#include <random>
#include <string>

namespace pe::scenario {

enum class ShapeClass { Ellipsoid, PolyEllipsoid, Needle, Disc, HalfDome, FlatFaces, Mixed };
constexpr int numShapeClasses = 7;

inline const char* name(ShapeClass c) {
    static const char* const names[] = {"ellipsoid", "polyellipsoid", "needle", "disc",
                                        "halfdome",  "flatfaces",     "mixed"};
    return names[static_cast<int>(c)];
}

struct Config {
    PolyEllipsoid s1, s2;
    Pose p1, p2;
    Vector3r normal; // the constructed normal, global
    Real delta;      // the constructed signed distance (exact for <= 0, an upper bound for > 0) [length]
    Real scale;      // least semi-axis of the smaller particle [length]
};

inline Real uniform(std::mt19937_64& rng, Real lo, Real hi) {
    return std::uniform_real_distribution<Real>(lo, hi)(rng);
}
inline Real logUniform(std::mt19937_64& rng, Real lo, Real hi) {
    return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<Real> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}
inline Vector3r randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<Real> g;
    return Vector3r(g(rng), g(rng), g(rng)).normalized();
}

// A shape of class c (FlatFaces and Mixed draw from the others). Flat sides, where a class has one,
// are on -z: the half-dome's c- = 0.02 c+, the disc's c = 0.05 a.
inline PolyEllipsoid randomShape(ShapeClass c, std::mt19937_64& rng) {
    const Real size = logUniform(rng, 0.5, 2.0);
    std::array<Real, 6> a;
    switch (c) {
    case ShapeClass::Ellipsoid: {
        const Real x = logUniform(rng, 0.3, 1), y = logUniform(rng, 0.3, 1), z = logUniform(rng, 0.3, 1);
        a = {x, x, y, y, z, z};
        break;
    }
    case ShapeClass::PolyEllipsoid:
        for (auto& v : a)
            v = logUniform(rng, 0.1, 1);
        break;
    case ShapeClass::Needle:
        a = {1,
             uniform(rng, 0.6, 1),
             uniform(rng, 0.1, 0.12),
             uniform(rng, 0.1, 0.12),
             uniform(rng, 0.1, 0.12),
             uniform(rng, 0.1, 0.12)};
        break;
    case ShapeClass::Disc: {
        const Real r = uniform(rng, 0.9, 1);
        a = {r,       uniform(rng, 0.9, 1) * r, uniform(rng, 0.9, 1) * r, uniform(rng, 0.9, 1) * r, 0.05 * r,
             0.05 * r};
        break;
    }
    case ShapeClass::HalfDome: {
        const Real h = uniform(rng, 0.6, 1);
        a = {uniform(rng, 0.6, 1),
             uniform(rng, 0.6, 1),
             uniform(rng, 0.6, 1),
             uniform(rng, 0.6, 1),
             h,
             0.02 * h};
        break;
    }
    case ShapeClass::FlatFaces:
        return randomShape(uniform(rng, 0, 1) < 0.5 ? ShapeClass::HalfDome : ShapeClass::Disc, rng);
    case ShapeClass::Mixed:
        return randomShape(static_cast<ShapeClass>(std::uniform_int_distribution<int>(0, 4)(rng)), rng);
    }
    for (auto& v : a)
        v *= size;
    return PolyEllipsoid(a);
}

// Places body 2 against body 1 (centre c1, rotations given) along n with signed distance delta.
inline Config assemble(const PolyEllipsoid& s1, const PolyEllipsoid& s2, const Vector3r& c1,
                       const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2, const Vector3r& n,
                       Real delta) {
    const Matrix3r R1 = q1.toRotationMatrix(), R2 = q2.toRotationMatrix();
    const Vector3r P1 = c1 + R1 * s1.support(R1.transpose() * n);
    const Vector3r c2 = P1 - R2 * s2.support(-(R2.transpose() * n)) - delta * n;
    Config cf{
        s1, s2, Pose{c1, q1, c1}, Pose{c2, q2, c2}, n, delta, std::min(s1.minSemiAxis(), s2.minSemiAxis())};
    // Centroids off the geometric centre, as for real asymmetric particles (only branches depend on them).
    cf.p1.centroid = c1 + R1 * Vector3r(0.01, -0.02, 0.03);
    cf.p2.centroid = c2 + R2 * Vector3r(-0.03, 0.01, 0.02);
    return cf;
}

// delta is relative to the least semi-axis of the smaller particle.
inline Config make(ShapeClass c, Real deltaRelative, std::mt19937_64& rng) {
    const PolyEllipsoid s1 = randomShape(c, rng), s2 = randomShape(c, rng);
    const Real scale = std::min(s1.minSemiAxis(), s2.minSemiAxis());
    const Vector3r c1(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    const Eigen::Quaterniond q1 = randomRotation(rng);
    if (c != ShapeClass::FlatFaces)
        return assemble(s1, s2, c1, q1, randomRotation(rng), randomUnit(rng), deltaRelative * scale);
    // Flat side of 1 (its -z) facing flat side of 2, tilted by up to 1e-2 rad, anywhere from 1e-8.
    const Vector3r n = -(q1 * Vector3r::UnitZ());
    const Eigen::Quaterniond face =
        Eigen::Quaterniond::FromTwoVectors(Vector3r::UnitZ(), n) *
        Eigen::Quaterniond(Eigen::AngleAxisd(uniform(rng, 0, 6.283185307179586), Vector3r::UnitZ()));
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(logUniform(rng, 1e-8, 1e-2), n.unitOrthogonal()));
    return assemble(s1, s2, c1, q1, (tilt * face).normalized(), n, deltaRelative * scale);
}

// Signed distance drawn for the stress tests: overlaps from 1e-9 to 0.5, gaps from 1e-9 to 1e-1 of
// the least semi-axis, log-uniform, half each.
inline Real randomDelta(std::mt19937_64& rng) {
    return uniform(rng, 0, 1) < 0.5 ? logUniform(rng, 1e-9, 0.5) : -logUniform(rng, 1e-9, 0.1);
}

// How far a contact normal turns in one step of a DEM run [rad], drawn from the decades that
// scripts/bench/warm_angles.py measured on the engine benchmark's deposition (N = 1000, 0.16 s:
// median in [1e-6, 1e-5), 1 % above 1e-3), log-uniform within a decade.
inline Real demTurn(std::mt19937_64& rng) {
    // decades [1e-9, 1e-8) ... [1e-2, 1e-1)
    static const double fraction[] = {0.0008, 0.0402, 0.1306, 0.3466, 0.3593, 0.1112, 0.0111, 0.0001};
    std::discrete_distribution<int> decade(std::begin(fraction), std::end(fraction));
    const int k = decade(rng);
    return std::pow(10., -9 + k + uniform(rng, 0, 1));
}

// n turned by angle [rad] about a random axis orthogonal to it.
inline Vector3r perturb(const Vector3r& n, Real angle, std::mt19937_64& rng) {
    Vector3r axis = randomUnit(rng).cross(n);
    if (axis.norm() < 1e-6) axis = n.unitOrthogonal();
    return Eigen::AngleAxisd(angle, axis.normalized()) * n;
}

} // namespace pe::scenario
