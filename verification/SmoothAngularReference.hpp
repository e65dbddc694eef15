#pragma once
// Brute-force reference for the smooth-angular contact (Ig2_PolyEllipsoid_AngularPolyEllipsoid_ScGeom):
// the minimum over unit n of
//     g(n) = h_A(n) - min_j n . y_j
// (h_A the smooth particle's support function, y_j the angular particle's vertices relative to A's
// centre, in A's shape frame), in long double, with nothing of the product's solver:
// 1. g on a dense Fibonacci set of directions (every vertex scanned at each: g exactly);
// 2. from each of the best few local minima of the samples (0.2 rad apart), every feature that can hold
//    a minimum within two sample spacings: the vertices j with n.y_j within 2.5 spacing x (B's
//    diameter) of the least, the edges and faces among them; each solved by its own Newton (a vertex:
//    phi_j = h_A - n.y_j unconstrained on the sphere; an edge: phi_j on the great circle normal to it;
//    a face: its normal), and kept as the exact g (all vertices scanned) at the point it reached;
// 3. the least of those values. Every value is a true g, so the reference is an upper bound of the
//    minimum; it misses the minimum only if the samples miss its basin (spacing ~0.03 rad) or a
//    feature's Newton does.
// Test-only: O(samples x vertices) per configuration.
#include "shape/AngularPolyEllipsoid.hpp"
#include "shape/PolyEllipsoid.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace pe::reference {

struct SmoothAngularRef {
    long double depth;      // min g [length]
    Eigen::Vector3d normal; // world, from A to B
    int activeVertices;     // vertices within 1e-9 of the size of the least n.y at the normal: 1 vertex,
                            // 2 edge, 3 or more face
};

namespace detail_sar {
using LD = long double;
using V3 = Eigen::Matrix<LD, 3, 1>;
using M3 = Eigen::Matrix<LD, 3, 3>;

struct Problem {
    LD ax[6];
    std::vector<V3> y;
    const AngularPolyEllipsoid* b;
    V3 D(const V3& n) const {
        return {n[0] > 0 ? ax[0] : ax[1], n[1] > 0 ? ax[2] : ax[3], n[2] > 0 ? ax[4] : ax[5]};
    }
    LD h(const V3& n) const { return D(n).cwiseProduct(n).norm(); }
    V3 s(const V3& n) const {
        const V3 d = D(n), dn = d.cwiseProduct(n);
        return d.cwiseProduct(dn) / dn.norm();
    }
    LD minDot(const V3& n) const {
        LD m = INFINITY;
        for (const V3& v : y)
            m = std::min(m, n.dot(v));
        return m;
    }
    LD g(const V3& n) const { return h(n) - minDot(n); }
};

inline M3 toLD(const Eigen::Quaterniond& q) {
    const Eigen::Quaternion<LD> ql(LD(q.w()), LD(q.x()), LD(q.y()), LD(q.z()));
    return ql.normalized().toRotationMatrix();
}

inline void tangentBasis(const V3& n, V3& t1, V3& t2) {
    V3 a = std::abs(n[0]) < 0.6L ? V3(1, 0, 0) : V3(0, 1, 0);
    t1 = (a - n * n.dot(a)).normalized();
    t2 = n.cross(t1);
}

// Newton on phi(n) = h(n) - n.y over the unit sphere, from n0 (damped, Hessian shifted positive).
inline V3 vertexNewton(const Problem& p, const V3& y, V3 n) {
    for (int it = 0; it < 60; ++it) {
        const LD hv = p.h(n);
        const V3 s = p.s(n), d = p.D(n);
        const LD phi = hv - n.dot(y);
        V3 t1, t2;
        tangentBasis(n, t1, t2);
        const V3 r = s - y;
        const Eigen::Matrix<LD, 2, 1> gr(t1.dot(r), t2.dot(r));
        const auto hess = [&](const V3& a, const V3& c) {
            return (a.dot(d.cwiseProduct(d).cwiseProduct(c)) - a.dot(s) * c.dot(s)) / hv;
        };
        Eigen::Matrix<LD, 2, 2> H;
        H << hess(t1, t1) - phi, hess(t1, t2), hess(t2, t1), hess(t2, t2) - phi;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<LD, 2, 2>> es(H);
        Eigen::Matrix<LD, 2, 1> ev = es.eigenvalues().cwiseAbs().cwiseMax(1e-3L * hv);
        const Eigen::Matrix<LD, 2, 1> st =
            -es.eigenvectors() * (es.eigenvectors().transpose() * gr).cwiseQuotient(ev);
        V3 v = st[0] * t1 + st[1] * t2;
        if (v.norm() > 0.2L) v *= 0.2L / v.norm();
        LD a = 1;
        V3 m;
        for (int k = 0; k < 40; ++k, a /= 2) {
            m = (n + a * v).normalized();
            if (p.h(m) - m.dot(y) <= phi) break;
        }
        if ((m - n).norm() < 1e-17L) return m;
        n = m;
    }
    return n;
}

// Newton on phi_j over the great circle normal to edge e (through the projection of n0).
inline V3 edgeNewton(const Problem& p, const V3& y, const V3& e, const V3& n0) {
    const V3 eh = e.normalized();
    V3 u = (n0 - eh * eh.dot(n0)).normalized();
    const V3 w = eh.cross(u);
    LD th = 0;
    for (int it = 0; it < 60; ++it) {
        const V3 n = std::cos(th) * u + std::sin(th) * w, t = -std::sin(th) * u + std::cos(th) * w;
        const LD hv = p.h(n);
        const V3 s = p.s(n), d = p.D(n);
        const LD phi = hv - n.dot(y);
        const LD g1 = t.dot(s - y);
        const LD g2 = (t.dot(d.cwiseProduct(d).cwiseProduct(t)) - t.dot(s) * t.dot(s)) / hv - phi;
        LD step = -g1 / std::max(std::abs(g2), 1e-3L * hv);
        step = std::clamp(step, -0.2L, 0.2L);
        LD a = 1;
        for (int k = 0; k < 40; ++k, a /= 2) {
            const V3 m = std::cos(th + a * step) * u + std::sin(th + a * step) * w;
            if (p.h(m) - m.dot(y) <= phi) break;
        }
        th += a * step;
        if (std::abs(a * step) < 1e-17L) break;
    }
    return std::cos(th) * u + std::sin(th) * w;
}
} // namespace detail_sar

// a at pose (ca, qa), b at (cb, qb); size: the length the activity threshold is relative to.
inline SmoothAngularRef smoothAngularReference(const PolyEllipsoid& a, const Eigen::Vector3d& ca,
                                               const Eigen::Quaterniond& qa, const AngularPolyEllipsoid& b,
                                               const Eigen::Vector3d& cb, const Eigen::Quaterniond& qb,
                                               double size, int samples = 6000) {
    using namespace detail_sar;
    Problem p;
    for (int k = 0; k < 6; ++k)
        p.ax[k] = a.semiAxes()[k];
    p.b = &b;
    const M3 Ra = toLD(qa), Rb = toLD(qb);
    const V3 t = Ra.transpose() * (cb.cast<LD>() - ca.cast<LD>());
    for (int j = 0; j < b.vertexCount(); ++j)
        p.y.push_back(t + Ra.transpose() * (Rb * b.vertex(j).cast<LD>()));
    LD diam = 0;
    for (const V3& v : p.y)
        diam = std::max(diam, (v - t).norm());
    diam *= 2;

    // 1. Samples.
    std::vector<V3> dirs(samples);
    std::vector<LD> val(samples);
    const LD golden = M_PI * (3 - std::sqrt(5.0L));
    for (int i = 0; i < samples; ++i) {
        const LD z = 1 - 2 * (i + 0.5L) / samples, r = std::sqrt(1 - z * z);
        dirs[i] = V3(r * std::cos(golden * i), r * std::sin(golden * i), z);
        val[i] = p.g(dirs[i]);
    }
    const LD spacing = std::sqrt(4 * M_PI / samples);
    std::vector<int> order(samples);
    for (int i = 0; i < samples; ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](int x, int z) { return val[x] < val[z]; });
    std::vector<int> seeds;
    for (int i : order) {
        bool near = false;
        for (int s : seeds)
            near = near || dirs[s].dot(dirs[i]) > std::cos(0.2L);
        if (!near) seeds.push_back(i);
        if (seeds.size() >= 4) break;
    }

    // 2. Features near each seed, each solved on its own.
    LD best = INFINITY;
    V3 bestN = dirs[order[0]];
    const OctahedronMesh& mesh = b.mesh();
    const auto consider = [&](const V3& n) {
        if (!n.allFinite()) return;
        const LD v = p.g(n);
        if (v < best) best = v, bestN = n;
    };
    for (int sd : seeds) {
        const V3 n0 = dirs[sd];
        const LD lo = p.minDot(n0), band = 2.5L * spacing * diam;
        std::vector<char> in(b.vertexCount(), 0);
        std::vector<int> S;
        for (int j = 0; j < b.vertexCount(); ++j)
            if (n0.dot(p.y[j]) <= lo + band) in[j] = 1, S.push_back(j);
        consider(n0);
        for (int j : S) {
            consider(vertexNewton(p, p.y[j], n0));
            const int* nb = mesh.neighbours(j);
            for (int q = 0; q < mesh.neighbourCount(j); ++q)
                if (in[nb[q]] && nb[q] > j) consider(edgeNewton(p, p.y[j], p.y[nb[q]] - p.y[j], n0));
        }
        for (const Eigen::Vector3i& f : mesh.faces()) {
            if (!(in[f[0]] && in[f[1]] && in[f[2]])) continue;
            V3 nf = (p.y[f[1]] - p.y[f[0]]).cross(p.y[f[2]] - p.y[f[0]]).normalized();
            if (nf.dot(p.y[f[0]] - t) < 0) nf = -nf;
            consider(-nf);
        }
    }
    SmoothAngularRef r;
    r.depth = best;
    r.normal = (Ra * bestN).cast<double>().normalized();
    const LD lo = p.minDot(bestN);
    r.activeVertices = 0;
    for (const V3& v : p.y)
        r.activeVertices += bestN.dot(v) <= lo + 1e-9L * size;
    return r;
}

} // namespace pe::reference
