#pragma once
// Seeded angular poly-ellipsoid pairs for the angular contact tests and benchmark, in the classes of
// PolytopeScenarios.hpp: separated (gaps 1e-6..1 of the size), touching (overlap or gap 1e-12..1e-9 of
// the size along the MTD normal), vertex-face (B's lowest vertex into a face of A, inside it),
// edge-edge (an edge of each along the normal, crossed), face-face (a face of B on a face of A, B
// tilted up to 1e-3 rad), parallel (one centrally symmetric shape twice, unturned: a face and its
// mirror image are parallel in floating point), deep (overlap 0.05..0.5 of the size along a random
// direction). "size" is the smaller least semi-axis.
#include "geom/ConvexPolytopeMtd.hpp"
#include "geom/PosedAngularPolyEllipsoid.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace pe::angular_scenario {

enum Class { Separated, Touching, VertexFace, EdgeEdge, FaceFace, Parallel, Deep, NumClasses };
inline const char* className(int c) {
    static const char* names[] = {"separated", "touching", "vertex-face", "edge-edge",
                                  "face-face", "parallel", "deep"};
    return names[c];
}

inline double logUniform(std::mt19937_64& rng, double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}
inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}
inline Real leastSemiAxis(const AngularPolyEllipsoid& s) {
    return *std::min_element(s.semiAxes().begin(), s.semiAxes().end());
}

// Shapes of one level: six independent semi-axes 0.3..1 (log-uniform), and symmetric ones
// (a+ = a-, b+ = b-, c+ = c-) for the parallel class.
struct Pool {
    std::vector<AngularPolyEllipsoid> any, symmetric;
    Pool(std::mt19937_64& rng, int level, int n) {
        for (int i = 0; i < n; ++i) {
            std::array<Real, 6> a, s;
            for (int k = 0; k < 6; ++k)
                a[k] = logUniform(rng, 0.3, 1);
            for (int k = 0; k < 3; ++k)
                s[2 * k] = s[2 * k + 1] = logUniform(rng, 0.3, 1);
            any.emplace_back(a, level);
            symmetric.emplace_back(s, level);
        }
    }
    const AngularPolyEllipsoid& pick(std::mt19937_64& rng, bool sym = false) const {
        const auto& v = sym ? symmetric : any;
        return v[std::uniform_int_distribution<int>(0, int(v.size()) - 1)(rng)];
    }
};

struct Config {
    const AngularPolyEllipsoid* A;
    const AngularPolyEllipsoid* B;
    Vector3r posA, posB;
    Eigen::Quaterniond oriA, oriB;
    Real size; // smaller least semi-axis [length]
};

inline PosedAngularPolyEllipsoid posedA(const Config& c) {
    return {*c.A, c.posA, c.oriA};
}
inline PosedAngularPolyEllipsoid posedB(const Config& c) {
    return {*c.B, c.posB, c.oriB};
}

inline std::vector<Vector3r> worldVertices(const AngularPolyEllipsoid& s, const Vector3r& pos,
                                           const Eigen::Quaterniond& q) {
    const PosedAngularPolyEllipsoid p(s, pos, q);
    std::vector<Vector3r> v(p.numVertices());
    for (int i = 0; i < p.numVertices(); ++i)
        v[i] = p.vertex(i);
    return v;
}

// Shape-frame outward unit normal and centroid of mesh face f.
inline Vector3r faceNormal(const AngularPolyEllipsoid& s, int f) {
    const Eigen::Vector3i t = s.mesh().faces()[f];
    return (s.vertex(t[1]) - s.vertex(t[0])).cross(s.vertex(t[2]) - s.vertex(t[0])).normalized();
}
inline Vector3r faceCentroid(const AngularPolyEllipsoid& s, int f) {
    const Eigen::Vector3i t = s.mesh().faces()[f];
    return (s.vertex(t[0]) + s.vertex(t[1]) + s.vertex(t[2])) / 3;
}

// B shifted (keeping lateral, its component across u) so that A and B overlap by delta (< 0: gap)
// along unit u.
inline void place(Config& c, const Vector3r& u, Real delta, const Vector3r& lateral) {
    const auto a = posedA(c);
    const Real hA = u.dot(a.vertex(a.support(u)));
    const PosedAngularPolyEllipsoid b0(*c.B, Vector3r::Zero(), c.oriB);
    const Real lB = u.dot(b0.vertex(b0.support(-u)));
    c.posB = c.posA + lateral - u * u.dot(lateral) + u * (hA - delta - lB - u.dot(c.posA));
}

inline Config draw(int cls, std::mt19937_64& rng, const Pool& pool) {
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> g;
    const auto randomDir = [&] { return Vector3r(g(rng), g(rng), g(rng)).normalized(); };
    const auto about = [](const Vector3r& axis, double angle) {
        return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
    };
    Config c;
    c.posA = Vector3r(g(rng), g(rng), g(rng)) * 0.5;
    c.A = &pool.pick(rng, cls == Parallel);
    c.B = cls == Parallel ? c.A : &pool.pick(rng);
    c.size = std::min(leastSemiAxis(*c.A), leastSemiAxis(*c.B));
    const Eigen::Quaterniond global = randomRotation(rng);
    const Vector3r up = global * Vector3r::UnitZ();
    const auto randomFace = [&](const AngularPolyEllipsoid& s) {
        return std::uniform_int_distribution<int>(0, s.mesh().faceCount() - 1)(rng);
    };
    // A turned so that shape-frame direction m points along up.
    const auto pointUp = [&](const Vector3r& m) {
        return global * Eigen::Quaterniond::FromTwoVectors(m, Vector3r::UnitZ());
    };
    switch (cls) {
    case Separated:
    case Deep:
    case Touching: {
        c.oriA = randomRotation(rng);
        c.oriB = randomRotation(rng);
        const Vector3r u = randomDir();
        const Real delta =
            cls == Deep ? (0.05 + 0.45 * u01(rng)) * c.size : -logUniform(rng, 1e-6, 1) * c.size;
        place(c, u, delta, Vector3r(g(rng), g(rng), g(rng)) * 0.2 * c.size);
        if (cls != Touching) return c;
        // Moved along the solver's own normal to an overlap or gap of 1e-12..1e-9 of the size.
        const PolytopeMtd r = convexPolytopeMtd(posedA(c), posedB(c));
        const Real d = (u01(rng) < 0.5 ? -1 : 1) * logUniform(rng, 1e-12, 1e-9) * c.size;
        c.posB += r.normal * (r.depth - d);
        return c;
    }
    case VertexFace: {
        const int f = randomFace(*c.A);
        c.oriA = pointUp(faceNormal(*c.A, f));
        c.oriB = randomRotation(rng);
        // A point inside the face (barycentric weights >= 0.1), B's lowest vertex above it.
        Real w0 = 0.1 + 0.7 * u01(rng), w1 = 0.1 + (0.8 - w0) * u01(rng);
        const Eigen::Vector3i t = c.A->mesh().faces()[f];
        const Vector3r x = c.posA + c.oriA * (w0 * c.A->vertex(t[0]) + w1 * c.A->vertex(t[1]) +
                                              (1 - w0 - w1) * c.A->vertex(t[2]));
        place(c, up, logUniform(rng, 1e-9, 0.1) * c.size, x - c.posA);
        const auto b = posedB(c);
        const Vector3r low = b.vertex(b.support(-up)) - c.posB;
        c.posB -= low - up * up.dot(low);
        return c;
    }
    case EdgeEdge: {
        // An edge's outward bisector (the sum of its faces' normals) up for A, down for B.
        const auto edgeOf = [&](const AngularPolyEllipsoid& s, Vector3r& mid, Vector3r& out) {
            const int f = randomFace(s), k = std::uniform_int_distribution<int>(0, 2)(rng);
            const Eigen::Vector3i t = s.mesh().faces()[f];
            const int p = t[k], q = t[(k + 1) % 3];
            int other = -1; // the face across edge p -> q holds q -> p
            for (int h = 0; h < s.mesh().faceCount() && other < 0; ++h)
                for (int j = 0; j < 3; ++j)
                    if (s.mesh().faces()[h][j] == q && s.mesh().faces()[h][(j + 1) % 3] == p) other = h;
            out = (faceNormal(s, f) + faceNormal(s, other)).normalized();
            mid = (s.vertex(p) + s.vertex(q)) / 2;
        };
        Vector3r midA, outA, midB, outB;
        edgeOf(*c.A, midA, outA);
        edgeOf(*c.B, midB, outB);
        c.oriA = pointUp(outA);
        c.oriB = global * about(Vector3r::UnitZ(), 0.3 + 2.5 * u01(rng)) *
                 Eigen::Quaterniond::FromTwoVectors(outB, -Vector3r::UnitZ());
        const Vector3r lateral = c.oriA * midA - c.oriB * midB;
        place(c, up, logUniform(rng, 1e-9, 0.1) * c.size, lateral);
        return c;
    }
    case FaceFace:
    case Parallel: {
        const int f = randomFace(*c.A);
        const Vector3r nA = faceNormal(*c.A, f), cA = faceCentroid(*c.A, f);
        if (cls == Parallel) {
            // The face mirrored through the centre: its normal is -nA bit for bit.
            const Eigen::Vector3i t = c.A->mesh().faces()[f];
            c.oriA = c.oriB = Eigen::Quaterniond::Identity();
            const Real delta = logUniform(rng, 1e-9, 0.1) * c.size;
            const Vector3r shift = 0.3 * u01(rng) * (c.A->vertex(t[0]) - cA);
            place(c, nA, delta, 2 * cA + shift);
            return c;
        }
        const int h = randomFace(*c.B);
        const Vector3r nB = faceNormal(*c.B, h), cB = faceCentroid(*c.B, h);
        const Eigen::Quaterniond spin = about(Vector3r::UnitZ(), 2 * M_PI * u01(rng));
        const Real maxTilt = 1e-3;
        const Eigen::Quaterniond tilt =
            about(randomDir().cross(Vector3r::UnitZ()).normalized(), logUniform(rng, 1e-9, maxTilt));
        c.oriA = pointUp(nA);
        c.oriB = global * tilt * spin * Eigen::Quaterniond::FromTwoVectors(nB, -Vector3r::UnitZ());
        const Vector3r lateral = c.oriA * cA - c.oriB * cB;
        place(c, up, logUniform(rng, 1e-9, 0.1) * c.size, lateral);
        return c;
    }
    }
    return c;
}

} // namespace pe::angular_scenario
