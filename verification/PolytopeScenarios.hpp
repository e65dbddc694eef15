#pragma once
// Seeded test polytopes and contact configurations for the polytope MTD test and benchmark (needs
// CGAL for the random hulls). Classes: separated (gaps 1e-6..1 of the size), touching (overlap or
// gap 1e-12..1e-9 along the MTD normal), vertex-face, edge-edge, face-face (faces tilted up to 1e-3 rad),
// parallel (faces parallel in floating point: axis-aligned boxes turned about the vertical only), deep
// (overlap 0.05..0.5 of the size along a random direction). "size" is the smaller inradius.
#include "geom/ConvexPolytope.hpp"
#include "geom/ConvexPolytopeMtd.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace pe::polytope_scenario {

struct TestPolytope {
    std::unique_ptr<ConvexPolytope> shape;
    std::vector<std::vector<int>> faces;
    Real inradius; // least distance from the frame's origin (inside) to a face plane [length]
    std::string kind;
};

inline Real inradiusOf(const std::vector<Vector3r>& v, const std::vector<std::vector<int>>& faces) {
    Real r = std::numeric_limits<Real>::infinity();
    for (const auto& f : faces) {
        const Vector3r n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
        r = std::min(r, n.dot(v[f[0]]));
    }
    return r;
}

inline TestPolytope makePolytope(std::vector<Vector3r> v, std::vector<std::vector<int>> faces,
                                 std::string kind) {
    TestPolytope t;
    t.inradius = inradiusOf(v, faces);
    t.shape = std::make_unique<ConvexPolytope>(std::move(v), faces);
    t.faces = std::move(faces);
    t.kind = std::move(kind);
    return t;
}

inline TestPolytope makeBox(const Vector3r& h) {
    std::vector<Vector3r> v;
    for (int i = 0; i < 8; ++i)
        v.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
    return makePolytope(
        v, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}, "box");
}

inline TestPolytope makeOctahedron(const Vector3r& a) {
    std::vector<Vector3r> v = {{a.x(), 0, 0},  {-a.x(), 0, 0}, {0, a.y(), 0},
                               {0, -a.y(), 0}, {0, 0, a.z()},  {0, 0, -a.z()}};
    return makePolytope(
        v, {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}},
        "octahedron");
}

// Hull of n random points on the ellipsoid of semi-axes a (all are vertices: the surface is convex).
inline TestPolytope makeRandomHull(std::mt19937_64& rng, int n, const Vector3r& a) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    std::normal_distribution<double> g;
    std::vector<K::Point_3> pts;
    for (int i = 0; i < n; ++i) {
        const Vector3r d = Vector3r(g(rng), g(rng), g(rng)).normalized().cwiseProduct(a);
        pts.emplace_back(d.x(), d.y(), d.z());
    }
    CGAL::Surface_mesh<K::Point_3> hull;
    CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
    std::vector<Vector3r> v;
    std::vector<int> index(hull.number_of_vertices() + hull.number_of_removed_vertices(), -1);
    for (auto vi : hull.vertices()) {
        index[vi.idx()] = int(v.size());
        const auto& p = hull.point(vi);
        v.emplace_back(p.x(), p.y(), p.z());
    }
    Vector3r mean = Vector3r::Zero(); // inside the hull, which need not hold the ellipsoid's centre
    for (const auto& x : v)
        mean += x;
    mean /= Real(v.size());
    for (auto& x : v)
        x -= mean;
    std::vector<std::vector<int>> faces;
    for (auto f : hull.faces()) {
        std::vector<int> face;
        for (auto vi : hull.vertices_around_face(hull.halfedge(f)))
            face.push_back(index[vi.idx()]);
        faces.push_back(face);
    }
    return makePolytope(v, faces, "hull" + std::to_string(v.size()));
}

inline Eigen::Quaterniond randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}

inline double logUniform(std::mt19937_64& rng, double lo, double hi) {
    return std::exp(std::uniform_real_distribution<double>(std::log(lo), std::log(hi))(rng));
}

// Semi-axes with aspect up to 10:1, the largest 1.
inline Vector3r randomAxes(std::mt19937_64& rng) {
    return Vector3r(1, logUniform(rng, 0.1, 1), logUniform(rng, 0.1, 1));
}

// Shapes drawn from: random hulls of 6..maxVertices vertices (log-uniform), boxes, octahedra.
struct Pool {
    std::vector<TestPolytope> hulls, boxes, octahedra;
    Pool(std::mt19937_64& rng, int nHulls, int maxVertices) {
        for (int i = 0; i < nHulls; ++i)
            hulls.push_back(
                makeRandomHull(rng, int(std::lround(logUniform(rng, 6, maxVertices))), randomAxes(rng)));
        hulls.push_back(makeRandomHull(rng, maxVertices, randomAxes(rng)));
        for (int i = 0; i < 8; ++i) {
            boxes.push_back(makeBox(randomAxes(rng)));
            octahedra.push_back(makeOctahedron(randomAxes(rng)));
        }
    }
    const TestPolytope& any(std::mt19937_64& rng) const {
        const int k = std::uniform_int_distribution<int>(0, 2)(rng);
        const auto& v = k == 0 ? hulls : k == 1 ? boxes : octahedra;
        return v[std::uniform_int_distribution<int>(0, int(v.size()) - 1)(rng)];
    }
    const TestPolytope& box(std::mt19937_64& rng) const {
        return boxes[std::uniform_int_distribution<int>(0, int(boxes.size()) - 1)(rng)];
    }
};

struct Config {
    const TestPolytope* A;
    const TestPolytope* B;
    Vector3r posA, posB;
    Eigen::Quaterniond oriA, oriB;
    Real size; // smaller inradius
};

enum Class { Separated, Touching, VertexFace, EdgeEdge, FaceFace, Parallel, Deep, NumClasses };
inline const char* className(int c) {
    static const char* names[] = {"separated", "touching", "vertex-face", "edge-edge",
                                  "face-face", "parallel", "deep"};
    return names[c];
}

// Local support value max_x d . (R x) of a polytope turned by R.
inline Real supportValue(const TestPolytope& p, const Eigen::Quaterniond& q, const Vector3r& d) {
    const PosedPolytope posed(*p.shape, Vector3r::Zero(), q);
    return d.dot(posed.vertex(posed.support(d)));
}

// Puts B so that A and B overlap by delta (< 0: gap) along unit u, B's centre offset by lateral.
inline void place(Config& c, const Vector3r& u, Real delta, const Vector3r& lateral) {
    const Real hA = c.posA.dot(u) + supportValue(*c.A, c.oriA, u);
    const Real lB = -supportValue(*c.B, c.oriB, -u); // min u . x of B at the origin
    c.posB = c.posA + lateral - u * u.dot(lateral) + u * (hA - delta - lB - u.dot(c.posA));
}

// A turned so that a vertex or edge of its own frame points along +z, B about the vertical.
inline Config draw(int cls, std::mt19937_64& rng, const Pool& pool) {
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> g;
    Config c;
    c.posA = Vector3r(g(rng), g(rng), g(rng)) * 0.5;
    const auto randomDir = [&] { return Vector3r(g(rng), g(rng), g(rng)).normalized(); };
    const Eigen::Quaterniond global = randomRotation(rng);
    const Vector3r up = global * Vector3r::UnitZ();
    const auto about = [](const Vector3r& axis, double angle) {
        return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
    };
    switch (cls) {
    case Separated:
    case Deep: {
        c.A = &pool.any(rng);
        c.B = &pool.any(rng);
        c.oriA = randomRotation(rng);
        c.oriB = randomRotation(rng);
        c.size = std::min(c.A->inradius, c.B->inradius);
        const Real delta =
            cls == Separated ? -logUniform(rng, 1e-6, 1) * c.size : (0.05 + 0.45 * u01(rng)) * c.size;
        place(c, randomDir(), delta, Vector3r::Zero());
        return c;
    }
    case Touching: {
        c.A = &pool.any(rng);
        c.B = &pool.any(rng);
        c.oriA = randomRotation(rng);
        c.oriB = randomRotation(rng);
        c.size = std::min(c.A->inradius, c.B->inradius);
        // Overlap along a random direction rarely means overlap at all; so overlap them, then move
        // B along the solver's MTD normal to the wanted signed depth (moving along the normal of
        // the nearest facet changes the depth by the move: the origin's projection stays on it).
        place(c, randomDir(), 0.2 * c.size, Vector3r::Zero());
        const PolytopeMtd r = convexPolytopeMtd(PosedPolytope(*c.A->shape, c.posA, c.oriA),
                                                PosedPolytope(*c.B->shape, c.posB, c.oriB));
        const Real delta = (u01(rng) < 0.5 ? -1 : 1) * logUniform(rng, 1e-12, 1e-9) * c.size;
        c.posB += r.normal * (r.depth - delta);
        return c;
    }
    case VertexFace: {
        // A box's top face, a random polytope's lowest vertex into it, somewhere inside the face.
        c.A = &pool.box(rng);
        c.B = &pool.any(rng);
        c.oriA = global;
        c.oriB = randomRotation(rng);
        c.size = std::min(c.A->inradius, c.B->inradius);
        const Vector3r h = c.A->shape->vertex(7);
        const Vector3r lateral =
            global * Vector3r((2 * u01(rng) - 1) * 0.8 * h.x(), (2 * u01(rng) - 1) * 0.8 * h.y(), 0);
        place(c, up, logUniform(rng, 1e-9, 0.1) * c.size, lateral);
        // place() aligned centres; move B so its lowest vertex, not its centre, sits over the point.
        const PosedPolytope b(*c.B->shape, c.posB, c.oriB);
        const Vector3r low = b.vertex(b.support(-up)) - c.posB;
        c.posB -= low - up * up.dot(low);
        return c;
    }
    case EdgeEdge: {
        // Two boxes with an edge each along the contact normal, crossed at a random angle.
        c.A = &pool.box(rng);
        c.B = &pool.box(rng);
        c.oriA = global * about(Vector3r::UnitX(), M_PI / 4 + 0.3 * (u01(rng) - 0.5));
        c.oriB = global * about(Vector3r::UnitZ(), 0.3 + 2.5 * u01(rng)) *
                 about(Vector3r::UnitY(), M_PI / 4 + 0.3 * (u01(rng) - 0.5));
        c.size = std::min(c.A->inradius, c.B->inradius);
        place(c, up, logUniform(rng, 1e-9, 0.1) * c.size, Vector3r::Zero());
        return c;
    }
    case FaceFace:
    case Parallel: {
        // Box on box, B's bottom face on A's top, shifted so the patch is part of both faces.
        c.A = &pool.box(rng);
        c.B = &pool.box(rng);
        const Vector3r hA = c.A->shape->vertex(7), hB = c.B->shape->vertex(7);
        const Vector3r lateral((2 * u01(rng) - 1) * hA.x(), (2 * u01(rng) - 1) * hA.y(),
                               0); // B's centre over A's face
        const Eigen::Quaterniond spin = about(Vector3r::UnitZ(), 2 * M_PI * u01(rng));
        const Real delta = logUniform(rng, 1e-9, 0.3) * std::min(hA.z(), hB.z());
        if (cls == Parallel) {
            c.oriA = Eigen::Quaterniond::Identity();
            c.oriB = spin;
            c.size = std::min(c.A->inradius, c.B->inradius);
            place(c, Vector3r::UnitZ(), delta, lateral);
            return c;
        }
        // Half of them with tilts small enough that B's bottom face stays below A's top (a face
        // resting on a face), half up to 1e-3 rad (rocking onto an edge, or lifted off past A's edge).
        const Real maxTilt = u01(rng) < 0.5 ? std::min(1e-3, 0.5 * delta / hB.head<2>().norm()) : 1e-3;
        const Eigen::Quaterniond tilt = about(randomDir().cross(Vector3r::UnitZ()).normalized(),
                                              logUniform(rng, 1e-9 * maxTilt / 1e-3, maxTilt));
        c.oriA = global;
        c.oriB = global * tilt * spin;
        c.size = std::min(c.A->inradius, c.B->inradius);
        place(c, up, delta, global * lateral);
        return c;
    }
    }
    return c;
}

inline std::vector<Vector3r> worldVertices(const TestPolytope& p, const Vector3r& pos,
                                           const Eigen::Quaterniond& q) {
    const PosedPolytope posed(*p.shape, pos, q);
    std::vector<Vector3r> v(posed.numVertices());
    for (int i = 0; i < posed.numVertices(); ++i)
        v[i] = posed.vertex(i);
    return v;
}

} // namespace pe::polytope_scenario
