#pragma once
// Seeded pairs of a smooth poly-ellipsoid A and an angular one B for the smooth-angular contact's tests
// and benchmark. Semi-axes log-uniform in 0.1..1 (aspect ratios to 10:1), levels 0..4. Classes:
// vertex-surface, edge-surface, face-surface (a vertex, an edge's bisector or a face of B turned
// against A's support point along a random direction and overlapping by 1e-9..0.3 of the size; the
// face tilted up to 1e-3 rad), shallow (random turns, overlap or gap 1e-9..1e-2 of the size), deep
// (random turns, overlap 0.05..0.5 of the size), separated (gap 1e-6..1 of the size); in the last
// three the two support points along the random direction are aligned to 0.3 of the size. Overlaps
// are set along the placing direction, so the minimum translation distance is at most that. "size"
// is the smaller least semi-axis.
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace pe::smooth_angular_scenario {

enum Class { VertexSurface, EdgeSurface, FaceSurface, Shallow, Deep, Separated, NumClasses };
inline const char* className(int c) {
    static const char* names[] = {"vertex-surface", "edge-surface", "face-surface",
                                  "shallow",        "deep",         "separated"};
    return names[c];
}

struct Config {
    PolyEllipsoid A;
    AngularPolyEllipsoid B;
    Vector3r posA, posB;
    Eigen::Quaterniond oriA, oriB;
    Real size;
};

inline double logUniform(std::mt19937_64& rng, double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}
inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}
inline std::array<Real, 6> randomAxes(std::mt19937_64& rng) {
    std::array<Real, 6> a;
    for (Real& x : a)
        x = logUniform(rng, 0.1, 1);
    return a;
}

// Outward unit normal of B's face (i, j, k), shape frame.
inline Vector3r faceNormalOf(const AngularPolyEllipsoid& b, int i, int j, int k) {
    Vector3r n = (b.vertex(j) - b.vertex(i)).cross(b.vertex(k) - b.vertex(i)).normalized();
    return n.dot(b.vertex(i)) < 0 ? Vector3r(-n) : n;
}

// posB such that g(up) = delta, B's shape-frame point xB laterally at A's support point along up.
inline void place(Config& c, const Vector3r& up, Real delta, const Vector3r& xB) {
    const Matrix3r Ra = c.oriA.toRotationMatrix(), Rb = c.oriB.toRotationMatrix();
    const Real hA = c.A.supportFunction(Ra.transpose() * up);
    Real hB = -INFINITY; // max over B (from its centre) along -up
    for (int j = 0; j < c.B.vertexCount(); ++j)
        hB = std::max(hB, -up.dot(Rb * c.B.vertex(j)));
    const Vector3r sA = Ra * c.A.support(Ra.transpose() * up);
    Vector3r lateral = sA - Rb * xB;
    lateral -= up * up.dot(lateral);
    c.posB = c.posA + lateral + up * (hA + hB - delta);
}

inline Config draw(int cls, int level, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> gauss;
    const auto randomDir = [&] { return Vector3r(gauss(rng), gauss(rng), gauss(rng)).normalized(); };
    Config c{PolyEllipsoid(randomAxes(rng)),
             AngularPolyEllipsoid(randomAxes(rng), level),
             Vector3r(gauss(rng), gauss(rng), gauss(rng)) * 0.5,
             Vector3r::Zero(),
             randomRotation(rng),
             randomRotation(rng),
             0};
    c.size = std::min(c.A.minSemiAxis(), *std::min_element(c.B.semiAxes().begin(), c.B.semiAxes().end()));
    const Vector3r up = randomDir();
    const OctahedronMesh& m = c.B.mesh();
    const Eigen::Vector3i f = m.faces()[std::uniform_int_distribution<int>(0, m.faceCount() - 1)(rng)];
    // B turned so that shape-frame direction d points along -up, spun about it.
    const auto turnB = [&](const Vector3r& d) {
        const Eigen::Quaterniond spin(Eigen::AngleAxisd(2 * M_PI * u01(rng), up));
        c.oriB = spin * Eigen::Quaterniond::FromTwoVectors(d, -up);
    };
    switch (cls) {
    case VertexSurface: {
        const int j = f[0];
        // The mean of its faces' normals: inside its normal cone.
        Vector3r d = Vector3r::Zero();
        const int* nb = m.neighbours(j);
        for (int p = 0; p < m.neighbourCount(j); ++p)
            for (int q = 0; q < m.neighbourCount(j); ++q)
                for (int r = 0; r < m.neighbourCount(nb[p]); ++r)
                    if (m.neighbours(nb[p])[r] == nb[q] && p < q) d += faceNormalOf(c.B, j, nb[p], nb[q]);
        turnB(d.normalized());
        place(c, up, logUniform(rng, 1e-9, 0.3) * c.size, c.B.vertex(j));
        break;
    }
    case EdgeSurface: {
        const int i = f[0], j = f[1];
        int other = -1;
        for (int p = 0; p < m.neighbourCount(i); ++p)
            for (int q = 0; q < m.neighbourCount(j); ++q)
                if (m.neighbours(i)[p] == m.neighbours(j)[q] && m.neighbours(i)[p] != f[2])
                    other = m.neighbours(i)[p];
        turnB((faceNormalOf(c.B, i, j, f[2]) + faceNormalOf(c.B, i, j, other)).normalized());
        place(c, up, logUniform(rng, 1e-9, 0.3) * c.size, (c.B.vertex(i) + c.B.vertex(j)) / 2);
        break;
    }
    case FaceSurface: {
        turnB(faceNormalOf(c.B, f[0], f[1], f[2]));
        const Vector3r axis = randomDir().cross(up).normalized();
        c.oriB = Eigen::Quaterniond(Eigen::AngleAxisd(logUniform(rng, 1e-9, 1e-3), axis)) * c.oriB;
        const Vector3r cf = (c.B.vertex(f[0]) + c.B.vertex(f[1]) + c.B.vertex(f[2])) / 3;
        place(c, up, logUniform(rng, 1e-9, 0.3) * c.size, cf);
        break;
    }
    case Shallow:
    case Deep:
    case Separated: {
        const Real delta = cls == Deep      ? (0.05 + 0.45 * u01(rng)) * c.size
                           : cls == Shallow ? (u01(rng) < 0.5 ? -1 : 1) * logUniform(rng, 1e-9, 1e-2) * c.size
                                            : -logUniform(rng, 1e-6, 1) * c.size;
        // B's support point along -up laterally at A's along up, give or take 0.3 of the size: the
        // overlap (or gap) delta is then between the two bodies, not only their shadows (placing the
        // centres on a line along up leaves elongated, turned bodies apart).
        const Matrix3r Rb = c.oriB.toRotationMatrix();
        int low = 0;
        for (int j = 1; j < c.B.vertexCount(); ++j)
            if (up.dot(Rb * c.B.vertex(j)) < up.dot(Rb * c.B.vertex(low))) low = j;
        const Vector3r off = Vector3r(gauss(rng), gauss(rng), gauss(rng)) * 0.3 * c.size;
        place(c, up, delta, c.B.vertex(low) + Rb.transpose() * (off - up * up.dot(off)));
        break;
    }
    }
    return c;
}

} // namespace pe::smooth_angular_scenario
